// magcone: the interactive lab (window), or --headless for tests and docs: renders N
// frames offscreen, writes a PNG and prints frame-time statistics. Exit codes: 0 success,
// 1 bad input (scenario, preset, --set, recording), 2 bad command line, 3 output not writable,
// 4 no GL context or GL errors while rendering.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <sstream>
#include <string>
#include <vector>

#include <time.h>

#include <imgui.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "magcone/gui/panels.hpp"
#include "magcone/io/scenario_io.hpp"
#include "magcone/io/text.hpp"
#include "magcone/lab/lab.hpp"
#include "magcone/lab/lesson_mode.hpp"
#include "magcone/lab/presets.hpp"
#include "live_app.hpp"
#include "platform/platform.hpp"
#include "platform/png.hpp"
#ifdef __EMSCRIPTEN__
#include "serial_glue.hpp"
#include "web_glue.hpp"
#endif

namespace {

struct Options {
  std::string preset;
  std::string scenario_file;
  std::string recording;
  std::string recording_format = "auto";
  std::string device = "unknown";
  std::vector<std::string> sets;
  bool headless = false;
  int frames = 60;
  std::string screenshot;
  bool stats = false;
  double advance_s = 0.0;
  int width = 1280, height = 720;
  double speed = 1.0;
  bool paused = false;
  std::string tab = "lesson";
  bool tab_given = false;
  std::string tune;
  std::string cone = "compensated";
  float ui_scale = 1.0f;
  float window_s = 30.0f;
  std::string lesson;
  int lesson_step = 1;
  std::string lang = "en";
  std::string progress;
  magcone::app::LiveOptions live;  // --serial and its options (live_app.hpp)
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const char* kUsage = R"(magcone: the interactive lab of the [T; dT] magnetometer Kalman filter

usage:
  magcone [--preset NAME | --scenario FILE] [--set key=value ...]
  magcone --headless --frames N --screenshot OUT.png [--stats] [options as above]

options:
  --preset NAME       a built-in scenario (default rest-spin-tumble; see --list-presets)
  --scenario FILE     a scenario JSON file
  --recording PATH    replay a recording (a CSV, or a sunsided folder) in the same panels
  --format F          its format: auto (default), broad, sunsided, xio, generic, phyphox
  --device NAME|FILE  the device profile it is replayed with (default unknown; magcone-cli devices)
  --set key=value     override one setting (e.g. magnetometer.hard_iron_uT=[0,30,0])
  --speed X           playback speed, 0.1 to 50 (default 1)
  --paused            start paused (by default the run plays from the first frame)
  --advance S         run S simulated seconds before the first frame
  --tab NAME          side panel: lesson, observability, filter or tuning
  --tune q|r|both     start the Tuning tab's run(s) on the scenario (and show the tab); they
                      go on a slice per frame (headless: give --frames enough for them)
  --cone READING      cone from the raw or the compensated reading
  --window S          time window of the plots, 1 to 120 s (default 30)
  --ui-scale F        UI zoom, 0.6 to 2.5 (Ctrl + and Ctrl - in the app)
  --size WxH          window size (default 1280x720)
  --headless          render offscreen (needs a display: run under xvfb-run)
  --frames N          headless: frames to render (each 1/60 s of wall time x speed)
  --screenshot FILE   headless: write the last frame as PNG
  --stats             headless: print "frame time: mean X ms, max Y ms" (CPU time)
  --lesson NAME       open a guided lesson (magcone-cli lessons list) in the Lessons tab
  --step K            its step, from 1 (default 1); headless: the step's action done, the
                      right answer chosen and the run taken to the end of its check's span
  --lang en|uk        language of the whole UI: panels, messages, lessons (default en)
  --progress FILE     lesson progress file (default $XDG_CONFIG_HOME/magcone/progress.json,
                      or ~/.config/magcone/progress.json; headless runs save only to FILE)
  --list-presets      print the built-in presets
  --help, --version
Every option taking a value also takes the form --option=VALUE; numbers are decimal.
)";

double number(const std::string& opt, const std::string& v, double lo, double hi) {
  double x = 0.0;
  if (!magcone::io::parse_decimal(v, x) || !(x >= lo && x <= hi)) {
    std::ostringstream os;
    os << opt << ": expected a number in [" << lo << ", " << hi << "], got '" << v << "'";
    throw UsageError(os.str());
  }
  return x;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    // "--option=value" is "--option value" (GNU style), for every option taking a value.
    std::string a = argv[i];
    std::optional<std::string> inline_value;
    if (const std::size_t eq = a.find('='); a.rfind("--", 0) == 0 && eq != std::string::npos) {
      inline_value = a.substr(eq + 1);
      a.erase(eq);
    }
    bool used = false;
    auto value = [&]() -> std::string {
      used = true;
      if (inline_value) return *inline_value;
      if (i + 1 >= argc) throw UsageError(a + ": missing value");
      return argv[++i];
    };
    if (a == "--preset") o.preset = value();
    else if (a == "--scenario") o.scenario_file = value();
    else if (a == "--recording") o.recording = value();
    else if (a == "--format") o.recording_format = value();
    else if (a == "--device") o.device = value();
    else if (a == "--set") o.sets.push_back(value());
    else if (a == "--headless") o.headless = true;
    else if (a == "--frames") o.frames = static_cast<int>(number(a, value(), 1, 1e6));
    else if (a == "--screenshot") o.screenshot = value();
    else if (a == "--stats") o.stats = true;
    else if (a == "--advance") o.advance_s = number(a, value(), 0, 1e7);
    else if (a == "--speed") o.speed = number(a, value(), 0.1, 50);
    else if (a == "--paused") o.paused = true;
    else if (a == "--window") o.window_s = static_cast<float>(number(a, value(), 1, 120));
    else if (a == "--lesson") o.lesson = value();
    else if (a == "--step") o.lesson_step = static_cast<int>(number(a, value(), 1, 999));
    else if (a == "--progress") o.progress = value();
    else if (a == "--lang") {
      o.lang = value();
      if (o.lang != "en" && o.lang != "uk") throw UsageError("--lang: expected en or uk, got '" + o.lang + "'");
    } else if (a == "--ui-scale") o.ui_scale = static_cast<float>(number(a, value(), 0.6, 2.5));
    else if (a == "--tab") {
      o.tab = value();
      o.tab_given = true;
      if (o.tab != "lesson" && o.tab != "observability" && o.tab != "filter" && o.tab != "tuning")
        throw UsageError("--tab: expected lesson, observability, filter or tuning, got '" + o.tab + "'");
    } else if (a == "--tune") {
      o.tune = value();
      if (o.tune != "q" && o.tune != "r" && o.tune != "both")
        throw UsageError("--tune: expected q, r or both, got '" + o.tune + "'");
    } else if (a == "--cone") {
      o.cone = value();
      if (o.cone != "raw" && o.cone != "compensated")
        throw UsageError("--cone: expected raw or compensated, got '" + o.cone + "'");
    } else if (a == "--size") {
      const std::string v = value();
      int w = 0, h = 0;
      char tail = 0;
      if (std::sscanf(v.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 320 || h < 240 || w > 8192 || h > 8192)
        throw UsageError("--size: expected WxH between 320x240 and 8192x8192, got '" + v + "'");
      o.width = w;
      o.height = h;
    } else {
      bool live_option = false;
      try {
        live_option = magcone::app::parse_live_option(a, value, o.live);
      } catch (const std::invalid_argument& e) {
        throw UsageError(e.what());
      }
      if (!live_option) throw UsageError("unknown option '" + a + "' (see --help)");
    }
    if (inline_value && !used) throw UsageError(a + " takes no value, got '" + *inline_value + "'");
  }
  if (!o.preset.empty() && !o.scenario_file.empty()) throw UsageError("--preset and --scenario exclude each other");
  if (!o.headless && (!o.screenshot.empty() || o.stats)) throw UsageError("--screenshot and --stats need --headless");
  if (o.recording.empty() && o.recording_format != "auto") throw UsageError("--format needs --recording");
  if (o.lesson.empty() && o.lesson_step != 1) throw UsageError("--step needs --lesson");
  try {
    magcone::app::check_live_options(o.live, o.headless);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return o;
}

// The scenario to start: preset or file, then the --set overrides.
magcone::Scenario initial_scenario(const Options& o) {
  using namespace magcone;
  Scenario s;
  if (!o.scenario_file.empty()) {
    s = io::load_scenario(o.scenario_file);
  } else {
    const std::string name = o.preset.empty() ? lab::LabSettings{}.default_preset : o.preset;
    const lab::EmbeddedPreset* found = nullptr;
    std::string names;
    for (const auto& p : lab::embedded_presets()) {
      names += std::string(" ") + p.name;
      if (name == p.name) found = &p;
    }
    if (!found) throw std::invalid_argument("unknown preset '" + name + "' (presets:" + names + ")");
    s = lab::preset_scenario(found->name);
  }
  for (const auto& a : o.sets) s = io::apply_override(s, a);
  return s;
}

}  // namespace

namespace {
// CPU time of the calling thread (the app's own work per frame: UI, draw lists, GL command
// submission); llvmpipe's raster threads are counted apart, as the process total.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

int main(int argc, char** argv) {
  using namespace magcone;
#if defined(__GLIBC__)
  // The GL driver reallocates its vertex buffers every frame; keeping freed memory in the
  // heap instead of returning it to the kernel avoids a page fault storm per frame.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
#endif
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage << "\n" << magcone::app::live_usage();
      return 0;
    }
    if (a == "--version") {
      std::cout << "magcone " << MAGCONE_VERSION << "\n";
      return 0;
    }
    if (a == "--list-presets") {
      for (const auto& p : lab::embedded_presets()) std::cout << p.name << "\n";
      return 0;
    }
  }
  Options opt;
  try {
    opt = parse(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "magcone: " << e.what() << "\n";
    return 2;
  }
  std::unique_ptr<lab::Lab> lab_ptr;
  lab::LabSettings lab_settings;
  if (const char* data = std::getenv("MAGCONE_DATA")) lab_settings.data_dir = data;
#ifdef MAGCONE_DEFAULT_DATA_DIR
  if (lab_settings.data_dir.empty()) lab_settings.data_dir = MAGCONE_DEFAULT_DATA_DIR;
#endif
#ifdef __EMSCRIPTEN__
  // The page's memory, where it puts the recordings it fetches from its site (web_glue.cpp).
  lab_settings.data_dir = "/data";
  lab_settings.site = true;
#endif
  try {
    lab_ptr = std::make_unique<lab::Lab>(initial_scenario(opt), lab_settings);
  } catch (const std::exception& e) {
    std::cerr << "magcone: " << e.what() << "\n";
    return 1;
  }
  lab::Lab& lab = *lab_ptr;
  // Before the first preset loads, so its status message is in the chosen language too.
  const Language language = opt.lang == "uk" ? Language::kUk : Language::kEn;
  lab.set_lesson_language(language);
  // The first scenario is the preset as it is: the Lab runs it already (no second start).
  if (opt.preset.empty() && opt.scenario_file.empty() && opt.sets.empty()) lab.adopt_preset(lab::LabSettings{}.default_preset);
  else if (!opt.preset.empty() && opt.sets.empty()) lab.adopt_preset(opt.preset);
  // The Lab starts with the default profile: only another one is looked up (a faster start).
  if (opt.device != lab.device() && !lab.set_device(opt.device)) {
    std::cerr << "magcone: --device: " << lab.message() << "\n";
    return 1;
  }
  if (!opt.recording.empty() && !lab.load_recording(opt.recording, opt.recording_format)) {
    std::cerr << "magcone: " << lab.message() << "\n";
    return 1;
  }
  // Lesson progress: natively a file; headless runs (tests, docs) leave the user's alone.
#ifdef __EMSCRIPTEN__
  const std::string progress_path;  // the page keeps it in localStorage (web_glue.cpp)
#else
  const std::string progress_path = !opt.progress.empty() ? opt.progress : opt.headless ? "" : lab::default_progress_path();
#endif
  if (!progress_path.empty()) {
    std::string why;
    lab.set_progress(lab::load_progress_file(progress_path, &why));
    if (!why.empty()) std::cerr << "magcone: " << why << " (starting with no progress)\n";
  }
  if (!opt.lesson.empty()) {
    if (!lab.open_lesson(opt.lesson, static_cast<std::size_t>(opt.lesson_step - 1), opt.headless)) {
      std::cerr << "magcone: " << lab.message() << "\n";
      return 1;
    }
    if (opt.headless) {
      // What a student sees after the run: the right answer chosen, the check's span covered.
      if (const LessonStep* st = lab.current_step(); st && st->question)
        for (std::size_t i = 0; i < st->question->choices.size(); ++i)
          if (st->question->choices[i].correct) lab.choose_answer(static_cast<int>(i));
      const lab::StepVerdict v = lab.step_verdict();
      lab.run_until(std::max(v.span_end_s, lab.time_s() + 0.02));
      opt.paused = true;
    }
  }
  lab.set_speed(opt.speed);
  if (opt.advance_s > 0.0) lab.run_until(lab.begin_s() + opt.advance_s);
#ifndef __EMSCRIPTEN__
  lab.set_live_connector(app::native_connector());  // the lab's port picker
#endif
  if (opt.live.requested()) {
    if (!app::start_live(lab, opt.live)) return 1;
    if (opt.headless) {
      // Without a screenshot no window is needed: the session, then its summary.
      if (const int rc = app::run_live_session(lab, opt.live); rc != 0) return rc;
      if (opt.screenshot.empty()) return app::finish_live_session(lab, opt.live);
    }
  }
  if (!opt.paused) lab.set_playing(true);
  if (!opt.screenshot.empty() && !platform::png_writable(opt.screenshot)) {
    std::cerr << "magcone: cannot write " << opt.screenshot << "\n";
    return 3;
  }

  platform::Platform plat;
  platform::WindowOptions wo;
  wo.width = opt.width;
  wo.height = opt.height;
  wo.visible = !opt.headless;
  wo.vsync = !opt.headless;
  if (!plat.init(wo)) {
    std::cerr << "magcone: " << plat.error() << "\n";
    return 4;
  }
  gui::UiState ui;
  ui.dpi_scale = plat.content_scale();
  ui.user_scale = opt.ui_scale;
  ui.right_tab = opt.tab == "observability" ? gui::RightTab::kObservability
                 : opt.tab == "filter"      ? gui::RightTab::kInsideFilter
                 : opt.tab == "tuning"      ? gui::RightTab::kTuning
                                            : gui::RightTab::kLesson;
  if (!opt.tune.empty()) {
    ui.right_tab = gui::RightTab::kTuning;
    if (opt.tune != "r") lab.start_tuning(lab::TuneKind::kQ);
    if (opt.tune != "q") lab.start_tuning(lab::TuneKind::kR);
  }
  // An asked-for tab is selected (the narrow layout then shows the side panel; else the 3D view).
  ui.tab_request = opt.tab != "lesson" || opt.tab_given || !opt.tune.empty();
  ui.language = language;
  if (!opt.lesson.empty()) {
    ui.right_tab = gui::RightTab::kLessons;
    ui.tab_request = true;
    ui.lesson_list = false;
  }
  ui.cone_reading = opt.cone == "raw" ? ConeReading::kRaw : ConeReading::kCompensated;
  ui.plot_window_s = opt.window_s;
#ifdef __EMSCRIPTEN__
  web::attach(lab, ui, plat);
  web::attach_serial(lab);
#endif
  // The fonts once the language is known (a page's link or browser may ask for Ukrainian).
  plat.set_fonts(ui.scale(), ui.language == Language::kUk);

  int frame = 0, gl_errors = 0;
  std::vector<double> cpu_ms, proc_ms, wall_ms;
  platform::Image shot;
  auto last = std::chrono::steady_clock::now();
  platform::Platform::run([&]() -> bool {
    if (!opt.headless && plat.should_close()) return false;
    const std::clock_t c0 = std::clock();
    const double t0 = thread_cpu_ms();
    const auto w0 = std::chrono::steady_clock::now();
#ifdef __EMSCRIPTEN__
    web::before_frame();
#endif
    // A dropped .json is a scenario; anything else (a CSV, a sunsided folder) a recording.
    for (const auto& path : plat.take_dropped_files()) {
      if (path.size() > 5 && path.compare(path.size() - 5, 5, ".json") == 0) lab.load_file(path);
      else lab.load_recording(path, ui.recording_format);
    }
    if (ui.font_rebuild_requested) {
      plat.set_ui_scale(ui.scale());
      ui.font_rebuild_requested = false;
    }
    plat.set_cyrillic(ui.language == Language::kUk);  // the language switch's first Ukrainian frame
    const double dt = opt.headless ? 1.0 / 60.0 : std::chrono::duration<double>(w0 - last).count();
    last = w0;
    lab.advance(dt);
    // Natively only: the page takes the flag in web::after_frame and writes localStorage.
    if (!progress_path.empty() && lab.take_progress_changed()) {
      std::string why;
      if (!lab::save_progress_file(lab.progress(), progress_path, &why)) {
        ui.notice = why;
        ui.notice_is_error = true;
      }
    }
    plat.set_touch_ui(ui.touch_ui);
    plat.begin_frame();
    const platform::Pinch& pinch = plat.pinch();
    ui.pinch = gui::TouchPinch{pinch.active, pinch.cx, pinch.cy, pinch.scale, pinch.dx, pinch.dy};
    gui::draw_app(lab, ui);
    const bool last_frame = opt.headless && frame + 1 >= opt.frames;
    plat.end_frame(last_frame && !opt.screenshot.empty() ? &shot : nullptr, opt.headless);
    if (opt.headless) gl_errors += plat.gl_errors();
    if (opt.headless) {  // statistics of a bounded run only: a window or a page runs for hours
      cpu_ms.push_back(thread_cpu_ms() - t0);
      proc_ms.push_back(1000.0 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
      wall_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count());
    }
    ++frame;
#ifdef __EMSCRIPTEN__
    web::after_frame();
#endif
    if (ui.quit_requested) return false;
    return !last_frame;
  });

  if (opt.headless) {
    if (gl_errors > 0) {
      std::cerr << "magcone: " << gl_errors << " OpenGL errors while rendering\n";
      return 4;
    }
    if (!opt.screenshot.empty()) {
      if (!platform::write_png(opt.screenshot, shot)) {
        std::cerr << "magcone: cannot write " << opt.screenshot << "\n";
        return 3;
      }
    }
    if (opt.stats) {
      // The first frames build the font atlas and shaders: left out of the statistics.
      const std::size_t skip = cpu_ms.size() > 4 ? 2 : 0;
      auto stat = [&](const std::vector<double>& v, double& mean, double& mx) {
        mean = 0.0;
        mx = 0.0;
        for (std::size_t i = skip; i < v.size(); ++i) {
          mean += v[i];
          mx = std::max(mx, v[i]);
        }
        mean /= static_cast<double>(v.size() - skip);
      };
      double cm, cx, pm, px, wm, wx;
      stat(cpu_ms, cm, cx);
      stat(proc_ms, pm, px);
      stat(wall_ms, wm, wx);
      std::printf("frame time: mean %.2f ms, max %.2f ms\n", cm, cx);
      std::printf("  (CPU time of the app's thread; %zu frames after %zu warm-up at %dx%d, %zu history points per series)\n",
                  cpu_ms.size() - skip, skip, opt.width, opt.height, lab.history().size());
      std::printf("process CPU time per frame (with the GL driver's raster threads): mean %.2f ms, max %.2f ms\n", pm, px);
      std::printf("wall time per frame (glFinish included): mean %.2f ms, max %.2f ms\n", wm, wx);
    }
    if (!lab.message().empty() && lab.message_is_error()) std::cerr << "magcone: " << lab.message() << "\n";
    if (opt.live.requested()) return app::finish_live_session(lab, opt.live);
  }
  return 0;
}
