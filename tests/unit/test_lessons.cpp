// Lessons (lesson.hpp, lesson_io.hpp): the built-in lessons parse, every text is in both
// languages (the Ukrainian really translated), a lesson survives JSON -> Lesson -> JSON,
// malformed lessons are refused with their key path, every step's scenario resolves, and
// the check evaluator measures what it says (bounds, NaN, a rank on a short run). The
// lessons' own checks run in the CLI tests (magcone-cli lessons check).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "magcone/io/lesson_io.hpp"
#include "magcone/io/scenario_io.hpp"

using namespace magcone;
using magcone::io::Json;

namespace {

Scenario preset_from_assets(const std::string& name) {
  return io::load_scenario(std::string(MAGCONE_ASSETS_DIR) + "/scenarios/" + name + ".json");
}

// A small valid lesson to break one piece at a time.
Json minimal_lesson() {
  return Json::parse(R"({
    "name": "foo",
    "title": {"en": "Title", "uk": "Назва"},
    "summary": {"en": "Summary", "uk": "Підсумок"},
    "steps": [
      {"text": {"en": "At rest.", "uk": "У спокої."},
       "setup": {"preset": "static", "set": ["duration_s=5"]},
       "action": {"kind": "slider", "key": "magnetometer.noise_uT", "range": [0.1, 1], "headless_value": 0.5},
       "question": {"prompt": {"en": "Rank?", "uk": "Ранг?"},
                    "choices": [{"text": {"en": "3", "uk": "3"}, "explanation": {"en": "Yes.", "uk": "Так."}, "correct": true},
                                {"text": {"en": "6", "uk": "6"}, "explanation": {"en": "No.", "uk": "Ні."}}]},
       "check": {"kind": "rank", "stat": "constant", "from_s": 1, "min": 3, "max": 3}},
      {"text": {"en": "Still.", "uk": "Досі."},
       "setup": {"keep": true},
       "check": {"kind": "hard_iron_error", "stat": "min", "from_s": 1, "min": 10}}
    ]})");
}

std::string parse_error(const Json& j) {
  try {
    io::parse_lesson(j.dump(), "lessons/foo.json");
  } catch (const io::SettingsError& e) {
    return e.what();
  }
  return "(no error)";
}

std::vector<const LocalText*> texts_of(const Lesson& l) {
  std::vector<const LocalText*> t{&l.title, &l.summary};
  for (const LessonStep& s : l.steps) {
    t.push_back(&s.text);
    if (s.setup.replay) t.push_back(&s.setup.replay->missing);
    if (s.question) {
      t.push_back(&s.question->prompt);
      for (const QuestionChoice& c : s.question->choices) {
        t.push_back(&c.text);
        t.push_back(&c.explanation);
      }
    }
  }
  return t;
}

bool has_cyrillic(const std::string& s) {
  // UTF-8 of U+0400..U+04FF starts with 0xD0..0xD3.
  for (unsigned char c : s)
    if (c >= 0xD0 && c <= 0xD3) return true;
  return false;
}

bool has_digit_or_letter(const std::string& s) {
  for (unsigned char c : s)
    if (std::isalnum(c)) return true;
  return false;
}

}  // namespace

TEST(Lessons, AtLeastTwelveBuiltInWithUniqueNames) {
  const std::vector<Lesson> lessons = io::builtin_lessons();
  EXPECT_GE(lessons.size(), 12u);
  std::set<std::string> names;
  for (const Lesson& l : lessons) {
    EXPECT_TRUE(names.insert(l.name).second) << l.name;
    EXPECT_FALSE(l.steps.empty()) << l.name;
  }
  for (const char* n : {"cone-one-reading", "cone-pitch-gravity", "hard-iron-moves-cone", "rest-rank-3", "one-axis-rank-5",
                        "level-turn", "field-aid", "changing-axis-rank-6", "paper-tuning", "exact-vs-first-order",
                        "constant-q-overconfident", "broad-magnet"})
    EXPECT_TRUE(names.count(n)) << "missing lesson " << n;
}

