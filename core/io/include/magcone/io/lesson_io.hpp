// Lesson files (assets/lessons/*.json, embedded at build time in MAGCONE_LESSON_ORDER) <->
// Lesson (lesson.hpp), read strictly: unknown keys, wrong types, missing texts in either
// language, a question without exactly one right choice, a statistic the check's kind does
// not have, ... are a SettingsError naming the source and the key path
// ("lessons/foo.json: steps[2].check.kind: unknown value \"x\" (rank, heading_error, ...)").
// Then the steps headless: a step's scenario (its preset or inline scenario, or the
// previous step's for keep, with set and the action's headless value applied), and its
// check measured on that run (or on a replay of a recording under the data folder).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "magcone/io/json_settings.hpp"
#include "magcone/lesson.hpp"
#include "magcone/replay.hpp"

namespace magcone::io {

Lesson parse_lesson(const std::string& text, const std::string& source);
Json lesson_to_json(const Lesson& lesson);

struct EmbeddedLesson {
  const char* name;
  const char* json;
};
// The lesson files as built in (generated from assets/lessons by core/io/cmake/embed_lessons.cmake).
const std::vector<EmbeddedLesson>& embedded_lessons();
// Every embedded lesson parsed, in order; source names are "lessons/NAME.json".
std::vector<Lesson> builtin_lessons();

// A preset scenario by name (the CLI reads assets/scenarios, the lab has them embedded);
// throws for an unknown name.
using PresetResolver = std::function<Scenario(const std::string& name)>;

struct LessonContext {
  PresetResolver preset;
  std::string data_dir;  // where setup.replay.file is looked up (../shared/data, MAGCONE_DATA)
};

// The scenario step `step` runs (not for replay steps): SettingsError with the lesson's
// source and the key path of whatever does not apply ("steps[1].setup.set[0]: ...").
Scenario step_scenario(const Lesson& lesson, std::size_t step, const PresetResolver& preset, const std::string& source);

// A replay step's metric from the finished replay's summary (replay_value), divided by (or
// minus) the same metric on a second replay of `recording` with settings and then
// check.compare_set applied, when the check compares: what switching one addition off does.
// NaN with note when the metric is not there; SettingsError for an override that does not apply.
double replay_check_value(const LessonCheck& check, const ReplaySummary& summary, const Recording& recording,
                          const ReplaySettings& settings, std::string& note);

// Runs the step headless and measures its check.
CheckResult check_step(const Lesson& lesson, std::size_t step, const LessonContext& context, const std::string& source,
                       Language language = Language::kEn);

// The lesson schema as a settings-style Markdown table (README "Lessons") and the list of
// the built-in lessons.
struct LessonSchemaRow {
  std::string path, type, doc;
};
const std::vector<LessonSchemaRow>& lesson_schema_rows();
std::string lesson_schema_markdown();
std::string lesson_list_markdown(const std::vector<Lesson>& lessons);

}  // namespace magcone::io
