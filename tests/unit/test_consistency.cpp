// The filter knows what it does not know (mag_filter.hpp, process_noise.hpp): NEES and NIS
// near their degrees of freedom over fixed seeds, with the simulated gyro's errors stated
// to the filter only as sizes; no learning from noise at rest or along a spin axis; and the
// paper's constant Q, for contrast, over-confident with the fused heading following it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "magcone/io/device_io.hpp"
#include "magcone/monte_carlo.hpp"
#include "magcone/replay.hpp"
#include "magcone/rng.hpp"
#include "test_support.hpp"

namespace magcone {
namespace {

using test::load_preset;
using test::run_to_end;

// The paper's filter: constant Q (its tune-q value), full updates, P0 = range^2, dT fixed.
void make_paper(Scenario& s) {
  s.filter.process_model = ProcessModel::kConstant;
  s.filter.observable_update = false;
  s.filter.bounded_prior = false;
  s.filter.hard_iron_walk_uT_sqrt_s = 0.0;
}

// A gyro with the errors of a decent MEMS part, and a filter that knows their sizes only.
void add_gyro_errors(Scenario& s, bool tell_the_filter) {
  s.gyro.bias_deg_s = Vec3(0.05, -0.03, 0.04);
  s.gyro.bias_walk_deg_s_sqrt_s = 0.003;
  s.gyro.scale_factor_error = Vec3(0.005, -0.004, 0.006);
  if (!tell_the_filter) return;
  s.filter.gyro_model.bias_deg_s = 0.05;
  s.filter.gyro_model.bias_walk_deg_s_sqrt_s = 0.003;
  s.filter.gyro_model.scale_factor = 0.006;
}

TEST(Consistency, TumbleNominalNeesNisAndHeadingSigma) {
  Scenario s = load_preset("tumble");
  s.metrics.consistency_from_s = 10.0;
  const MonteCarloSummary m = run_seeds(s, 10, 1);
  // Six states: the mean over 10 runs of 50 s sits near 6 (measured 4.9).
  EXPECT_GE(m.nees_mean, 4.0);
  EXPECT_LE(m.nees_mean, 8.5);
  EXPECT_GT(m.nis_mean, 2.7);  // 3 dof (measured 2.99)
  EXPECT_LT(m.nis_mean, 3.3);
  EXPECT_LE(m.heading_outside_3sigma_share, 0.02);
  // Accuracy does not regress for the honesty.
  EXPECT_LT(m.heading_rms_deg, 0.1);
  EXPECT_LT(m.hard_iron_err_rms_uT, 0.05);
}

TEST(Consistency, TumbleWithUnknownGyroErrorsStaysConsistent) {
  Scenario s = load_preset("tumble");
  add_gyro_errors(s, true);
  const MonteCarloSummary m = run_seeds(s, 10, 1);
  EXPECT_GE(m.nees_mean, 3.0);  // measured 6.4
  EXPECT_LE(m.nees_mean, 12.0);
  EXPECT_LE(m.heading_outside_3sigma_share, 0.02);
  EXPECT_LT(m.heading_rms_deg, 0.5);
}

TEST(Consistency, ThePapersConstantQIsOverConfidentAndTheFusedHeadingFollowsIt) {
  Scenario s = load_preset("tumble");
  add_gyro_errors(s, false);
  make_paper(s);
  const MonteCarloSummary m = run_seeds(s, 10, 1);
  EXPECT_GT(m.nees_mean, 50.0);  // measured 150 over 50 s, 2000 over 300 s
  EXPECT_GT(m.heading_outside_3sigma_share, 0.3);
  // The filter claims a heading sigma far under the fallback threshold, so the fused
  // heading is the filter's: it inherits the error the filter does not own up to.
  for (const Summary& r : m.summaries) EXPECT_EQ(r.fused_filter_share, 1.0);
}

// A soft iron the filter does not estimate (soft_iron_sigma per entry, a different matrix
// for every seed): taken as white noise on each reading it averages out in P but not in
// dT, so the hard iron's 3-sigma shrinks below its error; considered (soft_iron_consider),
// its correlation with [T; dT] is carried and the 3-sigma owns up to it, with no loss of
// accuracy here (measured: white z2 70, 58 % of axes outside 3-sigma, 1.48 uT RMS;
// considered z2 0.77, none outside, 1.18 uT).
struct SoftIronRuns {
  double z2_mean = 0.0;       // (dT error / sigma)^2, mean over axes and runs (1 when honest)
  double outside_share = 0.0; // axes outside 3-sigma
  double err_rms_uT = 0.0;
};

enum class SoftIronModel { kWhite, kConsidered, kLearnt };

// symmetric: S_ji = S_ij (an induced field's matrix; the general draw's antisymmetric part
// is a turn of the magnetometer's axes against the gyro's).
SoftIronRuns soft_iron_runs(SoftIronModel model, int runs, bool symmetric = false) {
  Scenario s = load_preset("tumble");
  s.filter.soft_iron_sigma = 0.03;
  s.filter.soft_iron_consider = model == SoftIronModel::kConsidered;
  s.filter.soft_iron_estimate = model == SoftIronModel::kLearnt;
  SoftIronRuns out;
  for (int k = 0; k < runs; ++k) {
    Rng draw(100 + k);
    Mat3 S;
    for (int i = 0; i < 9; ++i) S(i / 3, i % 3) = 0.03 * draw.normal();
    if (symmetric) S.triangularView<Eigen::StrictlyLower>() = S.transpose().triangularView<Eigen::StrictlyLower>();
    s.magnetometer.soft_iron = Mat3::Identity() + S;
    s.seed = 1 + k;
    const Summary r = run_to_end(s);
    for (int i = 0; i < 3; ++i) {
      const double e = r.hard_iron_est_uT[i] - r.hard_iron_true_uT[i], sigma = r.hard_iron_3sigma_uT[i] / 3.0;
      out.z2_mean += e * e / (sigma * sigma) / (3.0 * runs);
      out.outside_share += (std::abs(e) > 3.0 * sigma ? 1.0 : 0.0) / (3.0 * runs);
      out.err_rms_uT += e * e / runs;
    }
  }
  out.err_rms_uT = std::sqrt(out.err_rms_uT);
  return out;
}

TEST(Consistency, AnUnknownSoftIronIsOwnedUpToWhenConsidered) {
  const SoftIronRuns white = soft_iron_runs(SoftIronModel::kWhite, 12),
                     considered = soft_iron_runs(SoftIronModel::kConsidered, 12);
  std::printf("soft iron 3 %%, 12 runs: white z2 %.2f outside %.2f err %.3f uT; considered z2 %.2f outside %.2f err %.3f uT\n",
              white.z2_mean, white.outside_share, white.err_rms_uT, considered.z2_mean, considered.outside_share,
              considered.err_rms_uT);
  EXPECT_GT(white.z2_mean, 10.0);
  EXPECT_GT(white.outside_share, 0.3);
  EXPECT_LT(considered.z2_mean, 2.0);
  EXPECT_LE(considered.outside_share, 0.1);
  EXPECT_LT(considered.err_rms_uT, 1.5 * white.err_rms_uT);
}

// Learnt (soft_iron_estimate), twelve symmetric soft irons: the 3-sigma still holds, and the
// hard iron is found as if there were none (measured: z2 0.83, none outside, 0.009 uT RMS;
// white 1.73 uT). The filter learns S
// symmetric: a turn of the magnetometer's axes against the gyro's is not learnt (the general
// draws above: z2 62, docs/soft-iron.md).
TEST(Consistency, AnUnknownSoftIronIsLearnt) {
  const SoftIronRuns white = soft_iron_runs(SoftIronModel::kWhite, 12, true),
                     learnt = soft_iron_runs(SoftIronModel::kLearnt, 12, true);
  std::printf("soft iron 3 %%, 12 runs: learnt z2 %.2f outside %.2f err %.3f uT (white %.3f uT)\n", learnt.z2_mean,
              learnt.outside_share, learnt.err_rms_uT, white.err_rms_uT);
  EXPECT_LT(learnt.z2_mean, 2.0);
  EXPECT_LE(learnt.outside_share, 0.1);
  EXPECT_LT(learnt.err_rms_uT, 0.5 * white.err_rms_uT);
}

TEST(Consistency, RestNeitherWandersNorLearnsTheSplit) {
  Scenario s = load_preset("static");
  s.duration_s = 600.0;
  s.motion.segments[0].duration_s = 600.0;
  Simulation sim(s);
  double max_T_uT = 0.0, max_dT_move_uT = 0.0;
  Vec3 dT_at_1s = Vec3::Zero();
  bool have = false;
  RunningRms fused, raw;
  while (sim.step()) {
    const Snapshot& n = sim.snapshot();
    if (n.t_s < 1.0) continue;
    if (!have) {
      dT_at_1s = n.hard_iron_body_est_uT;
      have = true;
    }
    max_T_uT = std::max(max_T_uT, n.field_body_est_uT.norm());
    max_dT_move_uT = std::max(max_dT_move_uT, (n.hard_iron_body_est_uT - dT_at_1s).norm());
    fused.add(n.heading_fused_err_rad);
    raw.add(n.errors.heading_raw_rad);
  }
  EXPECT_LE(max_T_uT, 100.0);       // measured 0.2 uT
  EXPECT_LT(max_dT_move_uT, 10.0);  // measured 0.06 uT
  EXPECT_GE(sim.snapshot().hard_iron_3sigma_uT.minCoeff(), 20.0);  // measured 122 uT
  EXPECT_LE(deg(fused.rms()), deg(raw.rms()) + 1.0);
  EXPECT_EQ(sim.summary().fused_filter_share, 0.0);
}

TEST(Consistency, SpinAboutXNeverLearnsTheAxisFromGyroNoise) {
  // 10^7 steps: the unobservable direction [x; -x] keeps its uncertainty for good.
  Scenario s = load_preset("spin-x");
  s.duration_s = 100000.0;
  s.motion.segments[0].duration_s = s.duration_s;
  Simulation sim(s);
  RunningRms fused, raw;
  while (sim.step()) {
    const Snapshot& n = sim.snapshot();
    if (n.t_s < s.duration_s - 10000.0) continue;
    fused.add(n.heading_fused_err_rad);
    raw.add(n.errors.heading_raw_rad);
  }
  EXPECT_GE(sim.snapshot().hard_iron_3sigma_uT.x(), 10.0);  // measured 122 uT
  EXPECT_LE(deg(fused.rms()), deg(raw.rms()) + 1.0);
}

TEST(Consistency, UnobservablePresetsStayHonest) {
  // The paper's other cases, 10 seeds each: NEES within a margin of 6 and NIS of 3.
  for (const char* name : {"static", "spin-x", "spin-z-level", "spin-x-field-aid", "rest-spin-tumble"}) {
    const MonteCarloSummary m = run_seeds(load_preset(name), 10, 1);
    EXPECT_GT(m.nees_mean, 2.0) << name;
    EXPECT_LT(m.nees_mean, 9.0) << name;
    EXPECT_GT(m.nis_mean, 2.6) << name;
    EXPECT_LT(m.nis_mean, 3.4) << name;
    EXPECT_LE(m.heading_outside_3sigma_share, 0.02) << name;
  }
}

TEST(Consistency, AHardIronStepIsRelearntWithTheWalk) {
  // A constant hard iron that jumps by 10 uT (a part magnetised) after 3 minutes: with the
  // dT random walk (0.001 uT/sqrt(s): a memory of sqrt(r^2 dt / q) = 30 s) the filter follows,
  // to 1.5 uT a minute later; with the paper's constant dT its P_dd has shrunk like 1/t and
  // it is still far off (measured 7.5 uT).
  auto run = [](double walk) {
    Scenario s = load_preset("tumble");
    s.duration_s = 240.0;
    s.motion.segments[0].duration_s = 240.0;
    s.filter.hard_iron_walk_uT_sqrt_s = walk;
    Simulation sim(s);
    while (sim.time_s() < 180.0 - 1e-9) sim.step();
    Scenario stepped = sim.scenario();
    stepped.magnetometer.hard_iron_uT += Vec3(10.0, 0.0, 0.0);
    sim.apply_live(stepped);
    sim.run();
    return sim.summary().hard_iron_err_uT;
  };
  const double with_walk = run(0.001), without = run(0.0);
  EXPECT_LT(with_walk, 2.5);
  EXPECT_GT(without, 2.0 * with_walk);
}

TEST(Consistency, FirstOrderPhiIsBiasedAndTheNeesShowsIt) {
  // E - [w x] dt grows |T| every step (mag_filter tests); the honest Q does not cover that
  // bias, so the NEES of the first-order form stands out against the exact one's.
  Scenario exact = load_preset("tumble");
  Scenario first = exact;
  first.filter.propagation = Propagation::kFirstOrder;
  const MonteCarloSummary e = run_seeds(exact, 5, 1), f = run_seeds(first, 5, 1);
  EXPECT_GT(f.nees_mean, 3.0 * e.nees_mean);
}

// A hand-held turn about one sensor axis, as a user records one (two turns in 20 s, the
// hand wobbling by a few degrees), with an uncalibrated consumer gyro and the filter the
// replay gives such a recording (replay_defaults(io::find_device_profile("mpu6050-hmc5883l"))): the turn reads single-axis,
// and the hard iron along the axis is no better known than the filter says.
class HandHeldTurn : public ::testing::TestWithParam<int> {};

TEST_P(HandHeldTurn, ReadsSingleAxisAndOwnsUpToTheAxis) {
  const int axis = GetParam();
  Scenario s = load_preset("spin-x");
  s.duration_s = 24.0;
  s.motion.initial_euler_deg = Vec3(20.0, 5.0, -10.0);
  MotionSegment turn;
  turn.type = SegmentType::kHarmonic;
  turn.duration_s = 24.0;
  HarmonicAngle* angles[3] = {&turn.roll, &turn.pitch, &turn.yaw};  // about body x, y, z
  angles[axis]->rate_deg_s = 36.0;
  angles[(axis + 1) % 3]->amplitude_deg = 3.0;
  angles[(axis + 1) % 3]->frequency_hz = 0.9;
  angles[(axis + 2) % 3]->amplitude_deg = 2.5;
  angles[(axis + 2) % 3]->frequency_hz = 1.3;
  s.motion.segments = {turn};
  s.gyro.noise_deg_s = 0.13;
  s.gyro.bias_deg_s = Vec3(0.04, -0.03, 0.05);
  s.gyro.scale_factor_error = Vec3(0.012, -0.008, 0.01);
  s.gyro.misalignment << 0.0, 0.008, -0.01, -0.006, 0.0, 0.009, 0.01, -0.007, 0.0;
  s.filter = replay_defaults(io::find_device_profile("mpu6050-hmc5883l")).filter;
  s.filter.gyro_model.noise_deg_s = 0.13;
  s.filter.declination_sigma_deg = 0.0;
  Simulation sim(s);
  int single = 0, evaluations = 0;
  while (sim.step()) {
    if (!sim.snapshot().observability_updated || !sim.observability().valid) continue;
    ++evaluations;
    single += sim.observability().observability_case == ObservabilityCase::kSingleAxis ? 1 : 0;
  }
  EXPECT_GT(single, evaluations * 7 / 10) << single << " of " << evaluations;
  const Summary r = sim.summary();
  const double error = std::abs(r.hard_iron_est_uT[axis] - r.hard_iron_true_uT[axis]);
  EXPECT_LE(error, r.hard_iron_3sigma_uT[axis] + 2.0) << "axis " << axis;
}

INSTANTIATE_TEST_SUITE_P(AboutEachSensorAxis, HandHeldTurn, ::testing::Values(0, 1, 2));

}  // namespace
}  // namespace magcone