TEST(Lessons, EveryTextIsInBothLanguagesAndTheUkrainianIsTranslated) {
  for (const Lesson& l : io::builtin_lessons()) {
    for (const LocalText* t : texts_of(l)) {
      EXPECT_FALSE(t->en.empty()) << l.name;
      EXPECT_FALSE(t->uk.empty()) << l.name << ": no Ukrainian for \"" << t->en << "\"";
      // Short texts that are only numbers ("3", "6") read the same in both languages.
      if (has_digit_or_letter(t->en) && t->en.find_first_not_of("0123456789 .,") != std::string::npos) {
        EXPECT_NE(t->uk, t->en) << l.name << ": the Ukrainian equals the English: \"" << t->en << "\"";
        EXPECT_TRUE(has_cyrillic(t->uk)) << l.name << ": no Cyrillic in \"" << t->uk << "\"";
      }
    }
  }
}

TEST(Lessons, UkrainianUsesThePapersTerms) {
  // The seed paper's words: спостережуваність, (власного) магнітного поля об’єкта, фільтр Калмана,
  // матриця коваріацій, конус невизначеності, ДКШ.
  std::string all;
  for (const Lesson& l : io::builtin_lessons())
    for (const LocalText* t : texts_of(l)) all += t->uk + "\n";
  for (const char* term : {"спостережуван", "магнітного поля об’єкта", "фільтр", "Калмана", "коваріац", "конус", "ДКШ",
                           "матриця прогнозу", "правилом трьох сигм"})
    EXPECT_NE(all.find(term), std::string::npos) << "no lesson uses the paper's term " << term;
  // And not the English loan words the paper does not use.
  for (const char* loan : {"хард", "гіроскоп"}) EXPECT_EQ(all.find(loan), std::string::npos) << loan;
}

TEST(Lessons, RoundTripThroughJson) {
  for (const Lesson& l : io::builtin_lessons()) {
    const Json first = io::lesson_to_json(l);
    const Lesson again = io::parse_lesson(first.dump(), "round trip");
    EXPECT_EQ(io::lesson_to_json(again), first) << l.name;
    EXPECT_EQ(again.steps.size(), l.steps.size());
  }
  const Lesson m = io::parse_lesson(minimal_lesson().dump(), "minimal");
  EXPECT_EQ(io::lesson_to_json(io::parse_lesson(io::lesson_to_json(m).dump(), "again")), io::lesson_to_json(m));
  EXPECT_EQ(m.steps[0].action.kind, ActionKind::kSlider);
  EXPECT_EQ(m.steps[0].action.override_assignment().rfind("magnetometer.noise_uT=0.5", 0), 0u);
  EXPECT_TRUE(m.steps[1].setup.keep);
  ASSERT_TRUE(m.steps[0].question.has_value());
  EXPECT_TRUE(m.steps[0].question->choices[0].correct);
  EXPECT_EQ(m.steps[0].question->choices[1].explanation.in(Language::kUk), "Ні.");
}

