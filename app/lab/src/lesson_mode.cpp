// Lesson progress and links (lesson_mode.hpp).
#include "magcone/lab/lesson_mode.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace magcone::lab {

bool LessonProgress::step_passed(const std::string& lesson, std::size_t step) const {
  const auto it = passed.find(lesson);
  return it != passed.end() && it->second.count(step) > 0;
}

std::size_t LessonProgress::steps_passed(const std::string& lesson) const {
  const auto it = passed.find(lesson);
  return it == passed.end() ? 0 : it->second.size();
}

std::string progress_to_json(const LessonProgress& p) {
  nlohmann::json j;
  j["version"] = 1;
  nlohmann::json passed = nlohmann::json::object();
  for (const auto& [name, steps] : p.passed) {
    nlohmann::json list = nlohmann::json::array();
    for (std::size_t s : steps) list.push_back(s + 1);
    passed[name] = list;
  }
  j["passed"] = passed;
  return j.dump(2) + "\n";
}

LessonProgress progress_from_json(const std::string& text, std::string* error) {
  LessonProgress p;
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return LessonProgress{};
  };
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return fail("progress: not a JSON object");
  if (!j.contains("passed") || !j["passed"].is_object()) return fail("progress: no \"passed\" object");
  for (const auto& [name, steps] : j["passed"].items()) {
    if (!steps.is_array()) return fail("progress: passed." + name + ": not an array");
    for (const auto& s : steps) {
      if (!s.is_number_unsigned() || s.get<std::size_t>() < 1) return fail("progress: passed." + name + ": steps count from 1");
      p.passed[name].insert(s.get<std::size_t>() - 1);
    }
  }
  if (error) error->clear();
  return p;
}

bool save_progress_file(const LessonProgress& p, const std::string& path, std::string* error) {
  std::error_code ec;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (f) f << progress_to_json(p);
  if (!f) {
    if (error) *error = "cannot write " + path;
    return false;
  }
  return true;
}

LessonProgress load_progress_file(const std::string& path, std::string* error) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    if (error) error->clear();  // no file yet: nothing passed, not an error
    return {};
  }
  std::ostringstream os;
  os << f.rdbuf();
  std::string why;
  LessonProgress p = progress_from_json(os.str(), &why);
  if (error) *error = why.empty() ? "" : path + ": " + why;
  return p;
}

std::string default_progress_path() {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  if (xdg && *xdg) return std::string(xdg) + "/magcone/progress.json";
  const char* home = std::getenv("HOME");
  if (home && *home) return std::string(home) + "/.config/magcone/progress.json";
  return "";
}

namespace {

// Calls f(key, value) for every "key=value" of a hash "#a=1&b=2" (the '#' optional).
template <class F>
void for_each_hash_parameter(std::string_view hash, F f) {
  if (!hash.empty() && hash.front() == '#') hash.remove_prefix(1);
  while (!hash.empty()) {
    const std::size_t amp = hash.find('&');
    const std::string_view part = hash.substr(0, amp);
    hash = amp == std::string_view::npos ? std::string_view{} : hash.substr(amp + 1);
    const std::size_t eq = part.find('=');
    if (eq != std::string_view::npos) f(part.substr(0, eq), part.substr(eq + 1));
  }
}

}  // namespace

std::optional<LessonLink> parse_lesson_hash(std::string_view hash) {
  std::optional<std::string> lesson, step;
  for_each_hash_parameter(hash, [&](std::string_view key, std::string_view value) {
    if (key == "lesson") lesson = std::string(value);
    else if (key == "step") step = std::string(value);
  });
  if (!lesson) return std::nullopt;
  LessonLink link;
  link.lesson = *lesson;
  bool name_ok = !link.lesson.empty() && link.lesson.size() <= 64;
  for (char c : link.lesson) name_ok = name_ok && ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-');
  if (!name_ok) {
    link.error = "lesson link: not a lesson name: '" + link.lesson.substr(0, 64) + "'";
    return link;
  }
  if (step) {
    bool ok = !step->empty() && step->size() <= 3;
    for (char c : *step) ok = ok && c >= '0' && c <= '9';
    link.step = ok ? static_cast<std::size_t>(std::stoul(*step)) : 0;
    if (link.step < 1) link.error = "lesson link: step must be a number from 1, got '" + step->substr(0, 16) + "'";
  }
  return link;
}

std::string lesson_hash(const std::string& lesson, std::size_t step_from_1, Language language) {
  return "lesson=" + lesson + "&step=" + std::to_string(step_from_1) + (language == Language::kUk ? "&lang=uk" : "");
}

std::optional<Language> parse_hash_language(std::string_view hash) {
  std::optional<Language> found;
  for_each_hash_parameter(hash, [&](std::string_view key, std::string_view value) {
    if (key == "lang" && value == "uk") found = Language::kUk;
    else if (key == "lang" && value == "en") found = Language::kEn;
  });
  return found;
}

}  // namespace magcone::lab
