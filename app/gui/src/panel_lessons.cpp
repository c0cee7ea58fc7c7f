// The Lessons tab (panels.hpp): the built-in lessons with the student's progress, and the
// open step: its text, the action with the widget it names highlighted in the controls,
// the prediction (locked once the run moves), the verdict of the check when the run has
// covered its span, with the explanations, and Back / Restart step / Next. Everything it
// shows comes from the Lab (the step, the answer, the trackers' verdict); the texts' language
// is UiState::language.
#include <cmath>
#include <cstdio>
#include <string>

#include "magcone/gui/panels.hpp"
#include "widgets.hpp"

namespace magcone::gui {

namespace {

// Lesson texts use uT in the English; the font has the micro sign.
std::string fmt_value(double v) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, std::abs(v) >= 100 || v == std::floor(v) ? "%.0f" : "%.3g", v);
  return b;
}

struct Words {
  const char *lessons, *step_of, *back_list, *action, *press_play, *drag, *into, *set_toggle, *wait_until, *done, *todo,
      *predict, *locked, *check, *measuring, *passed, *failed, *skipped, *measured, *bound, *you_chose, *right,
      *back, *restart, *next, *language, *answer_first, *seconds;
};

const Words& words(Language l) {
  static const Words en{"Lessons", "step %zu of %zu", "All lessons", "Action:", "press Play", "drag", "into",
                        "set", "wait until t =", "done", "to do", "Predict before you run:",
                        "(locked: the run has started)", "Check:", "measuring", "Check passed", "Not shown yet",
                        "Skipped", "measured", "bound", "You chose:", "The right answer:", "Back", "Restart step",
                        "Next", "Language:", "Choose an answer, then run.", "s"};
  static const Words uk{"Уроки", "крок %zu з %zu", "Усі уроки", "Дія:", "натисніть Пуск", "перетягніть", "у межі",
                        "встановіть", "зачекайте до t =", "виконано", "ще ні", "Передбачте до запуску:",
                        "(зафіксовано: запуск почався)", "Перевірка:", "вимірюємо", "Перевірку пройдено",
                        "Поки що не видно", "Пропущено", "виміряно", "межа", "Ваш вибір:", "Правильна відповідь:",
                        "Назад", "Крок спочатку", "Далі", "Мова:", "Виберіть відповідь, тоді запускайте.", "с"};
  return l == Language::kUk ? uk : en;
}

void draw_list(lab::Lab& lab, UiState& ui, const Words& w) {
  ImGui::TextUnformatted(w.lessons);
  ImGui::Separator();
  for (const Lesson& l : lab.lessons()) {
    const std::size_t done = lab.progress().steps_passed(l.name), total = l.steps.size();
    char line[512];
    std::snprintf(line, sizeof line, "%s %s  (%zu/%zu)##%s", done >= total ? "\u2713" : "  ", l.title.in(ui.language).c_str(),
                  done, total, l.name.c_str());
    if (selectable(ui, line, lab.lesson() == &l)) {
      lab.close_lesson();  // a fresh run of the first step, not a move inside the current one
      lab.open_lesson(l.name, 0);
      ui.lesson_list = false;
    }
    record_item(ui, ("lesson " + l.name).c_str());
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", l.summary.in(ui.language).c_str());
  }
}

std::string action_text(const LessonAction& a, const Words& w, const Scenario& s) {
  switch (a.kind) {
    case ActionKind::kNone:
      return "";
    case ActionKind::kPlay:
      return w.press_play;
    case ActionKind::kWaitUntil:
      return std::string(w.wait_until) + " " + fmt_value(a.until_s) + " s";
    case ActionKind::kSlider: {
      const std::string label = widget_for_setting(a.key, s);
      return std::string(w.drag) + " '" + (label.empty() ? a.key : tr_shown(label.c_str())) + "' " + w.into + " [" + fmt_value(a.range_lo) +
             ", " + fmt_value(a.range_hi) + "]";
    }
    case ActionKind::kToggle: {
      const std::string label = widget_for_setting(a.key, s);
      return std::string(w.set_toggle) + " '" + (label.empty() ? a.key : tr_shown(label.c_str())) + "' = " + a.value_json;
    }
  }
  return "";
}