TEST(Lessons, MalformedLessonsNameTheKeyPath) {
  struct Case {
    std::function<void(Json&)> edit;
    std::string message;
  };
  const std::vector<Case> cases{
      {[](Json& j) { j["steps"][1]["check"]["kind"] = "x"; },
       "lessons/foo.json: steps[1].check.kind: unknown value \"x\" (rank, heading_error"},
      {[](Json& j) { j["steps"][0]["check"]["stat"] = "mean"; }, "lessons/foo.json: steps[0].check.stat: unknown value \"mean\""},
      {[](Json& j) { j["steps"][0]["check"]["axis"] = "x"; }, "steps[0].check.axis: not used by check kind rank"},
      {[](Json& j) { j["steps"][0]["bogus"] = 1; }, "lessons/foo.json: steps[0].bogus: unknown key"},
      {[](Json& j) { j["title"].erase("uk"); }, "lessons/foo.json: title.uk: missing"},
      {[](Json& j) { j["steps"][1]["text"]["uk"] = " "; }, "steps[1].text.uk: must not be empty"},
      {[](Json& j) { j["steps"][0]["question"]["choices"][1]["correct"] = true; },
       "steps[0].question.choices: exactly one choice must be correct (2 are)"},
      {[](Json& j) { j["steps"][0]["question"]["choices"] = Json::array(); }, "steps[0].question.choices: must hold 2 to 4 items"},
      {[](Json& j) { j["steps"][0]["setup"] = Json{{"keep", true}}; }, "steps[0].setup.keep: the first step has no run to keep"},
      {[](Json& j) { j["steps"][0]["setup"]["keep"] = true; }, "steps[0].setup: needs exactly one of preset, scenario, keep, replay"},
      {[](Json& j) { j["steps"][0]["check"].erase("min"); j["steps"][0]["check"].erase("max"); },
       "steps[0].check: needs a bound: min, max or both"},
      {[](Json& j) { j["steps"][0]["check"]["min"] = 4; }, "steps[0].check.max: must not be below min"},
      {[](Json& j) { j["steps"][0]["action"]["headless_value"] = 2; }, "steps[0].action.headless_value: must lie in range"},
      {[](Json& j) { j["steps"][0]["action"]["kind"] = "drag"; }, "steps[0].action.kind: unknown value \"drag\""},
      {[](Json& j) { j["steps"][0]["setup"]["set"] = Json::array({"duration_s"}); }, "steps[0].setup.set[0]: must be KEY=VALUE"},
      {[](Json& j) { j["steps"][0]["setup"].erase("preset"); j["steps"][0]["setup"]["scenario"] = Json{{"duration_s", -1}}; },
       "steps[0].setup.scenario: duration_s"},
      {[](Json& j) { j["steps"][0]["check"]["kind"] = "replay"; j["steps"][0]["check"].erase("from_s"); j["steps"][0]["check"]["stat"] = "heading_rmse_deg"; },
       "steps[0].check.kind: kind replay needs setup.replay"},
      {[](Json& j) { j["steps"][1]["setup"]["set"] = Json::array({"seed=2"}); }, "steps[1].setup.set: a kept run takes no overrides"},
      {[](Json& j) {
         j["steps"][0]["setup"] = Json{{"replay", {{"file", "broad/x.csv"}, {"missing", {{"en", "get it"}, {"uk", "візьміть"}}}}}};
         j["steps"][0]["check"] = Json{{"kind", "replay"}, {"relative_to", "vqf"},
                                       {"compare", {{"set", {"filter.gate.enabled=false"}}}}, {"max", 1}};
       },
       "steps[0].check.compare: a replay check divides by a baseline (relative_to) or by a second run (compare), not both"},
      {[](Json& j) { j["steps"][1]["action"] = Json{{"kind", "toggle"}, {"key", "filter.gate.enabled"}, {"value", true}}; },
       "steps[1].action: a kept run takes no slider or toggle"},
      {[](Json& j) { j["name"] = "Foo Bar"; }, "lessons/foo.json: name: must be lower-case letters"},
      {[](Json& j) { j["steps"] = Json::array(); }, "lessons/foo.json: steps: must hold 1 to 100 items"},
  };
  EXPECT_EQ(parse_error(minimal_lesson()), "(no error)");
  for (const Case& c : cases) {
    Json j = minimal_lesson();
    c.edit(j);
    const std::string got = parse_error(j);
    EXPECT_NE(got.find(c.message), std::string::npos) << "expected \"" << c.message << "\", got \"" << got << "\"";
  }
  // Text that is not JSON, and a key given twice.
  try {
    io::parse_lesson("{\"name\": \"foo\", \"name\": \"bar\"}", "lessons/foo.json");
    ADD_FAILURE() << "a duplicate key passed";
  } catch (const io::SettingsError& e) {
    EXPECT_NE(std::string(e.what()).find("lessons/foo.json: name: duplicate key"), std::string::npos) << e.what();
  }
  EXPECT_THROW(io::parse_lesson("{", "lessons/foo.json"), io::SettingsError);
}

TEST(Lessons, EveryStepsScenarioResolvesAndABadOneNamesItsPath) {
  for (const Lesson& l : io::builtin_lessons())
    for (std::size_t i = 0; i < l.steps.size(); ++i)
      if (!l.steps[i].setup.replay) {
        EXPECT_NO_THROW(io::step_scenario(l, i, preset_from_assets, l.name)) << l.name << " step " << i;
      }

  Lesson m = io::parse_lesson(minimal_lesson().dump(), "lessons/foo.json");
  const Scenario s = io::step_scenario(m, 1, preset_from_assets, "lessons/foo.json");
  EXPECT_DOUBLE_EQ(s.duration_s, 5.0);                 // set of step 0, kept
  EXPECT_DOUBLE_EQ(s.magnetometer.noise_uT, 0.5);      // its slider's headless value
  m.steps[0].setup.set = {"filter.nope=1"};
  try {
    io::step_scenario(m, 1, preset_from_assets, "lessons/foo.json");
    ADD_FAILURE() << "an unknown key passed";
  } catch (const io::SettingsError& e) {
    EXPECT_NE(std::string(e.what()).find("lessons/foo.json: steps[0].setup.set[0]: "), std::string::npos) << e.what();
  }
  m.steps[0].setup.preset = "nope";
  try {
    io::step_scenario(m, 0, preset_from_assets, "lessons/foo.json");
    ADD_FAILURE() << "an unknown preset passed";
  } catch (const io::SettingsError& e) {
    EXPECT_NE(std::string(e.what()).find("lessons/foo.json: steps[0].setup.preset: "), std::string::npos) << e.what();
  }
}

