// Browser glue (web_glue.hpp). The page script (web/shell.html) owns the DOM and encodes the
// scenario (or a lesson link, magconeSetLessonHash) into the URL hash; the hash is decoded here (io::decode_link, link.hpp, the same
// code the native tests and fuzzing run). The page provides magconeSetHash(json),
// magconeDownload(name, json), magconeOpenPicker(), magconeCopyLink(json),
// magconeOpenRecordingPicker(), magconeShowMessage(text), magconeFirstFrame() and
// magconeFetchRecording(name) (a recording of the site the page came from, into /data).
// This file calls those and exports the C functions the page calls back, among them the
// fingers' events (magcone_touch, into the platform's TouchInput) and a slider's typed value.
#include "web_glue.hpp"

#include <emscripten.h>

#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "magcone/conventions.hpp"
#include "magcone/gui/panels.hpp"
#include "magcone/io/link.hpp"
#include "magcone/lab/i18n.hpp"
#include "magcone/lab/lesson_mode.hpp"

namespace magcone::web {

namespace {

struct Attached {
  lab::Lab* lab = nullptr;
  gui::UiState* ui = nullptr;
  platform::Platform* plat = nullptr;
  std::map<std::string, gui::ItemRect> rects;
  std::map<std::string, gui::PlotRange> plot_ranges;
  std::map<std::string, gui::ItemRect> windows;
  std::vector<gui::TouchTargetRect> targets;  // the last frame's, for the fingers
  bool coarse_pointer = false;   // the device's main pointer is a finger (a phone, a tablet)
  bool touch_seen = false;
  bool fetch_for_picker = false;  // the fetch under way was asked for by the picker
  long frames = 0;
  std::string hash_json;     // the scenario the URL hash carries
  bool hash_pending = false; // hash_json is still to be taken (after the first frame)
  std::string hash_suffix;   // and the language it names after it ("&lang=uk" or "")
  std::string hash_lesson;   // or the lesson link it carries ("lesson=NAME&step=K")
  std::string state;         // storage of the last magcone_state_json() result
};
Attached g;

// A string the page allocated with Module.magconeNewString (0: none), freed here.
std::string take_js_string(int address) {
  char* s = reinterpret_cast<char*>(static_cast<std::intptr_t>(address));
  std::string out = s ? s : "";
  std::free(s);
  return out;
}

void show_error(const std::string& text) {
  g.ui->notice = text;
  g.ui->notice_is_error = true;
  EM_ASM({ Module.magconeShowMessage(UTF8ToString($0)); }, text.c_str());
}

// Loads scenario JSON from the page (a link or a picked file). On failure the running
// scenario is untouched and the page shows the Lab's message, which names the source.
bool load_from_page(const std::string& json, const std::string& source) {
  const bool playing = g.lab->playing();
  if (g.lab->load_json(json, source)) {
    g.lab->set_playing(playing);  // a shared case opens running, like the first one
    g.ui->notice.clear();
    g.ui->notice_is_error = false;
    return true;
  }
  show_error(g.lab->message());
  return false;
}

// Opens the scenario a link carries (the URL hash), or shows why it cannot; true when one
// was loaded. A hash with no link in it does nothing.
bool open_link(const std::string& hash) {
  // "lang=uk" (alone, in a lesson link or after a scenario link) switches the whole UI.
  const std::optional<Language> language = lab::parse_hash_language(hash);
  if (language) {
    g.ui->language = *language;  // the UI's language, which draw_app hands the Lab
    g.lab->set_lesson_language(*language);
  }
  // A lesson link (#lesson=NAME&step=K) opens that step in the Lessons tab.
  if (const auto lesson = lab::parse_lesson_hash(hash)) {
    if (!lesson->error.empty()) {
      show_error(lesson->error);
      return false;
    }
    g.lab->close_lesson();
    if (!g.lab->open_lesson(lesson->lesson, lesson->step - 1)) {
      show_error(g.lab->message());
      return false;
    }
    g.ui->right_tab = gui::RightTab::kLessons;
    g.ui->tab_request = true;
    g.ui->lesson_list = false;
    g.ui->notice.clear();
    g.ui->notice_is_error = false;
    return true;
  }
  if (language && (hash == "#lang=uk" || hash == "#lang=en" || hash == "lang=uk" || hash == "lang=en")) return false;
  // A scenario link keeps the language after its encoding ("z=...&lang=uk"): base64url has no '&'.
  const io::LinkContent link = io::decode_link(hash.substr(0, hash.find('&')));
  if (!link.error.empty()) {
    show_error(link.error);
    return false;
  }
  return !link.json.empty() && load_from_page(link.json, "link");
}

nlohmann::json vec(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

// Where the page keeps the recordings it fetched from its site (the Lab's data_dir).
constexpr const char* kDataDir = "/data";

// What a finger lands on: the last frame's widgets, the one drawn last on top; nothing while
// a combo or popup is open over them (its rows take taps as clicks).
platform::TouchTarget target_at(float x, float y) {
  if (g.ui->popup_open) return platform::TouchTarget::kNone;
  for (auto it = g.targets.rbegin(); it != g.targets.rend(); ++it) {
    const gui::ItemRect& r = it->r;
    if (x < r.x0 || x > r.x1 || y < r.y0 || y > r.y1) continue;
    switch (it->kind) {
      case gui::TouchKind::kAny: return platform::TouchTarget::kAny;
      case gui::TouchKind::kSlider: return platform::TouchTarget::kSlider;
      case gui::TouchKind::kHorizontal: return platform::TouchTarget::kHorizontal;
    }
  }
  return platform::TouchTarget::kNone;
}

// Fetches a recording of the site into kDataDir (the page's Module.magconeFetchRecording,
// which reports back through magcone_fetch_progress and magcone_fetch_done).
void start_fetch(const std::string& name, bool for_picker) {
  g.ui->site.fetching = name;
  g.ui->site.received = g.ui->site.total = 0.0;
  g.fetch_for_picker = for_picker;
  EM_ASM({ Module.magconeFetchRecording(UTF8ToString($0)); }, name.c_str());
}

}  // namespace

void attach(lab::Lab& lab, gui::UiState& ui, platform::Platform& plat) {
  g.lab = &lab;
  g.ui = &ui;
  g.plat = &plat;
  ui.browser_files = true;
  ui.item_rects = &g.rects;
  ui.plot_ranges = &g.plot_ranges;
  ui.window_rects = &g.windows;
  ui.touch_targets = &g.targets;
  plat.touch().set_target_lookup(target_at);
  g.coarse_pointer = EM_ASM_INT({ return window.matchMedia && matchMedia("(pointer: coarse)").matches ? 1 : 0; }) != 0;
  // The recordings the page's site carries (scripts/site writes their list into the page).
  const std::string site = take_js_string(EM_ASM_INT({
    const s = window.magconeSite;
    return Module.magconeNewString(JSON.stringify(s && Array.isArray(s.recordings) ? s.recordings.map((r) => String(r.name)) : []));
  }));
  const nlohmann::json names = nlohmann::json::parse(site, nullptr, false);
  if (names.is_array())
    for (const auto& n : names)
      if (n.is_string()) ui.site.names.push_back(n.get<std::string>());
  lab.set_fetchable_recordings(ui.site.names);
  EM_ASM({ Module.magconeAttached = true; });
  // Lesson progress from the page's localStorage (absent or unreadable: none yet).
  const std::string stored = take_js_string(EM_ASM_INT({
    let v = null;
    try { v = localStorage.getItem("magcone.progress"); } catch (e) { v = null; }
    return v ? Module.magconeNewString(v) : 0;
  }));
  if (!stored.empty()) lab.set_progress(lab::progress_from_json(stored));
  // The lesson texts in the browser's language when it is Ukrainian (a link's lang= wins).
  const std::string browser_language = take_js_string(EM_ASM_INT({
    return Module.magconeNewString(String(navigator.language || ""));
  }));
  if (browser_language.rfind("uk", 0) == 0) {
    ui.language = Language::kUk;
    lab.set_lesson_language(Language::kUk);
  }
  open_link(take_js_string(EM_ASM_INT({ return Module.magconeNewString(location.hash); })));
  // A link that did not load stays in the address bar until the scenario changes: the
  // scenario it is compared with is taken after the first frame (not before: a faster start).
  g.hash_pending = true;
  g.hash_suffix = ui.language == Language::kUk ? "&lang=uk" : "";
}

void before_frame() {
  // Only what this frame draws is reported (JS queries run between frames).
  g.rects.clear();
  g.plot_ranges.clear();
  if (g.plat->follow_page_size()) {
    g.ui->dpi_scale = g.plat->content_scale();
    g.ui->font_rebuild_requested = true;
  }
  // Finger-sized targets on a touch screen, once a finger was used, and in narrow windows.
  g.ui->touch_ui = g.coarse_pointer || g.touch_seen || g.ui->narrow;
}

void after_frame() {
  ++g.frames;
  if (g.frames == 1) EM_ASM({ Module.magconeFirstFrame(); });
  gui::FileRequests& r = g.ui->file_requests;
  if (r.download) {
    std::string name = g.lab->running().name.empty() ? "scenario" : g.lab->running().name;
    for (char& c : name)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) c = '-';
    EM_ASM({ Module.magconeDownload(UTF8ToString($0), UTF8ToString($1)); }, (name + ".json").c_str(),
           g.lab->scenario_json().c_str());
  }
  if (r.open_picker) EM_ASM({ Module.magconeOpenPicker(); });
  if (r.open_recording) EM_ASM({ Module.magconeOpenRecordingPicker(); });
  // A lesson step waits for its recording, or the picker asked for one: fetch it (once).
  gui::SiteRecordings& site = g.ui->site;
  if (site.fetching.empty() && !g.lab->awaited_recording().empty()) start_fetch(g.lab->awaited_recording(), false);
  if (site.fetching.empty() && !site.request.empty()) start_fetch(site.request, true);
  site.request.clear();
  if (g.lab->take_progress_changed()) {
    const std::string json = lab::progress_to_json(g.lab->progress());
    EM_ASM({ try { localStorage.setItem("magcone.progress", UTF8ToString($0)); } catch (e) {} }, json.c_str());
  }
  // While a lesson is open the hash is its link (Copy link gives the step, not the scenario).
  if (g.lab->lesson_active()) {
    const std::string hash = lab::lesson_hash(g.lab->lesson()->name, g.lab->lesson_step() + 1, g.lab->lesson_language());
    if (hash != g.hash_lesson || r.copy_link) {
      g.hash_lesson = hash;
      EM_ASM({ Module.magconeSetLessonHash(UTF8ToString($0), $1); }, hash.c_str(), r.copy_link ? 1 : 0);
    }
    r = gui::FileRequests{};
    return;
  }
  g.hash_lesson.clear();
  if (g.hash_pending && g.frames > 1) {  // not in the first frame's time
    g.hash_json = g.lab->scenario_json();
    g.hash_pending = false;
  }
  // The hash follows the running scenario (checked a few times a second: serialising it
  // costs more than a frame should spend every time).
  if (r.copy_link || g.frames % 15 == 0) {
    std::string json = g.lab->scenario_json();
    const std::string suffix = g.ui->language == Language::kUk ? "&lang=uk" : "";
    if (json != g.hash_json || suffix != g.hash_suffix || r.copy_link) {
      g.hash_json = json;
      g.hash_suffix = suffix;
      EM_ASM({ Module.magconeSetHash(UTF8ToString($0), $1, UTF8ToString($2)); }, json.c_str(), r.copy_link ? 1 : 0,
             suffix.c_str());
    }
  }
  r = gui::FileRequests{};
}

}  // namespace magcone::web