void draw_step(lab::Lab& lab, UiState& ui, const Words& w) {
  const Lesson& l = *lab.lesson();
  const std::size_t k = lab.lesson_step();
  const LessonStep& step = l.steps[k];
  const Language lang = ui.language;
  if (small_button(ui, w.back_list)) ui.lesson_list = true;
  record_item(ui, "lessons list");
  ImGui::SameLine();
  ImGui::TextDisabled(w.step_of, k + 1, l.steps.size());
  ImGui::TextWrapped("%s", l.title.in(lang).c_str());
  // The step buttons above the texts: a long verdict scrolls, they stay in reach.
  if (k == 0) ImGui::BeginDisabled();
  if (ImGui::Button(w.back)) lab.previous_step();
  record_item(ui, "lesson back");
  if (k == 0) ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button(w.restart)) lab.restart_step();
  record_item(ui, "lesson restart");
  ImGui::SameLine();
  const bool last = k + 1 >= l.steps.size();
  if (last) ImGui::BeginDisabled();
  if (ImGui::Button(w.next)) lab.next_step();
  record_item(ui, "lesson next");
  if (last) ImGui::EndDisabled();
  ImGui::Separator();
  ImGui::TextWrapped("%s", step.text.in(lang).c_str());

  const std::string act = action_text(step.action, w, lab.running());
  if (!act.empty()) {
    const bool done = lab.action_done();
    ImGui::TextColored(to_vec4(done ? colour::kLive : colour::kHighlight), "%s %s  (%s)", w.action, act.c_str(),
                       done ? w.done : w.todo);
    record_item(ui, "lesson action");
    // One panel at a time: the widget the step names is in the Controls tab (Play is always
    // in reach); this goes there, its section opened and scrolled to.
    if (ui.narrow && !done && !ui.highlight.empty() && ui.highlight != "play") {
      if (small_button(ui, tl("Show me"))) {
        ui.narrow_panel = NarrowPanel::kControls;
        ui.reveal_next = true;
      }
      record_item(ui, "lesson show");
    }
  }

  if (step.question) {
    ImGui::Spacing();
    ImGui::TextColored(to_vec4(colour::kCone), "%s", w.predict);
    ImGui::TextWrapped("%s", step.question->prompt.in(lang).c_str());
    const bool locked = lab.answer_locked();
    if (locked) ImGui::BeginDisabled();
    for (std::size_t i = 0; i < step.question->choices.size(); ++i) {
      const std::string label = step.question->choices[i].text.in(lang) + "##choice" + std::to_string(i);
      if (ImGui::RadioButton(label.c_str(), lab.answer() == static_cast<int>(i))) lab.choose_answer(static_cast<int>(i));
      record_item(ui, ("choice " + std::to_string(i + 1)).c_str());
    }
    if (locked) ImGui::EndDisabled();
    if (locked) ImGui::TextDisabled("%s", w.locked);
    else if (lab.answer() < 0) ImGui::TextDisabled("%s", w.answer_first);
  }

  ImGui::Spacing();
  ImGui::Separator();
  const lab::StepVerdict v = lab.step_verdict();
  const std::string unit = check_unit(step.check);
  const std::string stat = (step.check.stat.empty() ? check_stats(step.check.kind).front() : step.check.stat);
  ImGui::TextDisabled("%s %s.%s %s", w.check, check_kind_choices().name_of(step.check.kind), stat.c_str(),
                      bound_text(step.check).c_str());
  if (!lab.awaited_recording().empty()) {
    // The step's recording is on its way from the site (the page fetches it).
    if (ui.site.fetching.empty()) ImGui::TextWrapped(tr("Fetching %s from this site..."), lab.awaited_recording().c_str());
    fetch_progress(ui);
  } else if (!v.ready) {
    ImGui::Text("%s: t %.1f / %.1f %s, %s %s%s%s", w.measuring, lab.time_s(), v.span_end_s, w.seconds, w.measured,
                fmt_value(v.value_so_far).c_str(), unit.empty() ? "" : " ", unit.c_str());
    const float frac = v.span_end_s > 0 ? static_cast<float>(std::min(1.0, lab.time_s() / v.span_end_s)) : 0.0f;
    ImGui::ProgressBar(frac, ImVec2(-1.0f, 0), "");
  } else {
    const CheckResult& r = v.result;
    const ImU32 c = r.skipped ? colour::kRestart : r.passed ? colour::kLive : colour::kWarn;
    const char* head = r.skipped ? w.skipped : r.passed ? w.passed : w.failed;
    ImGui::TextColored(to_vec4(c), "%s %s", r.passed ? "\u2713" : r.skipped ? "-" : "\u2717", head);
    record_item(ui, "lesson verdict");
    if (!r.skipped)
      ImGui::TextWrapped("%s %s%s%s, %s %s", w.measured, fmt_value(r.value).c_str(), r.unit.empty() ? "" : " ",
                         r.unit.c_str(), w.bound, bound_text(step.check).c_str());
    if (!r.note.empty()) wrapped_coloured(IM_COL32(200, 200, 120, 255), r.note.c_str());
    if (step.question) {
      const auto& ch = step.question->choices;
      if (lab.answer() >= 0) {
        const QuestionChoice& mine = ch[static_cast<std::size_t>(lab.answer())];
        ImGui::TextColored(to_vec4(mine.correct ? colour::kLive : colour::kWarn), "%s %s", w.you_chose, mine.text.in(lang).c_str());
        ImGui::TextWrapped("%s", mine.explanation.in(lang).c_str());
      }
      for (const QuestionChoice& q : ch) {
        if (!q.correct || (lab.answer() >= 0 && &q == &ch[static_cast<std::size_t>(lab.answer())])) continue;
        ImGui::TextColored(to_vec4(colour::kLive), "%s %s", w.right, q.text.in(lang).c_str());
        ImGui::TextWrapped("%s", q.explanation.in(lang).c_str());
      }
    }
  }

}

}  // namespace

