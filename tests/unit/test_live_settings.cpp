// Live changes of a running Simulation (copy_live_settings, Simulation::apply_live): what
// the GUI's "live" controls rely on.
#include <gtest/gtest.h>

#include "magcone/io/scenario_io.hpp"
#include "magcone/simulation.hpp"
#include "test_support.hpp"

namespace magcone {
namespace {

void run_until(Simulation& sim, double t_s) {
  while (!sim.done() && sim.time_s() < t_s) sim.step();
}

TEST(LiveSettings, CopiesExactlyTheLiveFields) {
  const Scenario a = test::load_preset("tumble");
  Scenario b = a;
  b.magnetometer.hard_iron_uT = Vec3(1, 2, 3);
  b.gyro.noise_deg_s = 0.2;
  b.filter.q_uT2 = 1e-3;
  b.filter.field_aid.enabled = true;
  b.filter.p0_range_uT = 5.0;             // restart-only
  b.motion.segments[0].rate_deg_s = 7.0;  // restart-only
  b.gyro.rate_hz = 50.0;                  // restart-only
  b.seed = 99;                            // restart-only
  Scenario c = a;
  copy_live_settings(c, b);
  EXPECT_EQ(c.magnetometer.hard_iron_uT, b.magnetometer.hard_iron_uT);
  EXPECT_EQ(c.gyro.noise_deg_s, 0.2);
  EXPECT_EQ(c.filter.q_uT2, 1e-3);
  EXPECT_TRUE(c.filter.field_aid.enabled);
  EXPECT_EQ(c.filter.p0_range_uT, a.filter.p0_range_uT);
  EXPECT_EQ(c.motion.segments[0].rate_deg_s, a.motion.segments[0].rate_deg_s);
  EXPECT_EQ(c.gyro.rate_hz, a.gyro.rate_hz);
  EXPECT_EQ(c.seed, a.seed);
}

TEST(LiveSettings, NewHardIronIsRelearnedWithoutRestart) {
  Simulation sim(test::load_preset("tumble"));
  run_until(sim, 20.0);
  const double t = sim.time_s();
  Scenario edited = sim.scenario();
  edited.magnetometer.hard_iron_uT = Vec3(-30.0, 40.0, 5.0);
  sim.apply_live(edited);
  EXPECT_DOUBLE_EQ(sim.time_s(), t);  // the run goes on
  sim.step();
  EXPECT_EQ(sim.snapshot().hard_iron_body_true_uT, Vec3(-30.0, 40.0, 5.0));
  // The estimate still holds the old value right after the change...
  EXPECT_GT(sim.snapshot().hard_iron_err_uT, 20.0);
  // ...and tracks the new one within the filter's tuning. P has collapsed by t = 20 s, so
  // relearning is slow (Q sits on T only): the error must at least shrink a lot.
  run_until(sim, 60.0);
  EXPECT_LT(sim.snapshot().hard_iron_err_uT, 0.5 * (Vec3(-30.0, 40.0, 5.0) - Vec3(15.0, -10.0, 25.0)).norm());
}

TEST(LiveSettings, FieldAidSwitchedOnMidRunAddsTheMissingRank) {
  Simulation sim(test::load_preset("spin-x"));
  ASSERT_FALSE(sim.scenario().filter.field_aid.enabled);
  run_until(sim, 20.0);
  EXPECT_EQ(sim.observability().rank, 5);
  EXPECT_EQ(sim.observability().rank_aided, 5);
  Scenario edited = sim.scenario();
  edited.filter.field_aid.enabled = true;
  sim.apply_live(edited);
  EXPECT_TRUE(sim.estimator().mag().settings().field_aid.enabled);
  run_until(sim, 40.0);
  EXPECT_EQ(sim.observability().rank, 5);
  EXPECT_EQ(sim.observability().rank_aided, 6);
  EXPECT_TRUE(sim.estimator().field_aid_started());
  // Off again: the aid stops and forgets it had started.
  edited.filter.field_aid.enabled = false;
  sim.apply_live(edited);
  sim.step();
  EXPECT_FALSE(sim.estimator().field_aid_started());
  EXPECT_FALSE(sim.estimator().field_aid_applied());
}

TEST(LiveSettings, InvalidLiveChangeThrowsAndChangesNothing) {
  Simulation sim(test::load_preset("tumble"));
  run_until(sim, 1.0);
  const std::string before = io::scenario_to_string(sim.scenario());
  Scenario edited = sim.scenario();
  edited.filter.r_uT = -1.0;
  EXPECT_THROW(sim.apply_live(edited), std::invalid_argument);
  EXPECT_EQ(io::scenario_to_string(sim.scenario()), before);
}

TEST(LiveSettings, ResetReplaysWithTheSettingsInForce) {
  Scenario s = test::load_preset("tumble");
  s.duration_s = 5.0;
  Simulation sim(s);
  run_until(sim, 2.0);
  Scenario edited = sim.scenario();
  edited.magnetometer.noise_uT = 1.0;
  edited.filter.r_uT = 1.0;
  sim.apply_live(edited);
  sim.reset();
  sim.run();
  Scenario fresh = s;
  fresh.magnetometer.noise_uT = 1.0;
  fresh.filter.r_uT = 1.0;
  Simulation ref(fresh);
  ref.run();
  EXPECT_EQ(sim.snapshot().hard_iron_body_est_uT, ref.snapshot().hard_iron_body_est_uT);
  EXPECT_EQ(sim.snapshot().euler_est.yaw_rad, ref.snapshot().euler_est.yaw_rad);
}

TEST(LiveSettings, GyroBiasChangeKeepsTheWalkedPart) {
  Scenario s = test::load_preset("static");
  s.gyro.noise_deg_s = 0.0;
  s.gyro.bias_walk_deg_s_sqrt_s = 0.0;
  s.gyro.bias_deg_s = Vec3(0.5, 0.0, 0.0);
  Simulation sim(s);
  run_until(sim, 1.0);
  EXPECT_NEAR(sim.snapshot().sensors.gyro_body_rad_s.x(), rad(0.5), 1e-9);
  Scenario edited = sim.scenario();
  edited.gyro.bias_deg_s = Vec3(0.0, 1.0, 0.0);
  sim.apply_live(edited);
  sim.step();
  EXPECT_NEAR(sim.snapshot().sensors.gyro_body_rad_s.x(), 0.0, 1e-9);
  EXPECT_NEAR(sim.snapshot().sensors.gyro_body_rad_s.y(), rad(1.0), 1e-9);
}

}  // namespace
}  // namespace magcone