using magcone::web::g;

extern "C" {

// Loads scenario JSON text from the page (file picker, or a link opened while running).
// Returns 1 on success; 0 leaves the running scenario untouched and shows why.
EMSCRIPTEN_KEEPALIVE int magcone_load_scenario(const char* json, const char* source) {
  if (!g.lab) return 0;
  return magcone::web::load_from_page(json ? json : "", source ? source : "page") ? 1 : 0;
}

// Opens the scenario of a link pasted into the address bar of the open page (hashchange).
// Returns 1 when it loaded; 0 leaves the running scenario untouched and shows why.
EMSCRIPTEN_KEEPALIVE int magcone_open_link(const char* hash) {
  if (!g.lab) return 0;
  return magcone::web::open_link(hash ? hash : "") ? 1 : 0;
}

// Replays a recording the page wrote into the file system (a CSV, or a folder holding a
// sunsided pair) in the format picked in the panel. Returns 1 on success; 0 leaves the
// app as it was and shows why.
EMSCRIPTEN_KEEPALIVE int magcone_load_recording(const char* path) {
  if (!g.lab) return 0;
  // The file a lesson step was skipped for, picked by the student: the step runs it.
  const std::string missing = g.lab->missing_recording();
  const std::filesystem::path picked(path ? path : "");
  if (!missing.empty() && g.lab->lesson_active() && picked.filename() == std::filesystem::path(missing).filename()) {
    const std::filesystem::path to = std::filesystem::path(magcone::web::kDataDir) / missing;
    std::error_code ec;
    std::filesystem::create_directories(to.parent_path(), ec);
    std::filesystem::copy_file(picked, to, std::filesystem::copy_options::overwrite_existing, ec);
    if (!ec) {
      const std::string lesson = g.lab->lesson()->name;
      const std::size_t step = g.lab->lesson_step();
      g.lab->close_lesson();
      const bool ok = g.lab->open_lesson(lesson, step);
      if (!ok) magcone::web::show_error(g.lab->message());
      return ok ? 1 : 0;
    }
  }
  const bool playing = g.lab->playing();
  if (g.lab->load_recording(path ? path : "", g.ui->recording_format)) {
    g.lab->set_playing(playing);
    g.ui->notice.clear();
    return 1;
  }
  magcone::web::show_error(g.lab->message());
  return 0;
}

// Shows a message from the page in the status bar (error != 0: in the warning colour).
EMSCRIPTEN_KEEPALIVE void magcone_notice(const char* text, int error) {
  if (!g.ui) return;
  g.ui->notice = text ? text : "";
  g.ui->notice_is_error = error != 0;
}

// A finger on the canvas (phase 0 start, 1 move, 2 end, 3 cancel; x, y in canvas pixels),
// from the page's touch listeners. Returns 1 when a tap asks for a slider's number field
// (the page then opens it, in the same event, so the on-screen keyboard may show).
EMSCRIPTEN_KEEPALIVE int magcone_touch(int phase, int id, double x, double y) {
  if (!g.plat || phase < 0 || phase > 3) return 0;
  g.touch_seen = true;
  const auto p = static_cast<magcone::platform::TouchPhase>(phase);
  return g.plat->touch().event(p, id, static_cast<float>(x), static_cast<float>(y), g.plat->now_s()) ==
                 magcone::platform::TouchInput::Result::kKeyboard
             ? 1
             : 0;
}

// The slider a tap asked a number field for: {label, value, negative, rect} (rect in canvas
// pixels), or {} when none is there. Valid until the next call.
EMSCRIPTEN_KEEPALIVE const char* magcone_value_field() {
  nlohmann::json j = nlohmann::json::object();
  if (g.plat) {
    const float x = g.plat->touch().keyboard_x(), y = g.plat->touch().keyboard_y();
    for (auto it = g.targets.rbegin(); it != g.targets.rend(); ++it) {
      const magcone::gui::ItemRect& r = it->r;
      if (it->kind != magcone::gui::TouchKind::kSlider || x < r.x0 || x > r.x1 || y < r.y0 || y > r.y1) continue;
      j = {{"label", it->label}, {"value", it->value}, {"negative", it->negative}, {"rect", {r.x0, r.y0, r.x1, r.y1}}};
      break;
    }
  }
  g.state = j.dump();
  return g.state.c_str();
}

// A number typed into a slider's field: the slider recorded as label takes it next frame.
EMSCRIPTEN_KEEPALIVE void magcone_set_value(const char* label, const char* text) {
  if (!g.ui || !label) return;
  g.ui->typed_value = {label, text ? text : ""};
}

// How far the fetch of a site's recording got (bytes received of total).
EMSCRIPTEN_KEEPALIVE void magcone_fetch_progress(double received, double total) {
  if (!g.ui) return;
  g.ui->site.received = received;
  g.ui->site.total = total;
}

// The fetch ended: the recording is in the page's data folder, or error says why not. A
// waiting lesson step opens it; the picker's replays.
EMSCRIPTEN_KEEPALIVE void magcone_fetch_done(const char* name_c, const char* error_c) {
  if (!g.ui) return;
  const std::string name = name_c ? name_c : "", error = error_c ? error_c : "";
  g.ui->site.fetching.clear();
  if (!g.lab->awaited_recording().empty() && g.lab->awaited_recording() == name) {
    g.lab->recording_arrived(name, error);
    return;
  }
  if (!g.fetch_for_picker) return;
  if (!error.empty()) {
    magcone::web::show_error(
        magcone::lab::format(magcone::lab::tr(g.ui->language, "%s could not be fetched: %s"), name.c_str(), error.c_str()));
    return;
  }
  magcone_load_recording((std::string(magcone::web::kDataDir) + "/" + name).c_str());
}

// The running scenario as JSON.
EMSCRIPTEN_KEEPALIVE const char* magcone_scenario_json() {
  g.state = g.lab ? g.lab->scenario_json() : "";
  return g.state.c_str();
}

// What the app is doing, for the page's tests: time, run state, the running scenario's
// hard iron, truth and estimate, the last sample's NEES and NIS, the plot history, the last
// message, widget rectangles (in canvas pixels) and the y ranges the plots were drawn with.
// Valid until the next call.
EMSCRIPTEN_KEEPALIVE const char* magcone_state_json() {
  using nlohmann::json;
  if (!g.lab) return "{}";
  const magcone::lab::Lab& lab = *g.lab;
  const magcone::Snapshot& snap = lab.snapshot();
  json j;
  j["frames"] = g.frames;
  j["t_s"] = lab.time_s();
  j["replaying"] = lab.replaying();
  if (lab.replaying()) {
    const magcone::Recording& rec = lab.recording()->recording();
    j["recording"] = {{"source", rec.source}, {"format", rec.format}, {"has_truth", !rec.truth.empty()},
                      {"gyro_samples", rec.imu.size()}, {"begin_s", lab.begin_s()}, {"end_s", lab.end_s()}};
  }
  j["playing"] = lab.playing();
  j["speed"] = lab.speed();
  if (lab.live()) j["live"] = magcone::lab::live_run_to_json(*lab.live_run());  // the live device's run
  j["preset"] = lab.preset_name();
  j["scenario_name"] = lab.running().name;
  j["run_id"] = lab.run_id();
  j["hard_iron_setting_uT"] = magcone::web::vec(lab.running().magnetometer.hard_iron_uT);
  j["hard_iron_true_uT"] = magcone::web::vec(snap.hard_iron_body_true_uT);
  j["hard_iron_est_uT"] = magcone::web::vec(snap.hard_iron_body_est_uT);
  j["heading_error_deg"] = magcone::deg(snap.heading_fused_err_rad);
  j["nees"] = snap.nees;  // null while replaying (no true state)
  j["nis"] = snap.nis;
  const auto& h = lab.history();
  j["history_size"] = h.size();
  if (h.size() > 0) {
    const std::size_t last = h.size() - 1;
    j["history_last"] = {
        {"t_s", h.t_s()[last]},
        {"hard_iron_true_x_uT", h.series(magcone::lab::Series::kHardIronTrueXuT)[last]},
        {"hard_iron_est_x_uT", h.series(magcone::lab::Series::kHardIronEstXuT)[last]},
        {"nees_mean", h.series(magcone::lab::Series::kNeesMean)[last]},
        {"nis_mean", h.series(magcone::lab::Series::kNisMean)[last]}};
  }
  j["message"] = g.ui->notice.empty() ? lab.message() : g.ui->notice;
  j["message_is_error"] = g.ui->notice.empty() ? lab.message_is_error() : g.ui->notice_is_error;
  j["dpi_scale"] = g.ui->dpi_scale;
  if (const magcone::Lesson* l = lab.lesson()) {
    const magcone::lab::StepVerdict v = lab.step_verdict();
    json verdict = {{"ready", v.ready}, {"span_end_s", v.span_end_s}};
    if (v.ready)
      verdict.update({{"passed", v.result.passed}, {"skipped", v.result.skipped}, {"value", v.result.value},
                      {"unit", v.result.unit}, {"note", v.result.note}});
    j["lesson"] = {{"name", l->name}, {"title", l->title.in(lab.lesson_language())},
                   {"step", lab.lesson_step() + 1}, {"steps", l->steps.size()},
                   {"answer", lab.answer()}, {"answer_locked", lab.answer_locked()}, {"action_done", lab.action_done()},
                   {"highlight", g.ui->highlight}, {"verdict", verdict}};
  }
  j["lessons_tab"] = g.ui->right_tab == magcone::gui::RightTab::kLessons;
  j["lesson_language"] = lab.lesson_language() == magcone::Language::kUk ? "uk" : "en";
  j["language"] = g.ui->language == magcone::Language::kUk ? "uk" : "en";
  // Cyrillic glyphs (U+0400-U+04FF) each window drew in the last frame, read from the draw lists.
  j["cyrillic_glyphs"] = magcone::gui::glyphs_drawn(0x0400, 0x04FF);
  j["progress"] = json::parse(magcone::lab::progress_to_json(lab.progress()))["passed"];
  json items = json::object();
  for (const auto& [label, r] : g.rects) items[label] = {r.x0, r.y0, r.x1, r.y1};
  j["items"] = items;
  json plots = json::object();
  for (const auto& [title, r] : g.plot_ranges) plots[title] = {r.y_lo, r.y_hi};
  j["plots"] = plots;
  json windows = json::object();
  for (const auto& [name, r] : g.windows) windows[name] = {r.x0, r.y0, r.x1, r.y1};
  j["windows"] = windows;
  const magcone::gui::Camera& cam = g.ui->camera;
  j["camera"] = {{"yaw", cam.azimuth_deg}, {"pitch", cam.elevation_deg}, {"distance", cam.distance},
                 {"pan", {cam.pan_right, cam.pan_up}}};
  j["narrow"] = g.ui->narrow;
  static const char* const kSide[] = {"Lesson", "Observability", "Inside the filter", "Lessons", "Tuning"};
  static const char* const kPanel[] = {"3D view", "Plots", "Controls", "Side"};
  j["side_tab"] = kSide[static_cast<int>(g.ui->right_tab)];
  j["panel"] = g.ui->narrow ? json(kPanel[static_cast<int>(g.ui->narrow_panel)]) : json(nullptr);
  j["touch_ui"] = g.ui->touch_ui;
  j["site_recordings"] = g.ui->site.names;
  j["fetch"] = {{"name", g.ui->site.fetching}, {"received", g.ui->site.received}, {"total", g.ui->site.total}};
  j["awaited_recording"] = lab.awaited_recording();
  j["missing_recording"] = lab.missing_recording();
  g.state = j.dump();
  return g.state.c_str();
}

}  // extern "C"
