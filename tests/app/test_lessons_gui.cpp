// Lesson mode: the Lab opens a step as it loads a preset, its CheckTracker gives the verdict
// from the Lab's own stepping, Next / Back / Restart step move and keep runs as the lesson's
// setups say, progress survives a save and a load, lesson links parse; and the real Lessons
// tab (gui::draw_app) answers, highlights and navigates under synthetic clicks.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "imgui_harness.hpp"
#include "magcone/io/scenario_io.hpp"
#include "magcone/lab/lesson_mode.hpp"

namespace {

using magcone::test::describe;
using magcone::test::ImGuiApp;
namespace lab = magcone::lab;

float cx(const magcone::gui::ItemRect& r) { return 0.5f * (r.x0 + r.x1); }
float cy(const magcone::gui::ItemRect& r) { return 0.5f * (r.y0 + r.y1); }

TEST(LessonLab, OpeningAStepLoadsItsScenarioPaused) {
  lab::Lab l;
  l.set_playing(true);
  ASSERT_TRUE(l.open_lesson("rest-rank-3", 0));
  EXPECT_EQ(l.preset_name(), "static");
  EXPECT_EQ(l.running().name, "static");
  EXPECT_FALSE(l.playing());
  EXPECT_EQ(l.answer(), -1);
  EXPECT_FALSE(l.answer_locked());
  EXPECT_FALSE(l.step_verdict().ready);
  EXPECT_FALSE(l.open_lesson("rest-rank-3", 9)) << "no step 10";
  EXPECT_FALSE(l.open_lesson("no-such-lesson", 0));
  EXPECT_TRUE(l.message_is_error());
}

TEST(LessonLab, TheTrackerGivesTheVerdictAfterTheRunAndMarksProgress) {
  lab::Lab l;
  ASSERT_TRUE(l.open_lesson("rest-rank-3", 0));
  EXPECT_TRUE(l.choose_answer(1));
  l.set_playing(true);
  EXPECT_TRUE(l.answer_locked());
  EXPECT_FALSE(l.choose_answer(0)) << "the answer is locked once the run goes";
  EXPECT_EQ(l.answer(), 1);
  l.run_until(30.0);
  lab::StepVerdict v = l.step_verdict();
  EXPECT_FALSE(v.ready) << "the check spans 1 to 60 s";
  EXPECT_DOUBLE_EQ(v.value_so_far, 3.0);
  EXPECT_DOUBLE_EQ(v.span_end_s, 60.0);
  EXPECT_FALSE(l.take_progress_changed());
  l.run_until(60.0);
  v = l.step_verdict();
  ASSERT_TRUE(v.ready);
  EXPECT_TRUE(v.result.passed);
  EXPECT_DOUBLE_EQ(v.result.value, 3.0);
  EXPECT_TRUE(l.progress().step_passed("rest-rank-3", 0));
  EXPECT_TRUE(l.take_progress_changed());
  EXPECT_FALSE(l.take_progress_changed()) << "once per change";
}

TEST(LessonLab, AFailedCheckSaysWhatWasMeasured) {
  // The same rank check on a spinning run: rank 5, not 3.
  lab::Lab l;
  ASSERT_TRUE(l.open_lesson("rest-rank-3", 0));
  l.edited() = magcone::io::apply_override(l.edited(), "motion.segments[0].type=\"spin\"");
  ASSERT_EQ(l.edited_changed(), lab::ChangeKind::kRestart);
  l.run_until(60.0);
  const lab::StepVerdict v = l.step_verdict();
  ASSERT_TRUE(v.ready);
  EXPECT_FALSE(v.result.passed);
  EXPECT_GT(v.result.value, 3.0);
  EXPECT_FALSE(l.progress().step_passed("rest-rank-3", 0));
}

TEST(LessonLab, NextKeepsAKeptRunBackKeepsItRestartStepStartsAgain) {
  lab::Lab l;
  ASSERT_TRUE(l.open_lesson("rest-rank-3", 0));
  ASSERT_TRUE(l.lesson()->steps[1].setup.keep);
  l.run_until(60.0);
  const unsigned run = l.run_id();
  ASSERT_TRUE(l.next_step());
  EXPECT_EQ(l.lesson_step(), 1u);
  EXPECT_EQ(l.run_id(), run) << "a kept step keeps the run";
  EXPECT_NEAR(l.time_s(), 60.0, 0.02);
  // Its own tracker watched the run from t = 0: the verdict is there at once.
  lab::StepVerdict v = l.step_verdict();
  ASSERT_TRUE(v.ready);
  EXPECT_TRUE(v.result.passed) << v.result.value << " " << v.result.note;
  ASSERT_TRUE(l.previous_step());
  EXPECT_EQ(l.lesson_step(), 0u);
  EXPECT_EQ(l.run_id(), run);
  EXPECT_TRUE(l.step_verdict().ready);
  l.restart_step();
  EXPECT_NE(l.run_id(), run);
  EXPECT_LT(l.time_s(), 0.02);
  EXPECT_FALSE(l.step_verdict().ready);
  EXPECT_FALSE(l.previous_step()) << "no step before the first";
  // The last step has no Next.
  ASSERT_TRUE(l.open_lesson("rest-rank-3", l.lesson()->steps.size() - 1));
  EXPECT_FALSE(l.next_step());
}

TEST(LessonLab, ASliderActionIsLeftToTheStudentUnlessAsked) {
  // field-aid: a step whose action drags the map error into a range.
  lab::Lab l;
  const magcone::Lesson* lesson = l.find_lesson("field-aid");
  ASSERT_NE(lesson, nullptr);
  std::size_t k = 0;
  while (k < lesson->steps.size() && lesson->steps[k].action.kind != magcone::ActionKind::kSlider) ++k;
  ASSERT_LT(k, lesson->steps.size());
  const magcone::LessonAction& a = lesson->steps[k].action;
  ASSERT_TRUE(l.open_lesson("field-aid", k));
  EXPECT_FALSE(l.action_done()) << a.key << " starts outside [" << a.range_lo << ", " << a.range_hi << "]";
  ASSERT_TRUE(l.open_lesson("field-aid", k, true));
  EXPECT_TRUE(l.action_done()) << "the headless value is in the range";
}

TEST(LessonProgress, SaveAndLoadRoundTrip) {
  lab::LessonProgress p;
  p.passed["rest-rank-3"] = {0, 2};
  p.passed["field-aid"] = {1};
  const std::string path = (std::filesystem::temp_directory_path() / "magcone-test-progress" / "progress.json").string();
  std::filesystem::remove_all(std::filesystem::path(path).parent_path());
  std::string why;
  ASSERT_TRUE(lab::save_progress_file(p, path, &why)) << why;
  const lab::LessonProgress q = lab::load_progress_file(path, &why);
  EXPECT_TRUE(why.empty()) << why;
  EXPECT_EQ(q.passed, p.passed);
  EXPECT_EQ(q.steps_passed("rest-rank-3"), 2u);
  EXPECT_TRUE(q.step_passed("rest-rank-3", 2));
  EXPECT_FALSE(q.step_passed("rest-rank-3", 1));
  EXPECT_NE(lab::progress_to_json(p).find("\"rest-rank-3\": [\n      1,\n      3"), std::string::npos)
      << "steps count from 1 in the file: " << lab::progress_to_json(p);
  // A broken file: no progress, and a reason; a missing one: no progress, no error.
  { std::ofstream(path) << "{\"passed\": {\"x\": [0]}}"; }
  EXPECT_TRUE(lab::load_progress_file(path, &why).passed.empty());
  EXPECT_NE(why.find("count from 1"), std::string::npos) << why;
  std::filesystem::remove(path);
  EXPECT_TRUE(lab::load_progress_file(path, &why).passed.empty());
  EXPECT_TRUE(why.empty());
}

TEST(LessonLink, HashParsing) {
  auto l = lab::parse_lesson_hash("#lesson=rest-rank-3&step=2");
  ASSERT_TRUE(l);
  EXPECT_EQ(l->lesson, "rest-rank-3");
  EXPECT_EQ(l->step, 2u);
  EXPECT_TRUE(l->error.empty());
  l = lab::parse_lesson_hash("step=3&lesson=field-aid");
  ASSERT_TRUE(l);
  EXPECT_EQ(l->lesson, "field-aid");
  EXPECT_EQ(l->step, 3u);
  l = lab::parse_lesson_hash("#lesson=cone-one-reading");
  ASSERT_TRUE(l);
  EXPECT_EQ(l->step, 1u);
  EXPECT_FALSE(lab::parse_lesson_hash("#z=AbCd").has_value()) << "a scenario link";
  EXPECT_FALSE(lab::parse_lesson_hash("").has_value());
  EXPECT_FALSE(lab::parse_lesson_hash("#lesson=x&step=0")->error.empty());
  EXPECT_FALSE(lab::parse_lesson_hash("#lesson=x&step=2a")->error.empty());
  EXPECT_FALSE(lab::parse_lesson_hash("#lesson=<script>")->error.empty());
  EXPECT_EQ(lab::lesson_hash("rest-rank-3", 2), "lesson=rest-rank-3&step=2");
  EXPECT_EQ(lab::lesson_hash("rest-rank-3", 2, magcone::Language::kUk), "lesson=rest-rank-3&step=2&lang=uk");
  EXPECT_EQ(lab::parse_hash_language("#lesson=rest-rank-3&step=2&lang=uk"), magcone::Language::kUk);
  EXPECT_EQ(lab::parse_hash_language("#lang=en"), magcone::Language::kEn);
  EXPECT_EQ(lab::parse_hash_language("lang=uk&lesson=field-aid"), magcone::Language::kUk);
  EXPECT_FALSE(lab::parse_hash_language("#lesson=field-aid&step=1").has_value());
  EXPECT_FALSE(lab::parse_hash_language("#lang=de").has_value()) << "not a language of the lessons";
  EXPECT_FALSE(lab::parse_hash_language("#z=AbCdlang=uk").has_value());
  EXPECT_EQ(lab::parse_lesson_hash("#lesson=field-aid&step=2&lang=uk")->step, 2u) << "lang= leaves the step alone";
  const auto back = lab::parse_lesson_hash(lab::lesson_hash("level-turn", 3));
  EXPECT_EQ(back->lesson, "level-turn");
  EXPECT_EQ(back->step, 3u);
}

TEST(LessonGui, ListOpensAStepTheAnswerIsClickedAndNextMoves) {
  ImGuiApp app;
  app.ui.right_tab = magcone::gui::RightTab::kLessons;
  app.ui.tab_request = true;
  app.frames(2);
  const auto item = app.rect("lesson rest-rank-3");
  app.click(cx(item), cy(item));
  app.frame();
  ASSERT_TRUE(app.lab.lesson_active()) << describe(item);
  EXPECT_EQ(app.lab.lesson()->name, "rest-rank-3");
  EXPECT_EQ(app.lab.running().name, "static");
  EXPECT_EQ(app.ui.highlight, "play") << "the step asks for Play";
  EXPECT_TRUE(app.rects.count("highlight"));
  const auto play = app.rect("play"), frame = app.rect("highlight");
  EXPECT_EQ(describe(play), describe(frame));
  const auto c2 = app.rect("choice 2");
  app.click(cx(c2), cy(c2));
  EXPECT_EQ(app.lab.answer(), 1) << describe(c2);
  app.click(cx(play), cy(play));
  app.frame();
  EXPECT_TRUE(app.lab.playing());
  EXPECT_TRUE(app.ui.highlight.empty()) << "the action is done";
  app.lab.run_until(60.0);
  app.frames(2);
  EXPECT_TRUE(app.rects.count("lesson verdict"));
  const auto c1 = app.rect("choice 1");
  app.click(cx(c1), cy(c1));
  EXPECT_EQ(app.lab.answer(), 1) << "locked after the run";
  const auto next = app.rect("lesson next");
  app.click(cx(next), cy(next));
  EXPECT_EQ(app.lab.lesson_step(), 1u);
  const auto back = app.rect("lesson back");
  app.click(cx(back), cy(back));
  EXPECT_EQ(app.lab.lesson_step(), 0u);
  const auto restart = app.rect("lesson restart");
  app.click(cx(restart), cy(restart));
  EXPECT_LT(app.lab.time_s(), 0.02);
  EXPECT_EQ(app.lab.answer(), -1);
  const auto list = app.rect("lessons list");
  app.click(cx(list), cy(list));
  EXPECT_TRUE(app.ui.lesson_list);
  EXPECT_TRUE(app.rects.count("lesson rest-rank-3"));
}

TEST(LessonGui, ASliderStepHighlightsItsSliderAndOpensItsSection) {
  // magnetometer.noise_uT lives in "Sensor noise", closed by default: the step opens it.
  ImGuiApp app;
  const magcone::Lesson* target = nullptr;
  std::size_t k = 0;
  for (const magcone::Lesson& l : app.lab.lessons())
    for (std::size_t i = 0; i < l.steps.size(); ++i)
      if (l.steps[i].action.kind == magcone::ActionKind::kSlider && l.steps[i].action.key == "magnetometer.noise_uT") {
        target = &l;
        k = i;
      }
  ASSERT_NE(target, nullptr);
  app.frames(2);
  EXPECT_FALSE(app.rects.count("mag noise")) << "Sensor noise starts closed";
  ASSERT_TRUE(app.lab.open_lesson(target->name, k));
  app.ui.right_tab = magcone::gui::RightTab::kLessons;
  app.ui.tab_request = true;
  app.ui.lesson_list = false;
  app.frames(2);
  EXPECT_EQ(app.ui.highlight, "mag noise");
  EXPECT_EQ(app.ui.highlight_section, "Sensor noise");
  ASSERT_TRUE(app.rects.count("mag noise"));
  EXPECT_EQ(describe(app.rect("highlight")), describe(app.rect("mag noise")));
  EXPECT_TRUE(app.rects.count("lesson action"));
}

TEST(LessonGui, UkrainianTextsAreShown) {
  ImGuiApp app;
  ASSERT_TRUE(app.lab.open_lesson("rest-rank-3", 0));
  app.ui.right_tab = magcone::gui::RightTab::kLessons;
  app.ui.tab_request = true;
  app.ui.lesson_list = false;
  app.frames(2);
  const auto uk = app.rect("Українська");
  app.click(cx(uk), cy(uk));
  EXPECT_EQ(app.ui.language, magcone::Language::kUk);
  EXPECT_EQ(app.lab.lesson_language(), magcone::Language::kUk);
  app.frames(2);
  EXPECT_TRUE(app.rects.count("choice 3"));
}

}  // namespace
