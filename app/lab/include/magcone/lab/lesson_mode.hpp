// Lesson mode's data outside the run: which steps a student has passed (persisted as a small
// JSON file natively, in localStorage in the page) and the page's lesson links
// (#lesson=NAME&step=K). The running lesson itself (step, answer, trackers) is in the Lab.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>

#include "magcone/lesson.hpp"

namespace magcone::lab {

struct LessonProgress {
  // Lesson name -> the steps (0-based) whose check passed at least once.
  std::map<std::string, std::set<std::size_t>> passed;
  bool step_passed(const std::string& lesson, std::size_t step) const;
  std::size_t steps_passed(const std::string& lesson) const;
};

// {"version": 1, "passed": {"rest-rank-3": [1, 2]}}, steps counted from 1 as in links.
std::string progress_to_json(const LessonProgress& p);
// Unreadable text gives an empty progress and `error` says why (a broken file must not
// stop the lab); unknown lesson names are kept (a newer lab may have more lessons).
LessonProgress progress_from_json(const std::string& text, std::string* error = nullptr);
bool save_progress_file(const LessonProgress& p, const std::string& path, std::string* error = nullptr);
LessonProgress load_progress_file(const std::string& path, std::string* error = nullptr);
// $XDG_CONFIG_HOME/magcone/progress.json, else ~/.config/magcone/progress.json ("" when
// neither variable is set).
std::string default_progress_path();

// A lesson link: "#lesson=NAME&step=K" (the '#' optional, parameters in either order, step
// from 1, default 1). Not a lesson link (a scenario link, empty): nullopt. A lesson link
// with a bad step or name: error set.
struct LessonLink {
  std::string lesson;
  std::size_t step = 1;  // from 1
  std::string error;
};
std::optional<LessonLink> parse_lesson_hash(std::string_view hash);
// "lesson=NAME&step=K", with "&lang=uk" when the texts are Ukrainian (without '#').
std::string lesson_hash(const std::string& lesson, std::size_t step_from_1, Language language = Language::kEn);
// The language a link asks for ("lang=en" or "lang=uk" among its parameters, alone or
// beside a lesson); nullopt when it names none or another.
std::optional<Language> parse_hash_language(std::string_view hash);

}  // namespace magcone::lab