TEST(Lessons, JudgeHoldsTheBoundAndNaNNeverPasses) {
  LessonCheck c;
  c.min = 2.0;
  c.max = 3.0;
  EXPECT_TRUE(judge(c, 2.0, "").passed);
  EXPECT_TRUE(judge(c, 3.0, "").passed);
  EXPECT_FALSE(judge(c, 3.0001, "").passed);
  EXPECT_FALSE(judge(c, 1.9, "").passed);
  EXPECT_FALSE(judge(c, std::nan(""), "").passed);
  EXPECT_EQ(bound_text(c), "in [2, 3]");
  c.min.reset();
  EXPECT_TRUE(judge(c, -1e9, "").passed);
  EXPECT_EQ(bound_text(c), "<= 3");
}

TEST(Lessons, TrackerMeasuresRankAndHardIronOnAShortRun) {
  Scenario s = preset_from_assets("rest-spin-tumble");  // rest 10 s, spin x 20 s, tumble
  LessonCheck rank;
  rank.kind = CheckKind::kRank;
  rank.stat = "constant";
  rank.from_s = 1.0;
  rank.to_s = 9.0;
  std::string note;
  EXPECT_EQ(measure_simulated(rank, s, note), 3.0);
  rank.to_s = 25.0;  // into the spin: no longer constant
  EXPECT_TRUE(std::isnan(measure_simulated(rank, s, note)));
  EXPECT_NE(note.find("rank not constant: 3 to 5"), std::string::npos) << note;
  rank.stat = "first_reach_s";
  rank.reach = 6;
  rank.from_s = 0.0;
  rank.to_s = 60.0;
  const double t6 = measure_simulated(rank, s, note);
  EXPECT_GT(t6, 30.0);  // the tumble starts at 30 s
  EXPECT_LT(t6, 34.0);

  LessonCheck hi;
  hi.kind = CheckKind::kHardIronError;
  hi.stat = "max";
  hi.from_s = 50.0;
  hi.to_s = 60.0;
  EXPECT_LT(measure_simulated(hi, s, note), 1.0);
  hi.stat = "min";
  hi.from_s = 2.0;
  hi.to_s = 9.0;
  EXPECT_GT(measure_simulated(hi, s, note), 10.0);
}

TEST(Lessons, SchemaTableCoversEveryKeyTheParserReads) {
  const std::string md = io::lesson_schema_markdown();
  for (const char* key : {"setup.preset", "setup.scenario", "setup.keep", "setup.replay.file", "setup.set[]", "action.kind",
                          "action.range", "action.headless_value", "question.choices[]", "check.kind", "check.stat",
                          "check.compare.set[]", "check.min, .max", "check.relative_to", "check.reach"})
    EXPECT_NE(md.find(key), std::string::npos) << key;
  for (const auto& [kind, name] : check_kind_choices().items) {
    EXPECT_NE(md.find(name), std::string::npos) << name;
    for (const std::string& stat : check_stats(kind)) EXPECT_NE(md.find(stat), std::string::npos) << stat;
  }
}

namespace {

// The README's text between "<!-- NAME:begin -->" and "<!-- NAME:end -->".
std::string readme_block(const std::string& name) {
  std::ifstream in(std::string(MAGCONE_SOURCE_DIR) + "/README.md", std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str(), b = "<!-- " + name + ":begin -->\n", e = "<!-- " + name + ":end -->";
  const std::size_t i = s.find(b), j = s.find(e);
  if (i == std::string::npos || j == std::string::npos || j < i) return "(no " + name + " markers in README.md)";
  return s.substr(i + b.size(), j - i - b.size());
}

}  // namespace

TEST(Lessons, ReadmeListAndSchemaMatchTheCode) {
  const char* fix = "run scripts/readme-tables (magcone-cli lessons list --markdown, lessons schema)";
  EXPECT_EQ(readme_block("lesson-list"), io::lesson_list_markdown(io::builtin_lessons())) << fix;
  EXPECT_EQ(readme_block("lesson-schema-table"), io::lesson_schema_markdown()) << fix;
}