std::string widget_for_setting(const std::string& key, const Scenario& s, std::string* section) {
  auto in = [&](const char* sec, const char* label) {
    if (section) *section = sec;
    return std::string(label);
  };
  // motion.segments[N].field: the Motion section's sliders of that segment's type.
  if (key.rfind("motion.segments[", 0) == 0) {
    const std::size_t close = key.find(']');
    const std::string field = close == std::string::npos ? "" : key.substr(close + 2);
    const std::size_t n = close == std::string::npos ? 0 : static_cast<std::size_t>(std::atoi(key.c_str() + 16));
    const bool tumble = n < s.motion.segments.size() && s.motion.segments[n].type == SegmentType::kTumble;
    if (field == "rate_deg_s") return in("Motion", tumble ? tk("rate 1") : tk("spin rate"));
    if (field == "rate2_deg_s") return in("Motion", tk("rate 2"));
    if (field == "duration_s") return in("Motion", tk("duration"));
    return in("Motion", tk("type"));
  }
  static const struct {
    const char *key, *section, *label;
  } table[] = {{"duration_s", "Run", tk("duration")},
               {"seed", "Run", tk("seed")},
               {"magnetometer.noise_uT", "Sensor noise", tk("mag noise")},
               {"gyro.noise_deg_s", "Sensor noise", tk("gyro noise")},
               {"accelerometer.noise_m_s2", "Sensor noise", tk("accel noise")},
               {"gyro.rate_hz", "Sensor noise", tk("gyro rate")},
               {"magnetometer.rate_hz", "Sensor noise", tk("mag rate")},
               {"filter.propagation", "Filter", tk("propagation")},
               {"filter.r_uT", "Filter", tk("R (sigma)")},
               {"filter.q_uT2", "Filter", tk("Q (q)")},
               {"filter.p0_range_uT", "Filter", tk("P0 range")},
               {"filter.field_aid.enabled", "Filter", tk("|T| = B aid")},
               {"filter.field_aid.sigma_uT", "Filter", tk("aid sigma")},
               {"filter.field_aid.map_error_uT", "Filter", tk("map error")},
               {"filter.observable_update", "Filter", tk("observable update")},
               {"filter.bounded_prior", "Filter", tk("bounded prior")},
               {"magnetometer.hard_iron_uT", "Hard and soft iron", tk("hard iron x")}};
  for (const auto& row : table)
    if (key == row.key) return in(row.section, row.label);
  if (section) section->clear();
  return "";
}

void update_lesson_highlight(const lab::Lab& lab, UiState& ui) {
  const LessonStep* step = lab.current_step();
  const std::string id = step ? lab.lesson()->name + "#" + std::to_string(lab.lesson_step()) : "";
  if (id != ui.highlight_step) {
    ui.highlight_step = id;
    ui.highlight_reveal = !id.empty();
  }
  ui.highlight.clear();
  ui.highlight_section.clear();
  if (!step || lab.action_done()) return;
  if (step->action.kind == ActionKind::kPlay) ui.highlight = "play";
  else if (step->action.kind == ActionKind::kSlider || step->action.kind == ActionKind::kToggle)
    ui.highlight = widget_for_setting(step->action.key, lab.running(), &ui.highlight_section);
}

void draw_lessons(lab::Lab& lab, UiState& ui) {
  const Words& w = words(ui.language);
  int lang = ui.language == Language::kUk ? 1 : 0;
  ImGui::AlignTextToFramePadding();
  ImGui::TextDisabled("%s", w.language);
  ImGui::SameLine();
  if (radio(ui, "English", lang, 0)) ui.language = Language::kEn;
  ImGui::SameLine();
  if (radio(ui, "Українська", lang, 1)) ui.language = Language::kUk;
  lab.set_lesson_language(ui.language);
  ImGui::Separator();
  if (ui.lesson_list || !lab.lesson_active()) draw_list(lab, ui, w);
  else draw_step(lab, ui, w);
}

}  // namespace magcone::gui
