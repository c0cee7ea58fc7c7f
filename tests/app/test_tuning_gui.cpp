// The Tuning tab under synthetic clicks (gui::draw_app): Run starts a run that advances by
// the per-frame budget, counted in steps (never timed); Cancel stops it; Apply sets the
// scenario's filter.q_uT2 / filter.r_uT as a slider edit does; q and R equal the core's
// tune-q / tune-r computation on the same scenario.
#include <gtest/gtest.h>

#include "imgui_harness.hpp"
#include "magcone/lab/tuner.hpp"
#include "magcone/tuning.hpp"

namespace {

using magcone::test::ImGuiApp;
namespace lab = magcone::lab;
using lab::TuneKind;
using lab::TuneState;

float cx(const magcone::gui::ItemRect& r) { return 0.5f * (r.x0 + r.x1); }
float cy(const magcone::gui::ItemRect& r) { return 0.5f * (r.y0 + r.y1); }

void open_tuning(ImGuiApp& app) {
  app.ui.right_tab = magcone::gui::RightTab::kTuning;
  app.ui.tab_request = true;
  app.frames(2);
}

// The side panel (top right at 1280 x 720) scrolls: wheel over it until the widget shows.
magcone::gui::ItemRect side_widget(ImGuiApp& app, const char* label) {
  const auto run = app.rect("run q");  // drawn while the Q section is in view
  return app.scroll_to(label, run.x0 + 4.0f, 200.0f, 40.0f, 385.0f);
}

TEST(TuningGui, RunAdvancesOneBudgetPerFrameAndFinishes) {
  ImGuiApp app;
  open_tuning(app);
  const lab::Tuner& t = app.lab.tuner();
  const std::size_t budget = t.settings().q_steps_per_slice;
  // Press and release over Run: the release frame starts it, and that frame's slice has run
  // already when the next frame begins; count from the frame after.
  const auto run = side_widget(app, "run q");
  app.mouse_to(cx(run), cy(run));
  app.mouse_down(true);
  ImGui::GetIO().MouseDown[0] = false;
  app.frame();  // the click starts the run after this frame's slice
  ASSERT_EQ(t.state(TuneKind::kQ), TuneState::kRunning);
  EXPECT_EQ(t.steps_done(TuneKind::kQ), 0u);
  app.frame();
  EXPECT_EQ(t.steps_done(TuneKind::kQ), budget);
  EXPECT_TRUE(t.running(TuneKind::kQ)) << "one frame is not enough for " << t.steps_total(TuneKind::kQ) << " steps";
  app.frame();
  EXPECT_EQ(t.steps_done(TuneKind::kQ), 2 * budget);
  const std::size_t frames_needed = (t.steps_total(TuneKind::kQ) + budget - 1) / budget;
  app.frames(static_cast<int>(frames_needed) - 3);
  EXPECT_TRUE(t.running(TuneKind::kQ));
  app.frame();
  EXPECT_EQ(t.state(TuneKind::kQ), TuneState::kDone);
  EXPECT_EQ(t.steps_done(TuneKind::kQ), t.steps_total(TuneKind::kQ));
  app.frame();
  EXPECT_TRUE(app.rects.count("q result"));

  // The same q as tune-q's core call on the running scenario (the CLI's inputs).
  const magcone::Scenario& s = app.lab.running();
  const magcone::QTuneResult direct = magcone::tune_q_monte_carlo(
      s.tuning, s.gyro, magcone::resolve_earth_field(s.earth_field), s.filter.propagation);
  EXPECT_EQ(t.q_result()->q_uT2, direct.q_uT2);
  EXPECT_EQ(t.q_result()->per_trajectory_uT2, direct.per_trajectory_uT2);
  // The histogram holds the recorded errors' components, most of them inside its range.
  const lab::Histogram& h = t.histogram(TuneKind::kQ);
  EXPECT_GT(h.samples, 1000u);
  EXPECT_LT(h.outside, h.samples / 1000 + 1);
}

TEST(TuningGui, CancelStopsTheRun) {
  ImGuiApp app;
  open_tuning(app);
  const lab::Tuner& t = app.lab.tuner();
  const auto run = side_widget(app, "run r");
  app.click(cx(run), cy(run));
  ASSERT_EQ(t.state(TuneKind::kR), TuneState::kRunning);
  const auto cancel = side_widget(app, "cancel r");
  app.click(cx(cancel), cy(cancel));
  EXPECT_EQ(t.state(TuneKind::kR), TuneState::kCancelled);
  const std::size_t at_cancel = t.steps_done(TuneKind::kR);
  EXPECT_LT(at_cancel, t.steps_total(TuneKind::kR));
  app.frames(5);
  EXPECT_EQ(t.steps_done(TuneKind::kR), at_cancel);
  // A cancelled run cannot be applied.
  const double r_before = app.lab.running().filter.r_uT;
  EXPECT_FALSE(app.lab.apply_tuned(TuneKind::kR));
  EXPECT_EQ(app.lab.running().filter.r_uT, r_before);
}

TEST(TuningGui, ApplySetsTheScenariosQAndR) {
  ImGuiApp app;
  ASSERT_TRUE(app.lab.load_preset("gyro-errors"));
  open_tuning(app);
  const lab::Tuner& t = app.lab.tuner();
  ASSERT_NE(app.lab.running().filter.process_model, magcone::ProcessModel::kConstant)
      << "the preset should use Q from gyro errors, so the switch is tested";
  for (const char* label : {"run q", "run r"}) {
    const auto b = side_widget(app, label);
    app.click(cx(b), cy(b));
  }
  for (int i = 0; i < 200 && (t.running(TuneKind::kQ) || t.running(TuneKind::kR)); ++i) app.frame();
  ASSERT_EQ(t.state(TuneKind::kQ), TuneState::kDone);
  ASSERT_EQ(t.state(TuneKind::kR), TuneState::kDone);
  app.frame();
  const double q = t.q_result()->q_uT2, r = t.r_result()->r_uT;
  ASSERT_NE(q, app.lab.running().filter.q_uT2);
  ASSERT_NE(r, app.lab.running().filter.r_uT);
  const double t_before = app.lab.time_s();

  const auto apply_q = side_widget(app, "apply q constant");
  app.click(cx(apply_q), cy(apply_q));
  EXPECT_EQ(app.lab.running().filter.q_uT2, q);
  EXPECT_EQ(app.lab.edited().filter.q_uT2, q);
  EXPECT_EQ(app.lab.running().filter.process_model, magcone::ProcessModel::kConstant);
  EXPECT_FALSE(app.lab.message_is_error()) << app.lab.message();

  app.frame();
  const auto apply_r = side_widget(app, "apply r");
  app.click(cx(apply_r), cy(apply_r));
  EXPECT_EQ(app.lab.running().filter.r_uT, r);
  EXPECT_FALSE(app.lab.message_is_error()) << app.lab.message();
  // Live settings: the run goes on, as after a slider edit.
  EXPECT_GE(app.lab.time_s(), t_before);
  // The R the tab gives is the three-sigma rule's on tune-r's simulated static record.
  EXPECT_GT(r, app.lab.running().magnetometer.noise_uT);
  EXPECT_LT(r, 1.6 * app.lab.running().magnetometer.noise_uT);
}

TEST(TuningGui, TheFilterSettingsButtonOpensTheTab) {
  ImGuiApp app;
  app.frames(2);
  const auto b = app.scroll_to("tune button", 100.0f, 300.0f);
  app.click(cx(b), cy(b));
  app.frame();
  EXPECT_EQ(app.ui.right_tab, magcone::gui::RightTab::kTuning);
  EXPECT_TRUE(app.rects.count("run q"));
}

}  // namespace
