// Synthetic mouse and keyboard on the real ImGui widgets of the app (gui::draw_app), with
// no GL: a slider dragged with the mouse changes the Lab's edited and running scenario
// (live, time kept), a restart slider restarts the run, the play button and the space key
// toggle playing, a drag in the 3D view orbits the camera, a tab click switches the tab.
#include <cmath>

#include <gtest/gtest.h>

#include "imgui_harness.hpp"
#include "magcone/lab/filter_model.hpp"
#include "magcone/wmm.hpp"
#include "recording_fixture.hpp"

namespace {

using magcone::test::describe;
using magcone::test::ImGuiApp;
using magcone::test::glfw_key::kSpace;
using magcone::test::glfw_key::kTab;

float cx(const magcone::gui::ItemRect& r) { return 0.5f * (r.x0 + r.x1); }
float cy(const magcone::gui::ItemRect& r) { return 0.5f * (r.y0 + r.y1); }

// A usable, on-screen rectangle inside the given horizontal band of the 1280x720 display.
void expect_on_screen(const magcone::gui::ItemRect& r, float x_lo, float x_hi) {
  EXPECT_GT(r.x1 - r.x0, 20.0f) << describe(r);
  EXPECT_GT(r.y1 - r.y0, 5.0f) << describe(r);
  EXPECT_GE(r.x0, x_lo) << describe(r);
  EXPECT_LE(r.x1, x_hi) << describe(r);
  EXPECT_GE(r.y0, 0.0f) << describe(r);
  EXPECT_LE(r.y1, 720.0f) << describe(r);
}

TEST(GuiMouse, DraggingHardIronXSliderAppliesLive) {
  ImGuiApp app;
  ASSERT_TRUE(app.lab.load_preset("spin-x"));
  app.lab.run_until(2.0);
  const double t_before = app.lab.sim().time_s();
  const unsigned run_before = app.lab.run_id();
  const magcone::Vec3 hi_before = app.lab.running().magnetometer.hard_iron_uT;
  ASSERT_LT(hi_before.x(), 50.0);
  app.frames(2);
  const auto r = app.rect("hard iron x");
  expect_on_screen(r, 0.0f, 0.27f * 1280.0f + 1.0f);  // in the controls column
  const float y = cy(r);

  // Press at the left part: the value jumps to the left of the range (-100 .. 100 uT).
  app.mouse_to(r.x0 + 0.1f * (r.x1 - r.x0), y);
  app.mouse_down(true);
  EXPECT_LT(app.lab.edited().magnetometer.hard_iron_uT.x(), -50.0) << "press at 10% of " << describe(r);
  // Drag to near the right end over a few frames, then release.
  for (int i = 1; i <= 5; ++i) app.mouse_to(r.x0 + (0.1f + 0.178f * i) * (r.x1 - r.x0), y);
  app.mouse_to(r.x1 - 2.0f, y);
  app.mouse_down(false);
  app.frames(2);

  const double x_edit = app.lab.edited().magnetometer.hard_iron_uT.x();
  const double x_run = app.lab.running().magnetometer.hard_iron_uT.x();
  EXPECT_GT(x_edit, 90.0);
  EXPECT_LE(x_edit, 100.0);
  EXPECT_DOUBLE_EQ(x_run, x_edit) << "the drag must reach the running scenario";
  EXPECT_DOUBLE_EQ(app.lab.running().magnetometer.hard_iron_uT.y(), hi_before.y());
  EXPECT_DOUBLE_EQ(app.lab.running().magnetometer.hard_iron_uT.z(), hi_before.z());
  EXPECT_DOUBLE_EQ(app.lab.sim().time_s(), t_before) << "hard iron is live: no restart";
  EXPECT_EQ(app.lab.run_id(), run_before);
  EXPECT_FALSE(app.lab.message_is_error()) << app.lab.message();
  EXPECT_NE(app.lab.message().find("on the fly"), std::string::npos) << app.lab.message();
  // The simulated truth follows on the next step.
  ASSERT_TRUE(app.lab.step_once());
  EXPECT_NEAR(app.lab.sim().snapshot().hard_iron_body_true_uT.x(), x_run, 1e-9);
}

TEST(GuiMouse, DraggingInitialYawRestartsTheRun) {
  ImGuiApp app;
  ASSERT_TRUE(app.lab.load_preset("spin-x"));
  app.lab.run_until(3.0);
  const unsigned run_before = app.lab.run_id();
  const double yaw_before = app.lab.running().motion.initial_euler_deg[0];
  app.frames(2);
  const auto r = app.rect("initial yaw");
  expect_on_screen(r, 0.0f, 0.27f * 1280.0f + 1.0f);
  app.drag(cx(r), cy(r), r.x0 + 0.9f * (r.x1 - r.x0), cy(r));
  const double yaw = app.lab.running().motion.initial_euler_deg[0];
  EXPECT_GT(yaw, yaw_before + 60.0) << "dragged right on " << describe(r);
  EXPECT_GT(app.lab.run_id(), run_before);
  EXPECT_LT(app.lab.sim().time_s(), 0.5) << "restart: back to t = 0";
}

TEST(GuiMouse, AidCheckboxTogglesTheFilterLive) {
  ImGuiApp app;
  ASSERT_TRUE(app.lab.load_preset("spin-x"));
  app.lab.run_until(1.0);
  const double t_before = app.lab.sim().time_s();
  app.frames(2);
  // The checkbox is below the fold of the controls column at 1280x720: scroll to it.
  const auto hi = app.rect("hard iron x");
  const auto r = app.scroll_to("|T| = B aid", cx(hi), cy(hi));
  ASSERT_FALSE(app.lab.sim().estimator().mag().settings().field_aid.enabled);
  app.click(r.x0 + 6.0f, cy(r));
  EXPECT_TRUE(app.lab.edited().filter.field_aid.enabled) << "clicked at " << describe(r);
  EXPECT_TRUE(app.lab.running().filter.field_aid.enabled);
  EXPECT_TRUE(app.lab.sim().estimator().mag().settings().field_aid.enabled);
  EXPECT_DOUBLE_EQ(app.lab.sim().time_s(), t_before);
}

TEST(GuiMouse, ThePaperConsistentSwitchRetunesTheRunningFilterLive) {
  using magcone::lab::FilterModel;
  ImGuiApp app;
  ASSERT_TRUE(app.lab.load_preset("gyro-errors"));
  app.lab.run_until(4.0);
  const double t_before = app.lab.sim().time_s();
  const unsigned run_before = app.lab.run_id();
  app.frames(2);
  const auto hi = app.rect("hard iron x");
  const auto paper = app.scroll_to("Paper's filter", cx(hi), cy(hi));
  ASSERT_EQ(magcone::lab::filter_model(app.lab.running().filter), FilterModel::kConsistent);
  app.click(paper.x0 + 6.0f, cy(paper));
  EXPECT_EQ(magcone::lab::filter_model(app.lab.running().filter), FilterModel::kPaper) << "clicked at " << describe(paper);
  const auto& used = app.lab.sim().estimator().mag().settings();
  EXPECT_EQ(used.process_model, magcone::ProcessModel::kConstant) << "the running filter takes it";
  EXPECT_FALSE(used.observable_update);
  EXPECT_EQ(used.hard_iron_walk_uT_sqrt_s, 0.0);
  EXPECT_DOUBLE_EQ(app.lab.sim().time_s(), t_before) << "live: no restart";
  EXPECT_EQ(app.lab.run_id(), run_before);
  EXPECT_NE(app.lab.message().find("next Reset"), std::string::npos) << app.lab.message();
  // And back.
  const auto consistent = app.scroll_to("Consistent model", cx(hi), cy(hi));
  app.click(consistent.x0 + 6.0f, cy(consistent));
  EXPECT_EQ(magcone::lab::filter_model(app.lab.running().filter), FilterModel::kConsistent) << describe(consistent);
  EXPECT_EQ(app.lab.sim().estimator().mag().settings().process_model, magcone::ProcessModel::kGyroErrors);
  // One part alone: the switch then reads neither.
  const auto update = app.scroll_to("observable update", cx(hi), cy(hi));
  app.click(update.x0 + 6.0f, cy(update));
  EXPECT_FALSE(app.lab.running().filter.observable_update) << describe(update);
  EXPECT_EQ(magcone::lab::filter_model(app.lab.running().filter), FilterModel::kMixed);
  EXPECT_DOUBLE_EQ(app.lab.sim().time_s(), t_before);
}

TEST(GuiMouse, GyroModelSliderAndTheBoundedPriorCheckbox) {
  ImGuiApp app;
  ASSERT_TRUE(app.lab.load_preset("tumble"));
  app.lab.run_until(2.0);
  const double t_before = app.lab.sim().time_s();
  app.frames(2);
  const auto hi = app.rect("hard iron x");
  const auto bias = app.scroll_to("bias##gm", cx(hi), cy(hi));
  ASSERT_EQ(app.lab.running().filter.gyro_model.bias_deg_s, 0.0);
  app.drag(bias.x0 + 2.0f, cy(bias), bias.x0 + 0.8f * (bias.x1 - bias.x0), cy(bias));
  const double b = app.lab.running().filter.gyro_model.bias_deg_s;
  EXPECT_GT(b, 0.01) << describe(bias);
  EXPECT_LE(b, 1.0);
  EXPECT_EQ(app.lab.sim().estimator().mag().settings().gyro_model.bias_deg_s, b);
  EXPECT_DOUBLE_EQ(app.lab.sim().time_s(), t_before) << "the gyro model is live";
  // The bounded prior is kept on the fly and used from the next Reset.
  const auto prior = app.scroll_to("bounded prior", cx(hi), cy(hi));
  app.click(prior.x0 + 6.0f, cy(prior));
  EXPECT_FALSE(app.lab.running().filter.bounded_prior) << describe(prior);
  EXPECT_DOUBLE_EQ(app.lab.sim().time_s(), t_before);
  EXPECT_NE(app.lab.message().find("next Reset"), std::string::npos) << app.lab.message();
}

TEST(GuiFrame, InsideTheFilterShowsTheDerivedQ) {
  ImGuiApp app;
  ASSERT_TRUE(app.lab.load_preset("gyro-errors"));
  app.lab.run_until(5.0);
  app.ui.right_tab = magcone::gui::RightTab::kInsideFilter;
  app.ui.tab_request = true;
  app.frames(2);
  // The side panel ends at 56 % of the height (app_layout.cpp): scroll the header into it.
  const auto tab = app.rect("tab Inside the filter");
  const auto q = app.scroll_to("Q of T", tab.x0 + 20.0f, 200.0f, 40.0f, 0.56f * 720.0f - 10.0f);
  EXPECT_FALSE(app.rects.count("Q table")) << "closed at first";
  app.click(q.x0 + 20.0f, 0.5f * (q.y0 + q.y1));
  app.frames(2);
  EXPECT_TRUE(app.rects.count("Q table")) << "opened by the click at " << describe(q);
  // The derived Q is a full 3x3, perpendicular to T: T is (nearly) in its null space.
  const auto& mag = app.lab.estimator().mag();
  const magcone::Vec3 T = mag.earth_field_body_uT();
  EXPECT_LT((mag.Q_T() * T).norm(), 1e-2 * mag.Q_T().norm() * T.norm());
  EXPECT_GT(ImGui::GetDrawData()->TotalVtxCount, 1000);
}

TEST(GuiFrame, ConsistencyPlotsInTheLastColumnOnLogAxes) {
  ImGuiApp app;
  std::map<std::string, magcone::gui::PlotRange> ranges;
  app.ui.plot_ranges = &ranges;
  ASSERT_TRUE(app.lab.load_preset("paper-overconfident"));
  app.lab.run_until(60.0);
  app.frames(2);
  const auto nees = app.rect("plot NEES"), nis = app.rect("plot NIS"), dtz = app.rect("plot dT z");
  expect_on_screen(nees, 0.27f * 1280.0f, 1280.0f);
  expect_on_screen(nis, 0.27f * 1280.0f, 1280.0f);
  EXPECT_GT(nees.x0, dtz.x1) << "NEES right of dT z: " << describe(nees) << " " << describe(dtz);
  EXPECT_NEAR(nees.x0, nis.x0, 1.0f) << "NIS below NEES";
  EXPECT_LT(nees.y1, nis.y0);
  // log10 axes: the paper's filter's NEES reaches the thousands and its band (1.2 to 14.4)
  // is on the same plot; its NIS stays near 3.
  ASSERT_TRUE(ranges.count("NEES"));
  EXPECT_GT(ranges["NEES"].y_hi, 3.0f);
  EXPECT_LT(ranges["NEES"].y_lo, std::log10(1.24f));
  EXPECT_LT(ranges["NIS"].y_hi, 2.0f);
  // The honest tumble: no thousands.
  ASSERT_TRUE(app.lab.load_preset("tumble"));
  app.lab.run_until(40.0);
  app.frames(2);
  EXPECT_LT(ranges["NEES"].y_hi, 2.0f);
  EXPECT_GT(ranges["NEES"].y_hi, std::log10(14.4f));
  // The heading error's range follows the filter and its 3-sigma band, not the raw error.
  const float raw = std::abs(app.lab.history().series(magcone::lab::Series::kHeadingErrRawDeg).back());
  ASSERT_GT(raw, 2.0f);
  EXPECT_LT(ranges["heading error"].y_hi, 2.0f);
}

TEST(GuiMouse, ClickingTheLocationPadMovesTheVehicleAndTheField) {
  using namespace magcone;
  ImGuiApp app;
  ASSERT_TRUE(app.lab.load_preset("tumble"));
  app.frames(2);
  const auto hi = app.rect("hard iron x");
  auto h = app.scroll_to("Earth field", cx(hi), cy(hi));
  app.click(cx(h), cy(h));
  auto wmm = app.scroll_to("WMM2025 at a place", cx(hi), cy(hi));
  app.click(wmm.x0 + 6.0f, cy(wmm));
  ASSERT_EQ(app.lab.running().earth_field.source, FieldSource::kWmm) << "clicked at " << describe(wmm);
  const auto pad = app.scroll_to("location pad", cx(hi), cy(hi), 40.0f, 600.0f);
  // Equirectangular: a quarter of the width from the left is longitude -90, a quarter of the
  // height from the top latitude 45 (North America).
  const float x = pad.x0 + 0.25f * (pad.x1 - pad.x0), y = pad.y0 + 0.25f * (pad.y1 - pad.y0);
  const unsigned run_before = app.lab.run_id();
  app.click(x, y);
  const EarthFieldSettings& f = app.lab.running().earth_field;
  EXPECT_NEAR(f.longitude_deg, -90.0, 2.0) << "clicked at " << describe(pad);
  EXPECT_NEAR(f.latitude_deg, 45.0, 2.0);
  EXPECT_GT(app.lab.run_id(), run_before) << "a new place restarts the run";
  // The field in use is WMM2025's there: in the north-central US the dip is steep and the
  // declination small, unlike Kyiv's default.
  const GeomagneticField g = wmm2025(f.latitude_deg, f.longitude_deg, f.altitude_m, f.decimal_year);
  const Vec3 T_nav = app.lab.sim().field_nav_uT();
  EXPECT_NEAR(T_nav.norm(), g.magnitude_uT, 1e-6);
  EXPECT_NEAR(deg(std::atan2(T_nav.y(), T_nav.x())), g.declination_deg, 1e-6);
  EXPECT_GT(g.inclination_deg, 60.0);
}

TEST(GuiMouse, PlayButtonTogglesPlaying) {
  ImGuiApp app;
  app.frames(2);
  ASSERT_FALSE(app.lab.playing());
  const auto r = app.rect("play");
  expect_on_screen(r, 0.0f, 0.27f * 1280.0f + 1.0f);
  app.click(cx(r), cy(r));
  EXPECT_TRUE(app.lab.playing()) << "clicked at " << describe(r);
  const std::size_t s0 = app.lab.sim().samples();
  for (int i = 0; i < 6; ++i) app.frame(true);  // 6 frames at 1/60 s, 1x, 100 Hz: 10 steps
  EXPECT_EQ(app.lab.sim().samples(), s0 + 10);
  app.click(cx(r), cy(r));
  EXPECT_FALSE(app.lab.playing());
  // A click beside the button does nothing.
  app.click(cx(r), r.y1 + 60.0f);
  EXPECT_FALSE(app.lab.playing());
}

TEST(GuiMouse, DraggingThe3DViewOrbitsTheCamera) {
  ImGuiApp app;
  app.frames(2);
  const auto r = app.rect("view3d");
  expect_on_screen(r, 0.27f * 1280.0f - 1.0f, 0.70f * 1280.0f + 1.0f);
  const float az0 = app.ui.camera.azimuth_deg, el0 = app.ui.camera.elevation_deg;
  const auto scenario_before = app.lab.scenario_json();
  app.drag(cx(r), cy(r), cx(r) + 100.0f, cy(r) + 20.0f, 5);
  // 0.4 deg per pixel: +100 px right -> azimuth -40 deg; +20 px down -> elevation +8 deg.
  EXPECT_NEAR(app.ui.camera.azimuth_deg, az0 - 40.0f, 0.5f);
  EXPECT_NEAR(app.ui.camera.elevation_deg, el0 + 8.0f, 0.5f);
  EXPECT_EQ(app.lab.scenario_json(), scenario_before) << "the camera is UI state only";
  // Moving without the button pressed does not orbit.
  app.mouse_to(cx(r) - 80.0f, cy(r));
  app.mouse_to(cx(r) + 80.0f, cy(r));
  EXPECT_NEAR(app.ui.camera.azimuth_deg, az0 - 40.0f, 0.5f);
}

TEST(GuiMouse, ClickingATabSelectsIt) {
  ImGuiApp app;
  app.frames(2);
  ASSERT_EQ(app.ui.right_tab, magcone::gui::RightTab::kLesson);
  const auto obs = app.rect("tab Observability");
  expect_on_screen(obs, 0.70f * 1280.0f - 1.0f, 1280.0f);
  app.click(cx(obs), cy(obs));
  app.frame();
  EXPECT_EQ(app.ui.right_tab, magcone::gui::RightTab::kObservability) << describe(obs);
  const auto filt = app.rect("tab Inside the filter");
  app.click(cx(filt), cy(filt));
  app.frame();
  EXPECT_EQ(app.ui.right_tab, magcone::gui::RightTab::kInsideFilter) << describe(filt);
}

TEST(GuiKeyboard, SpaceTogglesPlaying) {
  ImGuiApp app;
  app.frames(2);
  ASSERT_FALSE(app.lab.playing());
  app.key_press(kSpace);
  EXPECT_TRUE(app.lab.playing());
  app.frames(3);  // holding nothing: no repeat
  EXPECT_TRUE(app.lab.playing());
  app.key_press(kSpace);
  EXPECT_FALSE(app.lab.playing());
}

TEST(GuiKeyboard, DigitLoadsPresetAndTabCyclesTheSidePanel) {
  ImGuiApp app;
  app.frames(2);
  app.key_press('3');
  EXPECT_EQ(app.lab.preset_name(), "spin-x");
  app.key_press('1');
  EXPECT_EQ(app.lab.preset_name(), "static");
  app.key_press('7');
  EXPECT_EQ(app.lab.preset_name(), "paper-overconfident");
  app.key_press('8');
  EXPECT_EQ(app.lab.preset_name(), "gyro-errors");
  app.key_press('1');
  ASSERT_EQ(app.ui.right_tab, magcone::gui::RightTab::kLesson);
  app.key_press(kTab);
  app.frame();
  EXPECT_EQ(app.ui.right_tab, magcone::gui::RightTab::kObservability);
}

// Draws two frames on each side tab and expects the labelled widgets on every one.
void draw_every_tab(ImGuiApp& app, std::initializer_list<const char*> labels) {
  for (auto tab : {magcone::gui::RightTab::kLesson, magcone::gui::RightTab::kObservability,
                   magcone::gui::RightTab::kInsideFilter}) {
    app.ui.right_tab = tab;
    app.ui.tab_request = true;
    app.rects.clear();
    app.frames(2);
    EXPECT_EQ(app.ui.right_tab, tab);
    for (const char* label : labels) EXPECT_TRUE(app.rects.count(label)) << label;
  }
}

TEST(GuiFrame, EveryPresetAndTabDrawsWithoutErrors) {
  // draw_app on every preset and tab, with the history of a few seconds: ImGui asserts
  // (begin/end mismatches, ID stack) would abort here; the widgets the tests aim at exist.
  ImGuiApp app;
  for (const char* preset : {"static", "spin-z-level", "spin-x", "spin-x-field-aid", "tumble", "rest-spin-tumble",
                             "paper-overconfident", "gyro-errors"}) {
    SCOPED_TRACE(preset);
    ASSERT_TRUE(app.lab.load_preset(preset));
    app.lab.run_until(3.0);
    draw_every_tab(app, {"hard iron x", "play", "speed", "view3d", "time window", "Q (q)", "R (sigma)", "|T| = B aid",
                         "Paper's filter", "Consistent model", "bias##gm", "bounded prior", "dT walk", "plot NEES",
                         "plot NIS", "tab Lesson", "tab Observability", "tab Inside the filter"});
  }
  EXPECT_GT(ImGui::GetDrawData()->TotalVtxCount, 1000);
}

TEST(GuiFrame, ARecordingReplaysInTheSamePanelsAndBackReturnsToTheSimulation) {
  const auto csv = magcone::test::write_generic("tumble", "gui-tumble.csv", true, 20.0);
  ImGuiApp app;
  app.frames(2);
  ASSERT_TRUE(app.lab.load_recording(csv.string())) << app.lab.message();
  app.lab.run_until(app.lab.begin_s() + 10.0);
  draw_every_tab(app, {"play", "view3d", "time window", "from", "to", "|T| = B aid", "Back to the simulation",
                       "plot dT x", "plot heading error", "plot NEES", "plot NIS", "Paper's filter"});
  EXPECT_FALSE(app.rects.count("hard iron x")) << "the scenario's settings are not shown while replaying";
  // The replay's aid, clicked: the recording replays again from its start with the aid.
  const auto hi = app.rect("from");
  const auto aid = app.scroll_to("|T| = B aid", cx(hi), cy(hi));
  const unsigned run_before = app.lab.run_id();
  app.click(aid.x0 + 6.0f, cy(aid));
  EXPECT_TRUE(app.lab.replay_settings().filter.field_aid.enabled) << describe(aid);
  EXPECT_TRUE(app.lab.field_aid_enabled());
  EXPECT_GT(app.lab.run_id(), run_before);
  // The replay's filter: the paper's, replayed from the start.
  const auto paper = app.scroll_to("Paper's filter", cx(hi), cy(hi));
  const unsigned run_aid = app.lab.run_id();
  app.click(paper.x0 + 6.0f, cy(paper));
  EXPECT_EQ(magcone::lab::filter_model(app.lab.replay_settings().filter), magcone::lab::FilterModel::kPaper) << describe(paper);
  EXPECT_EQ(app.lab.recording()->settings().filter.process_model, magcone::ProcessModel::kConstant);
  EXPECT_GT(app.lab.run_id(), run_aid);
  const auto back = app.scroll_to("Back to the simulation", cx(hi), cy(hi));
  app.click(cx(back), cy(back));
  EXPECT_FALSE(app.lab.replaying());
  app.frames(2);
  EXPECT_TRUE(app.rects.count("hard iron x"));
}

}  // namespace
