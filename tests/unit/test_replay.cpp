// Replay (replay.hpp) of recordings made in memory from the Simulation (fixed seeds): the
// same estimator on the same inputs gives the same estimates; the BROAD-style
// heading/inclination split; gyro-bias removal in its four modes; R from the rest period;
// asynchronous streams; the replay window; the observability summary; the baselines; the
// fused heading; and the settings' JSON round trip (replay_io.hpp).
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "magcone/io/device_io.hpp"
#include "magcone/io/replay_io.hpp"
#include "magcone/replay.hpp"
#include "replay_support.hpp"
#include "magcone/rng.hpp"
#include "magcone/tuning.hpp"
#include "test_support.hpp"

namespace magcone {
namespace {

using test::load_preset;

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// What the simulation did at each step, beside the recording made from its sensors.
struct SimRun {
  Recording rec;
  std::vector<Vec3> hard_iron_est;
  std::vector<EulerZYX> euler_est;
  Summary summary;
  Vec3 field_nav_uT = Vec3::Zero();
};

// Sensors and truth of every step into a Recording, with the simulation's own estimates.
SimRun simulate(const Scenario& sc) {
  SimRun r;
  r.rec = test::empty_recording(sc);
  Simulation sim(sc);
  while (sim.step()) {
    const Snapshot& s = sim.snapshot();
    EXPECT_TRUE(s.sensors.has_accel) << "accelerometer slower than the gyro at t = " << s.t_s;
    test::record_step(s, r.rec, true);
    r.hard_iron_est.push_back(s.hard_iron_body_est_uT);
    r.euler_est.push_back(s.euler_est);
  }
  r.summary = sim.summary();
  r.field_nav_uT = sim.field_nav_uT();
  return r;
}

Scenario preset(const std::string& name, double duration_s) {
  Scenario sc = load_preset(name);
  sc.duration_s = duration_s;
  return sc;
}

// The 30 s tumble that several tests replay, simulated once.
const SimRun& tumble30() {
  static const SimRun r = simulate(preset("tumble", 30.0));
  return r;
}

// rest_s of rest, then a tumble, for the bias and noise tests.
Scenario rest_then_tumble(double rest_s, double tumble_s) {
  Scenario sc = load_preset("tumble");
  sc.name = "rest-then-tumble";
  MotionSegment rest;
  rest.type = SegmentType::kStatic;
  rest.duration_s = rest_s;
  MotionSegment tumble = sc.motion.segments.at(0);
  tumble.duration_s = tumble_s;
  sc.motion.segments = {rest, tumble};
  sc.duration_s = rest_s + tumble_s;
  return sc;
}

// The simulation's filter settings (a scenario's gravity channel knows the simulated
// accelerometer's noise), no bias removal, no noise from rest.
ReplaySettings plain_settings() {
  ReplaySettings s;
  s.gravity_filter = Scenario{}.gravity_filter;
  s.gyro_bias.mode = GyroBiasMode::kNone;
  s.noise_from_rest = false;
  return s;
}

using test::baseline;
using test::replay;

Mat3 Rz(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }
Mat3 R_about(const Vec3& axis, double a) { return Eigen::AngleAxisd(a, axis.normalized()).toRotationMatrix(); }

// ---------------------------------------------------------------------------------------
// Same estimator, same inputs.

TEST(ReplayVsSimulation, TumbleGivesTheSimulationsEstimatesStepByStep) {
  const SimRun& sim = tumble30();
  ASSERT_EQ(sim.rec.imu.size(), 3001u);
  ASSERT_EQ(sim.rec.mag.size(), 3001u);
  ReplaySettings settings = plain_settings();
  settings.settle_s = 10.0;
  Replay r(sim.rec, settings);
  std::size_t k = 0;
  double worst_dT = 0.0, worst_yaw = 0.0;
  while (r.step()) {
    ASSERT_LT(k, sim.hard_iron_est.size());
    EXPECT_DOUBLE_EQ(r.snapshot().t_s, sim.rec.imu[k].t_s);
    EXPECT_TRUE(r.snapshot().has_mag);
    EXPECT_TRUE(r.snapshot().has_truth);
    worst_dT = std::max(worst_dT, (r.snapshot().hard_iron_body_est_uT - sim.hard_iron_est[k]).norm());
    worst_yaw = std::max(worst_yaw, std::abs(wrap_pi(r.snapshot().euler_est.yaw_rad - sim.euler_est[k].yaw_rad)));
    ++k;
  }
  EXPECT_EQ(k, sim.rec.imu.size());
  // The replay's dt = t_k - t_(k-1) differs from the simulation's 1/100 s in the last bit;
  // the first steps (P0 = 800^2 uT^2) magnify that to 1e-7 uT, which then dies away.
  EXPECT_LT(worst_dT, 1e-6);
  EXPECT_LT(worst_yaw, 1e-7);
  const ReplaySummary s = r.summary();
  EXPECT_LT((s.hard_iron_est_uT - sim.summary.hard_iron_est_uT).norm(), 1e-9);
  EXPECT_LT((s.hard_iron_est_uT - sim.summary.hard_iron_true_uT).norm(), 0.5);
  EXPECT_EQ(s.samples, 3001u);
  EXPECT_EQ(s.imu_samples, 3001u);
  EXPECT_EQ(s.mag_samples, 3001u);
  EXPECT_TRUE(s.has_truth);
  EXPECT_EQ(s.truth_samples_scored, 2001u);  // [10, 30] s
  EXPECT_LT(s.heading_rmse_filter_deg, 0.5);
  EXPECT_LT(s.heading_rmse_deg, 0.5);
  EXPECT_LT(s.inclination_rmse_deg, 0.5);
  EXPECT_GT(s.heading_rmse_raw_deg, 10.0);  // the hard iron matters
  EXPECT_DOUBLE_EQ(s.r_uT_used, ReplaySettings{}.filter.r_uT);
  EXPECT_EQ(s.gyro_bias.mode, GyroBiasMode::kNone);
  EXPECT_FALSE(s.gyro_bias.found);
  EXPECT_EQ(s.gyro_bias.bias_rad_s, Vec3::Zero());
}

TEST(ReplayVsSimulation, WithExactTimeStepsTheEstimatesAreBitIdentical) {
  Scenario sc = preset("tumble", 10.0);
  sc.gyro.rate_hz = sc.accelerometer.rate_hz = sc.magnetometer.rate_hz = 128.0;  // dt = 2^-7 s, exact
  const SimRun sim = simulate(sc);
  Replay r(sim.rec, plain_settings());
  std::size_t k = 0, differ = 0;
  while (r.step()) {
    differ += r.snapshot().hard_iron_body_est_uT != sim.hard_iron_est[k] ? 1 : 0;
    differ += r.snapshot().euler_est.yaw_rad != sim.euler_est[k].yaw_rad ? 1 : 0;
    ++k;
  }
  EXPECT_EQ(k, 1281u);
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(r.summary().hard_iron_est_uT, sim.summary.hard_iron_est_uT);
}

// ---------------------------------------------------------------------------------------
// BROAD's split of the error rotation E = C_est C_true^T = Rz(heading) * swing.

TEST(ReplaySplitError, PureYawErrorIsHeadingOnly) {
  const Mat3 C_true = C_nav_body_from_euler({rad(30), rad(10), rad(-5)});
  for (double d_deg : {-170.0, -45.0, -1.0, 0.0, 2.5, 90.0, 179.0}) {
    const Mat3 C_est = Rz(rad(d_deg)) * C_true;
    const HeadingInclination e = split_error(C_est, C_true);
    EXPECT_NEAR(deg(e.heading_rad), d_deg, 1e-9) << d_deg;
    EXPECT_NEAR(deg(e.inclination_rad), 0.0, 1e-6) << d_deg;
    EXPECT_NEAR(deg(heading_error_part(C_est, C_true)), d_deg, 1e-9);
  }
  // Level: the heading error is the yaw difference, with the sign est - true.
  const Mat3 a = C_nav_body_from_euler({rad(50), 0, 0}), b = C_nav_body_from_euler({rad(20), 0, 0});
  EXPECT_NEAR(deg(heading_error_part(a, b)), 30.0, 1e-9);
  EXPECT_NEAR(deg(heading_error_part(b, a)), -30.0, 1e-9);
}

TEST(ReplaySplitError, PureTiltErrorIsInclinationOnly) {
  const Mat3 C_true = C_nav_body_from_euler({rad(-120), rad(25), rad(40)});
  for (const Vec3& axis : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, -2, 0)}) {  // horizontal nav axes
    for (double t_deg : {0.5, 7.0, 30.0, 80.0}) {
      const Mat3 C_est = R_about(axis, rad(t_deg)) * C_true;
      const HeadingInclination e = split_error(C_est, C_true);
      EXPECT_NEAR(deg(e.heading_rad), 0.0, 1e-9) << axis.transpose() << " " << t_deg;
      EXPECT_NEAR(deg(e.inclination_rad), t_deg, 1e-9) << axis.transpose() << " " << t_deg;
      EXPECT_NEAR(deg(inclination_error_part(C_est.row(2).transpose(), C_true.row(2).transpose())), t_deg, 1e-9);
    }
  }
  // Yaw then tilt: each part reads its own angle.
  const Mat3 C_est = Rz(rad(12)) * R_about(Vec3(0.3, 1, 0), rad(6)) * C_true;
  const HeadingInclination e = split_error(C_est, C_true);
  EXPECT_NEAR(deg(e.heading_rad), 12.0, 1e-9);
  EXPECT_NEAR(deg(e.inclination_rad), 6.0, 1e-9);
}

TEST(ReplaySplitError, AgreesWithTwistAboutNavDownAndAngleBetweenOnRandomAttitudes) {
  Rng rng(42);
  for (int i = 0; i < 200; ++i) {
    const Vec3 axis_true = rng.normal3(1.0);
    const Mat3 C_true = R_about(axis_true, rng.uniform(-kPi, kPi));
    const Vec3 axis_err = rng.normal3(1.0);
    const Mat3 C_est = R_about(axis_err, rng.uniform(-kPi, kPi)) * C_true;
    const HeadingInclination e = split_error(C_est, C_true);
    const double twist = twist_about_nav_down(C_est * C_true.transpose());
    EXPECT_NEAR(wrap_pi(e.heading_rad - twist), 0.0, 1e-9) << i;
    EXPECT_NEAR(e.inclination_rad, angle_between(C_est.transpose() * Vec3::UnitZ(), C_true.transpose() * Vec3::UnitZ()), 1e-9);
    EXPECT_GE(e.inclination_rad, 0.0);
  }
}

// ---------------------------------------------------------------------------------------
// Gyro bias.

const Vec3 kBiasDegS(2.0, -1.5, 1.0);  // of the order of a cheap MEMS gyro's

struct BiasedPair {
  SimRun biased, clean;
};

// The simulator's first sample (t = 0, dt = 0) carries no gyro reading (zero, not bias plus
// noise), unlike a real recording's first row: the bias tests start at the second one.
void drop_first_sample(SimRun& r) {
  r.rec.imu.erase(r.rec.imu.begin());
  r.rec.mag.erase(r.rec.mag.begin());
  r.rec.truth.erase(r.rec.truth.begin());
}

const BiasedPair& biased_pair() {
  static const BiasedPair p = [] {
    BiasedPair out;
    Scenario sc = rest_then_tumble(5.0, 20.0);
    out.clean = simulate(sc);
    sc.gyro.bias_deg_s = kBiasDegS;
    out.biased = simulate(sc);
    drop_first_sample(out.clean);
    drop_first_sample(out.biased);
    return out;
  }();
  return p;
}

TEST(ReplayGyroBias, DetectFindsTheRestPeriodAndRemovesTheBias) {
  const BiasedPair& p = biased_pair();
  ReplaySettings s;  // defaults: detect, noise from rest
  ASSERT_EQ(s.gyro_bias.mode, GyroBiasMode::kDetect);
  s.settle_s = 10.0;  // score the tumble, once converged
  const ReplaySummary r = replay(p.biased.rec, s);
  const GyroBiasReport& g = r.gyro_bias;
  EXPECT_EQ(g.mode, GyroBiasMode::kDetect);
  ASSERT_TRUE(g.found) << g.note;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(deg(g.bias_rad_s[i]), kBiasDegS[i], 0.01) << "axis " << i;
  EXPECT_GE(g.from_s, 0.01 - 1e-9);  // the recording's first sample
  EXPECT_LT(g.from_s, 1.0);          // the first rest period, found from its start
  EXPECT_LE(g.to_s, 5.0 + 1e-9);     // inside the rest segment
  EXPECT_GT(g.to_s, 4.5);            // and extended while it holds
  EXPECT_GE(g.to_s - g.from_s, s.gyro_bias.detect_window_s - 0.011);
  // The gyro noise there is the simulated one (0.05 deg/s per sample).
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(deg(g.rest_gyro_std_rad_s[i]), 0.05, 0.01);
  // Removing it is worth it: against leaving it in, and close to a bias-free gyro.
  ReplaySettings plain = plain_settings();
  plain.settle_s = s.settle_s;
  const ReplaySummary none = replay(p.biased.rec, plain);
  const ReplaySummary clean = replay(p.clean.rec, plain);
  EXPECT_LT(r.heading_rmse_filter_deg, 1.0);
  EXPECT_LT(r.heading_rmse_filter_deg, none.heading_rmse_filter_deg);
  EXPECT_LT((r.hard_iron_est_uT - p.biased.summary.hard_iron_true_uT).norm(), 0.5);
  EXPECT_LT((r.hard_iron_est_uT - clean.hard_iron_est_uT).norm(), 0.5);
}

TEST(ReplayGyroBias, WindowUsesTheGivenWindow) {
  const BiasedPair& p = biased_pair();
  ReplaySettings s;
  s.gyro_bias.mode = GyroBiasMode::kWindow;
  s.gyro_bias.window_from_s = 1.0;
  s.gyro_bias.window_to_s = 3.5;
  const ReplaySummary r = replay(p.biased.rec, s);
  ASSERT_TRUE(r.gyro_bias.found);
  EXPECT_EQ(r.gyro_bias.mode, GyroBiasMode::kWindow);
  EXPECT_NEAR(r.gyro_bias.from_s, 1.0, 1e-9);
  EXPECT_NEAR(r.gyro_bias.to_s, 3.5, 0.0101);
  // The bias is the plain mean of the gyro over exactly that window.
  Vec3 mean = Vec3::Zero();
  int n = 0;
  for (const ImuRecord& m : p.biased.rec.imu)
    if (m.t_s >= 1.0 && m.t_s <= 3.5) mean += m.gyro_body_rad_s, ++n;
  mean /= n;
  EXPECT_LT((r.gyro_bias.bias_rad_s - mean).norm(), 1e-15);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(deg(r.gyro_bias.bias_rad_s[i]), kBiasDegS[i], 0.01);
  // A window over the tumble gives a wrong "bias" (the mean rate there): the window is used.
  s.gyro_bias.window_from_s = 6.0;
  s.gyro_bias.window_to_s = 8.0;
  const ReplaySummary moving = replay(p.biased.rec, s);
  EXPECT_GT((moving.gyro_bias.bias_rad_s * kDegPerRad - kBiasDegS).norm(), 1.0);
  // A window with fewer than 10 gyro samples is refused.
  s.gyro_bias.window_from_s = 100.0;
  s.gyro_bias.window_to_s = 101.0;
  EXPECT_THROW(Replay(p.biased.rec, s), std::invalid_argument);
}

TEST(ReplayGyroBias, ValueSubtractsTheValueAndNoneLeavesIt) {
  const BiasedPair& p = biased_pair();
  // The two recordings differ by the bias alone (same seed, same noise).
  ASSERT_EQ(p.biased.rec.imu.size(), p.clean.rec.imu.size());
  for (std::size_t i = 0; i < p.biased.rec.imu.size(); ++i)
    ASSERT_LT((p.biased.rec.imu[i].gyro_body_rad_s - p.clean.rec.imu[i].gyro_body_rad_s - kBiasDegS * kRadPerDeg).norm(), 1e-12) << i;

  ReplaySettings value = plain_settings();
  value.settle_s = 10.0;
  value.gyro_bias.mode = GyroBiasMode::kValue;
  value.gyro_bias.value_deg_s = kBiasDegS;
  const ReplaySummary v = replay(p.biased.rec, value);
  ReplaySettings plain = plain_settings();
  plain.settle_s = 10.0;
  const ReplaySummary clean = replay(p.clean.rec, plain);
  EXPECT_EQ(v.gyro_bias.mode, GyroBiasMode::kValue);
  EXPECT_FALSE(v.gyro_bias.found);
  EXPECT_LT((v.gyro_bias.bias_rad_s - kBiasDegS * kRadPerDeg).norm(), 1e-15);
  // Subtracting the true bias makes the biased recording replay as the clean one.
  EXPECT_LT((v.hard_iron_est_uT - clean.hard_iron_est_uT).norm(), 1e-6);
  EXPECT_NEAR(v.heading_rmse_filter_deg, clean.heading_rmse_filter_deg, 1e-6);

  const ReplaySummary none = replay(p.biased.rec, plain);
  EXPECT_EQ(none.gyro_bias.mode, GyroBiasMode::kNone);
  EXPECT_EQ(none.gyro_bias.bias_rad_s, Vec3::Zero());
  EXPECT_GT((none.hard_iron_est_uT - clean.hard_iron_est_uT).norm(), 0.5);
  EXPECT_GT(none.heading_rmse_filter_deg, 2.0 * clean.heading_rmse_filter_deg);
}

TEST(ReplayGyroBias, NoRestPeriodIsReportedAsNotFound) {
  const SimRun& sim = tumble30();
  ReplaySettings s;  // detect
  const ReplaySummary r = replay(sim.rec, s);
  EXPECT_EQ(r.gyro_bias.mode, GyroBiasMode::kDetect);
  EXPECT_FALSE(r.gyro_bias.found);
  EXPECT_TRUE(contains(r.gyro_bias.note, "no rest period")) << r.gyro_bias.note;
  EXPECT_EQ(r.gyro_bias.bias_rad_s, Vec3::Zero());
  EXPECT_EQ(r.gyro_bias.rest_r_uT, 0.0);
  EXPECT_DOUBLE_EQ(r.r_uT_used, s.filter.r_uT);  // nothing to take R from
  const io::Json j = io::replay_summary_to_json(r);
  EXPECT_EQ(j["gyro_bias"]["rest_period_found"], false);
  EXPECT_FALSE(j["gyro_bias"].contains("rest_from_s"));
}

// Rest, tumble, rest, tumble; the gyro's bias steps during the first tumble (at 9 s), so
// the first rest measures the old one and only the second rest the new one.
const Vec3 kBias1DegS(2.0, -1.5, 1.0), kBias2DegS(2.4, -1.1, 0.7);

SimRun bias_step_run() {
  Scenario sc = load_preset("tumble");
  sc.name = "rest-tumble-rest-tumble";
  MotionSegment rest;
  rest.type = SegmentType::kStatic;
  rest.duration_s = 5.0;
  MotionSegment tumble = sc.motion.segments.at(0);
  tumble.duration_s = 8.0;
  sc.motion.segments = {rest, tumble, rest, tumble};
  sc.duration_s = 36.0;
  SimRun r = simulate(sc);
  drop_first_sample(r);
  for (ImuRecord& m : r.rec.imu) m.gyro_body_rad_s += (m.t_s < 9.0 ? kBias1DegS : kBias2DegS) * kRadPerDeg;
  return r;
}

TEST(ReplayGyroBias, TrackRestFindsTheBiasOfTheSecondRest) {
  const SimRun sim = bias_step_run();
  ReplaySettings s;  // detect
  s.settle_s = 20.0;  // score the second tumble
  s.gyro_bias.track_rest = false;
  const ReplaySummary fixed = replay(sim.rec, s);
  s.gyro_bias.track_rest = true;
  // By the default walk (0.002 deg/s/sqrt(s)) a step of 0.5 deg/s in 13 s is a 20-sigma
  // event: the update weighs the old estimate in and the new rest windows take it most of
  // the way. A gyro that does that is stated as one that wanders that much.
  const ReplaySummary cautious = replay(sim.rec, s);
  for (int i = 0; i < 3; ++i) {
    const double step = kBias2DegS[i] - kBias1DegS[i];
    EXPECT_GT((deg(cautious.gyro_bias.bias_end_rad_s[i]) - kBias1DegS[i]) / step, 0.8) << "axis " << i;
  }
  s.gyro_bias.track_walk_deg_s_sqrt_s = 0.1;
  const ReplaySummary tracked = replay(sim.rec, s);
  // The first rest gives the old bias either way.
  ASSERT_TRUE(fixed.gyro_bias.found);
  EXPECT_LT(fixed.gyro_bias.to_s, 5.0 + 1e-9);
  for (const ReplaySummary* r : {&fixed, &tracked})
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(deg(r->gyro_bias.bias_rad_s[i]), kBias1DegS[i], 0.01) << "axis " << i;
  EXPECT_EQ(fixed.gyro_bias.rest_updates, 0);
  EXPECT_EQ(fixed.gyro_bias.bias_end_rad_s, fixed.gyro_bias.bias_rad_s);
  // Tracking takes the second rest's (13-18 s) and only that: no window inside a tumble.
  EXPECT_GE(tracked.gyro_bias.rest_updates, 1);
  EXPECT_LE(tracked.gyro_bias.rest_updates, 3);  // 5 s of rest, one fresh 2 s window at a time
  EXPECT_GT(tracked.gyro_bias.last_rest_to_s, 15.0);
  EXPECT_LE(tracked.gyro_bias.last_rest_to_s, 18.0 + 1e-9);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(deg(tracked.gyro_bias.bias_end_rad_s[i]), kBias2DegS[i], 0.01) << "axis " << i;
  // Its sigma says how well: the rest windows' mean of 0.05 deg/s noise, then the walk over
  // the last tumble.
  EXPECT_LT(deg(tracked.gyro_bias.bias_sigma_end_rad_s), 0.5);
  EXPECT_GT(deg(tracked.gyro_bias.bias_sigma_end_rad_s), 0.1 * std::sqrt(18.0) * 0.9);
  // And it pays: the second tumble's heading against the stale bias's.
  EXPECT_LT(tracked.heading_rmse_filter_deg, 0.5 * fixed.heading_rmse_filter_deg)
      << tracked.heading_rmse_filter_deg << " against " << fixed.heading_rmse_filter_deg;
  const io::Json j = io::replay_summary_to_json(tracked);
  EXPECT_EQ(j["gyro_bias"]["rest_updates"], tracked.gyro_bias.rest_updates);
  EXPECT_NEAR(j["gyro_bias"]["bias_end_deg_s"][0].get<double>(), kBias2DegS[0], 0.01);
  // Mode none tracks nothing.
  s.gyro_bias.mode = GyroBiasMode::kNone;
  EXPECT_EQ(replay(sim.rec, s).gyro_bias.rest_updates, 0);
}

// A steady spin has a gyro as quiet as a resting one (per-axis standard deviation = noise)
// and, about the vertical, a constant accelerometer too; detect must not take it for a rest
// period and subtract the spin rate as "bias" (that turns the spin into no rotation and
// wrecks the estimate: dT of thousands of uT). Fails with replay.cpp's detect_rest as it is:
// see the report.
TEST(ReplayGyroBias, DetectDoesNotTakeASteadySpinForRest) {
  for (const char* name : {"spin-x", "spin-z-level"}) {
    const Scenario sc = preset(name, 20.0);
    const ReplaySummary r = replay(simulate(sc).rec, ReplaySettings{});  // defaults: detect
    EXPECT_LT(deg(r.gyro_bias.bias_rad_s.norm()), 1.0) << name << ": removed bias " << deg(r.gyro_bias.bias_rad_s.x()) << ", "
                                                       << deg(r.gyro_bias.bias_rad_s.y()) << ", " << deg(r.gyro_bias.bias_rad_s.z())
                                                       << " deg/s over [" << r.gyro_bias.from_s << ", " << r.gyro_bias.to_s << "] s";
    EXPECT_EQ(r.dominant_case, ObservabilityCase::kSingleAxis) << name;
    // Across the spin axis dT is observable and right; along it only T + dT is seen, so
    // that part wanders with the noise, but it is not blown up to thousands of uT.
    const Vec3 axis = std::string(name) == "spin-x" ? Vec3::UnitX() : Vec3::UnitZ();
    const Vec3 err = r.hard_iron_est_uT - sc.magnetometer.hard_iron_uT;
    EXPECT_LT((err - err.dot(axis) * axis).norm(), 3.0) << name;
    EXPECT_LT(r.hard_iron_est_uT.norm(), 500.0) << name;
  }
}

TEST(ReplayNoise, NoiseFromRestSetsRByTheThreeSigmaRule) {
  for (double noise_uT : {0.3, 0.8}) {
    Scenario sc = rest_then_tumble(5.0, 5.0);
    sc.magnetometer.noise_uT = noise_uT;
    const SimRun sim = simulate(sc);
    ReplaySettings s;
    s.filter.r_uT = 5.0;  // far from either noise: the used value must come from the rest period
    const ReplaySummary r = replay(sim.rec, s);
    ASSERT_TRUE(r.gyro_bias.found);
    std::vector<Vec3> rest;
    for (const MagRecord& m : sim.rec.mag)
      if (m.t_s >= r.gyro_bias.from_s && m.t_s <= r.gyro_bias.to_s) rest.push_back(m.mag_body_uT);
    ASSERT_GE(rest.size(), 200u);
    const double expected = tune_r_three_sigma(rest).r_uT;
    EXPECT_DOUBLE_EQ(r.gyro_bias.rest_r_uT, expected);
    EXPECT_DOUBLE_EQ(r.r_uT_used, expected);
    EXPECT_NEAR(r.r_uT_used, noise_uT, 0.25 * noise_uT) << "simulated noise " << noise_uT;
    // Off: the given R is used.
    s.noise_from_rest = false;
    EXPECT_DOUBLE_EQ(replay(sim.rec, s).r_uT_used, 5.0);
  }
}

// ---------------------------------------------------------------------------------------
// Asynchronous streams: magnetometer at 33 Hz between 100 Hz gyro samples.

TEST(ReplayAsync, MagnetometerBetweenGyroSamplesIsMergedInTimeOrderAndConverges) {
  const Scenario sc = preset("tumble", 30.0);
  Simulation sim(sc);
  Recording rec;
  rec.source = "async";
  rec.format = "generic";
  while (sim.step()) {
    const Snapshot& s = sim.snapshot();
    rec.imu.push_back({s.t_s, s.sensors.gyro_body_rad_s, s.sensors.accel_body_m_s2});
    rec.truth.push_back({s.t_s, s.C_nav_body_true, true});
  }
  Rng rng(7);
  for (int k = 0;; ++k) {
    const double t = 0.005 + k / 33.0;
    if (t > sc.duration_s) break;
    const Mat3 C = sim.motion().at(t).C_nav_body;
    rec.mag.push_back({t, C.transpose() * sim.field_nav_uT() + sc.magnetometer.hard_iron_uT + rng.normal3(sc.magnetometer.noise_uT)});
  }
  ASSERT_EQ(rec.imu.size(), 3001u);
  ASSERT_GT(rec.mag.size(), 980u);

  ReplaySettings settings = plain_settings();
  settings.settle_s = 10.0;
  Replay r(rec, settings);
  double t_prev = -1.0;
  std::size_t mag_events = 0, imu_events = 0, k_mag = 0;
  while (r.step()) {
    const ReplaySnapshot& s = r.snapshot();
    EXPECT_GT(s.t_s, t_prev);  // strictly in time order
    t_prev = s.t_s;
    if (s.has_mag) {
      ASSERT_LT(k_mag, rec.mag.size());
      EXPECT_DOUBLE_EQ(s.t_s, rec.mag[k_mag].t_s);
      EXPECT_EQ(s.mag_body_uT, rec.mag[k_mag].mag_body_uT);
      EXPECT_FALSE(s.has_truth);  // the reference is at the gyro instants
      ++k_mag;
      ++mag_events;
    } else {
      ++imu_events;
    }
  }
  EXPECT_EQ(mag_events, rec.mag.size());
  EXPECT_EQ(imu_events, rec.imu.size());
  const ReplaySummary s = r.summary();
  EXPECT_EQ(s.samples, rec.imu.size() + rec.mag.size());
  EXPECT_EQ(s.mag_samples, rec.mag.size());
  EXPECT_EQ(s.imu_samples, rec.imu.size());
  EXPECT_LT((s.hard_iron_est_uT - sc.magnetometer.hard_iron_uT).norm(), 0.5);
  EXPECT_LT(s.heading_rmse_filter_deg, 1.0);
  EXPECT_GT(s.heading_rmse_raw_deg, 10.0);
  EXPECT_EQ(s.dominant_case, ObservabilityCase::kChangingAxis);
}

// ---------------------------------------------------------------------------------------
// Window and settle.

TEST(ReplayWindow, TFromTToAndSettleRestrictTheScoredSamples) {
  const SimRun& sim = tumble30();
  ReplaySettings s = plain_settings();
  s.t_from_s = 10.0;
  s.t_to_s = 20.0;
  s.settle_s = 2.0;
  Replay r(sim.rec, s);
  double first = -1.0, last = -1.0;
  while (r.step()) {
    if (first < 0.0) first = r.snapshot().t_s;
    last = r.snapshot().t_s;
  }
  std::size_t in_window = 0, scored = 0;
  double t_first = 1e9;
  for (const ImuRecord& m : sim.rec.imu)
    if (m.t_s >= 10.0 && m.t_s <= 20.0) ++in_window, t_first = std::min(t_first, m.t_s);
  for (const TruthRecord& t : sim.rec.truth)
    if (t.t_s >= t_first + 2.0 - 1e-9 && t.t_s <= 20.0) ++scored;
  const ReplaySummary sum = r.summary();
  EXPECT_NEAR(first, 10.0, 1e-9);
  EXPECT_NEAR(last, 20.0, 1e-9);
  EXPECT_NEAR(sum.t_from_s, 10.0, 1e-9);
  EXPECT_NEAR(sum.t_to_s, 20.0, 1e-9);
  EXPECT_DOUBLE_EQ(sum.settle_s, 2.0);
  EXPECT_EQ(in_window, 1001u);
  EXPECT_EQ(sum.imu_samples, in_window);
  EXPECT_EQ(sum.mag_samples, in_window);
  EXPECT_EQ(scored, 801u);
  EXPECT_EQ(sum.truth_samples_scored, scored);
  // Only the scored samples enter the RMS: without settle the first (unconverged) seconds
  // count and the RMS grows.
  s.settle_s = 0.0;
  const ReplaySummary early = replay(sim.rec, s);
  EXPECT_EQ(early.truth_samples_scored, in_window);
  EXPECT_GT(early.heading_rmse_filter_deg, sum.heading_rmse_filter_deg);
  // A window beyond the recording is clipped to it.
  s.t_from_s = -50.0;
  s.t_to_s = 1e6;
  const ReplaySummary all = replay(sim.rec, s);
  EXPECT_DOUBLE_EQ(all.t_from_s, 0.0);
  EXPECT_NEAR(all.t_to_s, 30.0, 1e-9);
  EXPECT_EQ(all.imu_samples, sim.rec.imu.size());
}

// ---------------------------------------------------------------------------------------
// The magnetometer's lag behind the gyro, estimated from the recording.

// Hand-held shaking (Euler-angle sines of 0.5-0.9 Hz): the rate changes fast, which is what
// shows a lag in dm/dt = -w x (m - dT) (a steady spin looks the same at any lag).
const SimRun& shaking30() {
  static const SimRun r = [] {
    Scenario sc = preset("tumble", 30.0);
    MotionSegment m;
    m.type = SegmentType::kHarmonic;
    m.duration_s = 30.0;
    m.yaw = {60.0, 0.5, 0.0, 0.0};
    m.pitch = {30.0, 0.7, 40.0, 0.0};
    m.roll = {40.0, 0.9, 80.0, 0.0};
    sc.motion.segments = {m};
    return simulate(sc);
  }();
  return r;
}

TEST(ReplayMagDelay, EstimatesAKnownLagAndFindsNoneWhereThereIsNone) {
  // The readings stamped 12 or 25 ms late (each is the field of that long before its
  // stamp): the fit finds the lag to a fraction of a millisecond; on time, and in a steady
  // tumble whose rates hardly change, no lag stands out of the noise and none is applied.
  MagDelaySettings d;
  d.estimate = true;
  for (const SimRun* run : {&shaking30(), &tumble30()}) {
    const MagDelayEstimate none = estimate_magnetometer_delay(run->rec, Vec3::Zero(), d);
    EXPECT_FALSE(none.found) << none.note << " " << none.delay_s;
    EXPECT_EQ(none.delay_s, 0.0);
  }
  for (double lag_s : {0.012, 0.025}) {
    Recording late = shaking30().rec;
    for (MagRecord& m : late.mag) m.t_s += lag_s;
    const MagDelayEstimate e = estimate_magnetometer_delay(late, Vec3::Zero(), d);
    ASSERT_TRUE(e.found) << e.note;
    EXPECT_NEAR(e.delay_s, lag_s, 1e-3);
    EXPECT_LT(e.rms_at_delay_uT_s, e.rms_at_zero_uT_s);
  }
}

TEST(ReplayMagDelay, RemovingTheLagRestoresTheHeading) {
  // A 25 ms lag while shaking costs the filter its heading (the field it sees is the body's
  // of 25 ms before, against the tilt of now); with the lag estimated and every reading
  // taken at t - delay it is as good as on time, and the replay reports what it used.
  Recording late = shaking30().rec;
  for (MagRecord& m : late.mag) m.t_s += 0.025;
  ReplaySettings s = plain_settings();
  s.settle_s = 10.0;
  const ReplaySummary on_time = replay(shaking30().rec, s);
  const ReplaySummary lagged = replay(late, s);
  s.magnetometer_delay.estimate = true;
  const ReplaySummary fixed = replay(late, s);
  EXPECT_TRUE(fixed.magnetometer_delay.found) << fixed.magnetometer_delay.note;
  EXPECT_NEAR(fixed.magnetometer_delay.delay_s, 0.025, 1e-3);
  EXPECT_GT(lagged.heading_rmse_filter_deg, 2.0 * on_time.heading_rmse_filter_deg);
  EXPECT_LT(fixed.heading_rmse_filter_deg, 1.2 * on_time.heading_rmse_filter_deg);
  // A given value is used as given.
  s.magnetometer_delay.estimate = false;
  s.magnetometer_delay.value_s = 0.025;
  const ReplaySummary given = replay(late, s);
  EXPECT_DOUBLE_EQ(given.magnetometer_delay.delay_s, 0.025);
  EXPECT_LT(given.heading_rmse_filter_deg, 1.2 * on_time.heading_rmse_filter_deg);
}

// BROAD's metric: the same errors, RMS over the rows marked movement == 1 of the whole
// replayed part (no settle); absent, with a note, without a movement column.
TEST(ReplayBroadMetric, CountsOnlyMovementRowsAndIgnoresSettle) {
  SimRun sim = tumble30();
  sim.rec.has_movement = true;
  std::size_t moving = 0;
  for (TruthRecord& t : sim.rec.truth) {
    t.movement = t.t_s >= 5.0 && t.t_s < 25.0;
    moving += t.movement ? 1 : 0;
  }
  ReplaySettings s = plain_settings();
  s.settle_s = 10.0;
  const ReplaySummary sum = replay(sim.rec, s);
  EXPECT_EQ(sum.broad_samples_scored, moving);
  EXPECT_GT(moving, 1900u);
  EXPECT_TRUE(std::isfinite(sum.broad_heading_rmse_deg));
  EXPECT_TRUE(std::isfinite(sum.broad_inclination_rmse_deg));
  // 5-10 s (before settle) counts in BROAD's metric, not in the settled one: the early
  // error is larger, and the two RMS differ.
  EXPECT_NE(sum.broad_heading_rmse_deg, sum.heading_rmse_deg);
  // Every movement row at once: the RMS over exactly those errors, step by step.
  Replay r(sim.rec, s);
  RunningRms h, inc;
  std::size_t k = 0;
  while (r.step()) {
    const ReplaySnapshot& snap = r.snapshot();
    if (!snap.has_truth) continue;
    while (k < sim.rec.truth.size() && sim.rec.truth[k].t_s < snap.t_s) ++k;
    if (sim.rec.truth[k].movement) {
      h.add(snap.error_fused.heading_rad);
      inc.add(snap.error_fused.inclination_rad);
    }
  }
  EXPECT_NEAR(r.summary().broad_heading_rmse_deg, deg(h.rms()), 1e-9);
  EXPECT_NEAR(r.summary().broad_inclination_rmse_deg, deg(inc.rms()), 1e-9);
  for (const BaselineResult& b : sum.baselines) {
    if (b.available) {
      EXPECT_TRUE(std::isfinite(b.broad_heading_rmse_deg)) << b.name;
    }
  }
}

TEST(ReplayBroadMetric, AbsentWithANoteWithoutAMovementColumn) {
  const ReplaySummary sum = replay(tumble30().rec, plain_settings());
  EXPECT_EQ(sum.broad_samples_scored, 0u);
  EXPECT_TRUE(contains(sum.broad_note, "movement")) << sum.broad_note;
  EXPECT_TRUE(std::isnan(sum.broad_heading_rmse_deg));
}

TEST(ReplayWindow, FewerThanTwoSamplesInTheWindowThrow) {
  const SimRun sim = simulate(preset("tumble", 2.0));
  ReplaySettings s = plain_settings();
  s.t_from_s = 1.0;
  s.t_to_s = 1.005;  // one gyro sample
  EXPECT_THROW(Replay(sim.rec, s), std::invalid_argument);
  s.t_from_s = 5.0;  // after the recording
  s.t_to_s = 6.0;
  EXPECT_THROW(Replay(sim.rec, s), std::invalid_argument);
  s.t_from_s = 1.0;
  s.t_to_s = 1.0;  // empty window
  EXPECT_THROW(Replay(sim.rec, s), std::invalid_argument);
  s.t_to_s = 1.011;  // two gyro samples: fine
  EXPECT_NO_THROW(Replay(sim.rec, s));
  // Two gyro samples but one magnetometer sample.
  Recording one_mag = sim.rec;
  one_mag.mag = {sim.rec.mag[100], sim.rec.mag[150]};
  s.t_from_s = 0.95;
  s.t_to_s = 1.2;
  EXPECT_THROW(Replay(one_mag, s), std::invalid_argument);
  // Too short a recording.
  Recording tiny = sim.rec;
  tiny.imu.resize(1);
  EXPECT_THROW(Replay(tiny, ReplaySettings{}), std::invalid_argument);
  tiny = sim.rec;
  tiny.mag.resize(1);
  EXPECT_THROW(Replay(tiny, ReplaySettings{}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// Observability summary.

// The motion's case, with the gyro as recorded (gyro_bias.mode none: these gyros have no
// bias, and see ReplayGyroBias.DetectDoesNotTakeASteadySpinForRest for what detect does to
// a steady spin).
TEST(ReplayObservability, DominantCaseOfStaticSpinXAndTumble) {
  struct Case {
    const char* preset;
    ObservabilityCase want;
  };
  for (const Case& c : {Case{"static", ObservabilityCase::kNoRotation}, Case{"spin-x", ObservabilityCase::kSingleAxis},
                        Case{"tumble", ObservabilityCase::kChangingAxis}}) {
    const SimRun sim = simulate(preset(c.preset, 20.0));
    ReplaySettings s;
    s.gyro_bias.mode = GyroBiasMode::kNone;
    const ReplaySummary r = replay(sim.rec, s);
    EXPECT_EQ(r.dominant_case, c.want) << c.preset;
    EXPECT_GT(r.case_share[static_cast<std::size_t>(c.want)], 0.9) << c.preset;
    EXPECT_NEAR(r.case_share[0] + r.case_share[1] + r.case_share[2], 1.0, 1e-12) << c.preset;
    EXPECT_EQ(r.observability.observability_case, c.want) << c.preset;  // the last window
    EXPECT_EQ(r.dominant_case_aided, c.want) << c.preset;                // no aid: nothing added
    EXPECT_FALSE(r.field_aid);
    const io::Json j = io::replay_summary_to_json(r);
    EXPECT_EQ(j["dominant_case"], case_name(c.want));
    EXPECT_EQ(j["case_share"][case_name(c.want)], r.case_share[static_cast<std::size_t>(c.want)]);
  }
  // Static with the default (detect: the whole record is a rest period) is no rotation too.
  EXPECT_EQ(replay(simulate(preset("static", 20.0)).rec, ReplaySettings{}).dominant_case, ObservabilityCase::kNoRotation);
}

TEST(ReplayObservability, FieldAidMakesSpinXChangingAxis) {
  const Scenario sc = preset("spin-x", 20.0);
  const SimRun sim = simulate(sc);
  ReplaySettings s;
  s.gyro_bias.mode = GyroBiasMode::kNone;
  s.settle_s = 10.0;
  s.filter.field_aid.enabled = true;
  s.earth_field.magnitude_uT = sc.earth_field.magnitude_uT;
  s.earth_field.inclination_deg = sc.earth_field.inclination_deg;
  const ReplaySummary aided = replay(sim.rec, s);
  EXPECT_TRUE(aided.field_aid);
  EXPECT_EQ(aided.dominant_case, ObservabilityCase::kSingleAxis);  // the motion has not changed
  EXPECT_EQ(aided.dominant_case_aided, ObservabilityCase::kChangingAxis);
  EXPECT_GT(aided.case_share_aided[2], 0.9);
  EXPECT_EQ(aided.observability.rank_aided, 6);
  EXPECT_LT((aided.hard_iron_est_uT - sc.magnetometer.hard_iron_uT).norm(), 0.5);
  s.filter.field_aid.enabled = false;
  const ReplaySummary plain = replay(sim.rec, s);
  EXPECT_EQ(plain.dominant_case_aided, ObservabilityCase::kSingleAxis);
  EXPECT_GT(std::abs(plain.hard_iron_est_uT.x() - sc.magnetometer.hard_iron_uT.x()), 2.0);  // x stays mixed
  EXPECT_GT(plain.heading_rmse_filter_deg, 5.0 * aided.heading_rmse_filter_deg);
}

// ---------------------------------------------------------------------------------------
// Baselines.

TEST(ReplayBaselines, SphereFitOnATumbleRecoversTheHardIron) {
  const Scenario sc = preset("tumble", 30.0);
  const SimRun& sim = tumble30();
  const ReplaySummary r = replay(sim.rec, ReplaySettings{});
  ASSERT_EQ(r.baselines.size(), 5u);
  EXPECT_EQ(r.baselines[0].name, "uncompensated");
  EXPECT_EQ(r.baselines[1].name, "sphere_fit");
  EXPECT_EQ(r.baselines[2].name, "ellipsoid_fit");
  EXPECT_EQ(r.baselines[3].name, "complementary");
  EXPECT_EQ(r.baselines[4].name, "vqf");
  const BaselineResult& sphere = baseline(r, "sphere_fit");
  ASSERT_TRUE(sphere.available) << sphere.note;
  EXPECT_LT((sphere.offset_uT - sc.magnetometer.hard_iron_uT).norm(), 0.1) << sphere.offset_uT.transpose();
  EXPECT_NEAR(sphere.radius_uT, sc.earth_field.magnitude_uT, 0.2);
  EXPECT_LT(sphere.heading_rmse_deg, 2.0);
  const BaselineResult& ellipsoid = baseline(r, "ellipsoid_fit");
  ASSERT_TRUE(ellipsoid.available) << ellipsoid.note;
  EXPECT_LT((ellipsoid.offset_uT - sc.magnetometer.hard_iron_uT).norm(), 0.2);
  EXPECT_LT((ellipsoid.soft_iron - Mat3::Identity()).norm(), 0.02);
  EXPECT_LT(ellipsoid.heading_rmse_deg, 2.0);
  // Every baseline shares the gravity channel's tilt, hence its inclination error.
  for (const char* n : {"uncompensated", "sphere_fit", "ellipsoid_fit"})
    EXPECT_DOUBLE_EQ(baseline(r, n).inclination_rmse_deg, r.inclination_rmse_deg) << n;
}

TEST(ReplayBaselines, UncompensatedAndComplementaryAreBiasedByTheHardIron) {
  Scenario sc = preset("tumble", 30.0);
  ReplaySettings s;
  s.settle_s = 10.0;
  const ReplaySummary with = replay(tumble30().rec, s);
  sc.magnetometer.hard_iron_uT = Vec3::Zero();
  const ReplaySummary without = replay(simulate(sc).rec, s);
  const BaselineResult& raw_with = baseline(with, "uncompensated");
  const BaselineResult& raw_without = baseline(without, "uncompensated");
  EXPECT_TRUE(raw_with.available);
  EXPECT_DOUBLE_EQ(raw_with.heading_rmse_deg, with.heading_rmse_raw_deg);
  EXPECT_GT(raw_with.heading_rmse_deg, 20.0);
  EXPECT_LT(raw_without.heading_rmse_deg, 2.0);  // the error is the hard iron's
  const BaselineResult& cf_with = baseline(with, "complementary");
  const BaselineResult& cf_without = baseline(without, "complementary");
  EXPECT_TRUE(cf_with.available);
  EXPECT_GT(cf_with.heading_rmse_deg, 10.0);
  EXPECT_LT(cf_without.heading_rmse_deg, 3.0);
  // The filter is not: it learns dT.
  EXPECT_LT(with.heading_rmse_filter_deg, 1.0);
}

TEST(ReplayBaselines, SphereFitIsUnavailableOnAStaticRecordingWithANote) {
  const SimRun sim = simulate(preset("static", 10.0));
  const ReplaySummary r = replay(sim.rec, ReplaySettings{});
  const BaselineResult& sphere = baseline(r, "sphere_fit");
  EXPECT_FALSE(sphere.available);
  EXPECT_FALSE(sphere.note.empty());
  EXPECT_TRUE(contains(sphere.note, "directions") || contains(sphere.note, "degenerate")) << sphere.note;
  EXPECT_FALSE(baseline(r, "ellipsoid_fit").available);
  EXPECT_FALSE(baseline(r, "ellipsoid_fit").note.empty());
  const io::Json j = io::replay_summary_to_json(r);
  EXPECT_TRUE(j["baselines"]["sphere_fit"]["heading_rmse_deg"].is_null());
  EXPECT_TRUE(j["baselines"]["sphere_fit"]["offset_uT"].is_null());
  EXPECT_EQ(j["baselines"]["sphere_fit"]["note"], sphere.note);
  EXPECT_TRUE(j["baselines"]["uncompensated"]["heading_rmse_deg"].is_number());
}

// ---------------------------------------------------------------------------------------
// Fused heading: the filter's while it vouches for itself, else the uncompensated one.

TEST(ReplayFused, RestThenTumbleFallsBackWhileTheFilterIsBlind) {
  const SimRun sim = simulate(rest_then_tumble(10.0, 20.0));
  const ReplaySummary r = replay(sim.rec, ReplaySettings{});
  EXPECT_LT(r.filter_heading_share, 1.0);
  EXPECT_GT(r.filter_heading_share, 0.3);
  EXPECT_LE(r.heading_rmse_deg, r.heading_rmse_raw_deg);
  EXPECT_LE(r.heading_rmse_deg, r.heading_rmse_filter_deg + 1e-12);
  // During the rest the fused heading is the uncompensated one, in the tumble the filter's.
  Replay rp(sim.rec, ReplaySettings{});
  std::size_t rest_filter = 0, rest_n = 0, late_filter = 0, late_n = 0;
  while (rp.step()) {
    const ReplaySnapshot& s = rp.snapshot();
    if (!s.has_truth) continue;
    const double fused = s.fused_uses_filter ? s.error.heading_rad : s.error_raw.heading_rad;
    EXPECT_EQ(s.error_fused.heading_rad, fused);
    if (s.t_s < 9.0) rest_filter += s.fused_uses_filter, ++rest_n;
    if (s.t_s > 20.0) late_filter += s.fused_uses_filter, ++late_n;
  }
  EXPECT_EQ(rest_filter, 0u) << "of " << rest_n;
  EXPECT_EQ(late_filter, late_n);
}

// ---------------------------------------------------------------------------------------
// Settings JSON (replay_io.hpp).

ReplaySettings changed_settings() {
  ReplaySettings s;
  s.t_from_s = 1.5;
  s.t_to_s = 20.25;
  s.settle_s = 3.0;
  s.earth_field.magnitude_uT = 44.0;
  s.earth_field.inclination_deg = 69.0;
  s.earth_field.declination_deg = 2.5;
  s.noise_from_rest = false;
  s.gyro_bias.mode = GyroBiasMode::kWindow;
  s.gyro_bias.window_from_s = 1.0;
  s.gyro_bias.window_to_s = 4.0;
  s.gyro_bias.value_deg_s = Vec3(0.1, -0.2, 0.3);
  s.gyro_bias.detect_window_s = 3.0;
  s.gyro_bias.detect_max_std_deg_s = 0.25;
  s.gyro_bias.detect_max_accel_std_m_s2 = 0.05;
  s.filter.r_uT = 0.7;
  s.filter.q_uT2 = 1e-5;
  s.filter.field_aid.enabled = true;
  s.gravity_filter.r_m_s2 = 0.8;
  s.gravity_filter.accel_adaptive = true;
  s.gravity_filter.accel_correlation_s = 0.05;
  s.gravity_filter.accel_release_s = 2.0;
  s.gyro_bias.track_rest = true;
  s.gyro_bias.track_walk_deg_s_sqrt_s = 0.01;
  s.observability.window_s = 3.0;
  s.complementary.k_mag_1_s = 0.25;
  return s;
}

TEST(ReplaySettingsJson, RoundTripKeepsEveryChangedField) {
  const ReplaySettings s = changed_settings();
  const io::Json j = io::to_json(s);
  EXPECT_EQ(j["gyro_bias"]["mode"], "window");
  EXPECT_EQ(j["earth_field"]["magnitude_uT"], 44.0);
  EXPECT_EQ(j["noise_from_rest"], false);
  const ReplaySettings back = io::from_json<ReplaySettings>(io::Json::parse(j.dump()));
  EXPECT_EQ(io::to_json(back), j);
  EXPECT_EQ(back.t_from_s, 1.5);
  EXPECT_EQ(back.t_to_s, 20.25);
  EXPECT_EQ(back.settle_s, 3.0);
  EXPECT_EQ(back.earth_field.declination_deg, 2.5);
  EXPECT_FALSE(back.noise_from_rest);
  EXPECT_EQ(back.gyro_bias.mode, GyroBiasMode::kWindow);
  EXPECT_EQ(back.gyro_bias.window_to_s, 4.0);
  EXPECT_EQ(back.gyro_bias.value_deg_s, Vec3(0.1, -0.2, 0.3));
  EXPECT_EQ(back.gyro_bias.detect_max_accel_std_m_s2, 0.05);
  EXPECT_EQ(back.filter.r_uT, 0.7);
  EXPECT_TRUE(back.filter.field_aid.enabled);
  EXPECT_EQ(back.gravity_filter.r_m_s2, 0.8);
  EXPECT_TRUE(back.gravity_filter.accel_adaptive);
  EXPECT_EQ(back.gravity_filter.accel_correlation_s, 0.05);
  EXPECT_EQ(back.gravity_filter.accel_release_s, 2.0);
  EXPECT_TRUE(back.gyro_bias.track_rest);
  EXPECT_EQ(back.gyro_bias.track_walk_deg_s_sqrt_s, 0.01);
  EXPECT_EQ(j["gravity_filter"]["accel_adaptive"], true);
  EXPECT_EQ(j["gyro_bias"]["track_rest"], true);
  EXPECT_EQ(back.complementary.k_mag_1_s, 0.25);
  // Defaults survive too, and differ from the changed settings.
  EXPECT_EQ(io::to_json(io::from_json<ReplaySettings>(io::to_json(ReplaySettings{}))), io::to_json(ReplaySettings{}));
  EXPECT_NE(io::to_json(ReplaySettings{}), j);
  // A missing key keeps its default.
  const ReplaySettings partial = io::from_json<ReplaySettings>(io::Json::parse(R"({"settle_s": 4})"));
  EXPECT_EQ(partial.settle_s, 4.0);
  EXPECT_EQ(partial.gyro_bias.mode, GyroBiasMode::kDetect);
  EXPECT_TRUE(partial.noise_from_rest);
  EXPECT_FALSE(partial.gyro_bias.track_rest);
  EXPECT_FALSE(partial.gravity_filter.accel_adaptive);
  // Real recordings track the bias at rest; the adaptive R is there to switch on.
  EXPECT_TRUE(replay_defaults(io::find_device_profile("myon-aktos-t")).gyro_bias.track_rest);
  EXPECT_TRUE(replay_defaults(io::find_device_profile("mpu6050-hmc5883l")).gyro_bias.track_rest);
  EXPECT_FALSE(replay_defaults(io::find_device_profile("myon-aktos-t")).gravity_filter.accel_adaptive);
}

TEST(ReplaySettingsJson, ApplyOverrideSetsKeysAndRejectsBadOnes) {
  ReplaySettings s;
  s = io::apply_override(s, "gyro_bias.mode=value");
  s = io::apply_override(s, "gyro_bias.value_deg_s=[1,2,3]");
  s = io::apply_override(s, "earth_field.magnitude_uT=44");
  s = io::apply_override(s, "filter.field_aid.enabled=true");
  s = io::apply_override(s, "noise_from_rest=false");
  s = io::apply_override(s, "t_to_s=12.5");
  EXPECT_EQ(s.gyro_bias.mode, GyroBiasMode::kValue);
  EXPECT_EQ(s.gyro_bias.value_deg_s, Vec3(1, 2, 3));
  EXPECT_EQ(s.earth_field.magnitude_uT, 44.0);
  EXPECT_TRUE(s.filter.field_aid.enabled);
  EXPECT_FALSE(s.noise_from_rest);
  EXPECT_EQ(s.t_to_s, 12.5);
  EXPECT_EQ(s.filter.r_uT, ReplaySettings{}.filter.r_uT);  // the rest untouched
  auto message = [&](const std::string& assignment) -> std::string {
    try {
      io::apply_override(s, assignment);
    } catch (const io::SettingsError& e) {
      return e.what();
    }
    ADD_FAILURE() << assignment << " was accepted";
    return "";
  };
  EXPECT_TRUE(contains(message("gyro_bias.mode=sometimes"), "gyro_bias.mode"));
  EXPECT_TRUE(contains(message("gyro_bias.nope=1"), "gyro_bias.nope"));
  EXPECT_TRUE(contains(message("settle_s=-1"), "settle_s"));
  EXPECT_TRUE(contains(message("earth_field.magnitude_uT=\"big\""), "earth_field.magnitude_uT"));
  EXPECT_TRUE(contains(message("settle_s"), "key.path=value"));
}

TEST(ReplaySettingsJson, LoadReplaySettingsNamesTheFile) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("magcone-replay-settings-" + std::to_string(::getpid()))).string();
  std::filesystem::create_directories(dir);
  const std::string good = dir + "/good.json", bad = dir + "/bad.json", range = dir + "/range.json";
  std::ofstream(good) << io::to_json(changed_settings()).dump(2);
  std::ofstream(bad) << "{\"settle_s\": 1,";
  std::ofstream(range) << R"({"gyro_bias": {"detect_window_s": 0}})";
  EXPECT_EQ(io::to_json(io::load_replay_settings(good)), io::to_json(changed_settings()));
  for (const std::string& p : {bad, range, dir + "/missing.json"}) {
    try {
      io::load_replay_settings(p);
      ADD_FAILURE() << p << " loaded";
    } catch (const io::SettingsError& e) {
      EXPECT_TRUE(contains(e.what(), p)) << e.what();
      if (p == range) {
        EXPECT_TRUE(contains(e.what(), "gyro_bias.detect_window_s")) << e.what();
      }
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace magcone

namespace magcone {
namespace {

// ---------------------------------------------------------------------------------------
// Device profiles and the calibration claim (issue 19).

// A calibrated device's readings, or the same with a hard iron of 40 uT it did not claim:
// 8 s at rest, then a tumble. The site's field is the simulation's.
Scenario claim_scenario(bool hard_iron) {
  Scenario sc = rest_then_tumble(8.0, 30.0);
  sc.magnetometer.hard_iron_uT = hard_iron ? Vec3(20.0, -30.0, 16.0) : Vec3(0.3, -0.2, 0.4);
  return sc;
}

ReplaySettings calibrated_device(const Scenario& sc, bool field_known) {
  DeviceProfile d;
  d.name = "test-calibrated";
  d.calibration.hard_iron_calibrated = true;
  d.calibration.hard_iron_residual_uT = 1.0;
  ReplaySettings s = replay_defaults(d);
  s.earth_field = sc.earth_field;
  s.earth_field_known = field_known;
  s.gravity_filter = sc.gravity_filter;
  return s;
}

TEST(CalibrationClaim, AKnownFieldConfirmsATrueClaimAndReleasesAFalseOneAtTheFirstReading) {
  const SimRun ok = simulate(claim_scenario(false)), wrong = simulate(claim_scenario(true));
  Replay a(ok.rec, calibrated_device(claim_scenario(false), true));
  a.run();
  EXPECT_EQ(a.estimator().claim().state, ClaimState::kConfirmed) << a.estimator().claim().reason;
  EXPECT_LT(a.estimator().claim().at_s, 0.1);
  Replay b(wrong.rec, calibrated_device(claim_scenario(true), true));
  b.run();
  const ReplaySummary s = b.summary();
  EXPECT_EQ(s.calibration_claim.state, ClaimState::kReleased);
  EXPECT_LT(s.calibration_claim.at_s, 0.1);
  EXPECT_TRUE(contains(s.calibration_claim.reason, "known field")) << s.calibration_claim.reason;
  // Released, the hard iron is learnt from the tumble as a device nothing is claimed of.
  EXPECT_LT((s.hard_iron_est_uT - Vec3(20.0, -30.0, 16.0)).norm(), 0.5);
  EXPECT_LE(s.trusted_outside_3sigma_share, 0.02);
}

TEST(CalibrationClaim, WithoutAFieldTheFirstTurnsReleaseAFalseClaimAndConfirmATrueOne) {
  const SimRun fine = simulate(claim_scenario(false));
  Replay ok(fine.rec, calibrated_device(claim_scenario(false), false));
  ok.run();
  EXPECT_EQ(ok.estimator().claim().state, ClaimState::kConfirmed);
  EXPECT_GT(ok.estimator().claim().at_s, 8.0);  // at rest nothing tells; the turns do
  const SimRun wrong = simulate(claim_scenario(true));
  Replay r(wrong.rec, calibrated_device(claim_scenario(true), false));
  r.run();
  const ReplaySummary s = r.summary();
  ASSERT_EQ(s.calibration_claim.state, ClaimState::kReleased) << s.calibration_claim.reason;
  // Within seconds of the first turn (8 s): the gate's change_after_s and the claim test.
  EXPECT_GT(s.calibration_claim.at_s, 8.0);
  EXPECT_LT(s.calibration_claim.at_s, 14.0);
  EXPECT_TRUE(contains(s.calibration_claim.reason, "first turns")) << s.calibration_claim.reason;
  EXPECT_LT((s.hard_iron_est_uT - Vec3(20.0, -30.0, 16.0)).norm(), 0.5);
}

TEST(CalibrationClaim, AHardIronThatChangesAtRestAfterAConfirmedClaimIsAChangeNotARelease) {
  // The claim held through the first turns; a magnet attached later is a change of the hard
  // iron, learnt as one (the gate), and the claim stays confirmed.
  Scenario sc = claim_scenario(false);
  sc.duration_s = 60.0;
  sc.motion.segments.back().duration_s = 52.0;
  sc.magnetometer.hard_iron_step_at_s = 40.0;
  sc.magnetometer.hard_iron_step_uT = Vec3(0.0, 0.0, 20.0);
  const SimRun run = simulate(sc);
  Replay r(run.rec, calibrated_device(sc, false));
  r.run();
  const ReplaySummary s = r.summary();
  EXPECT_EQ(s.calibration_claim.state, ClaimState::kConfirmed);
  EXPECT_GE(s.hard_iron_changes, 1u);
  EXPECT_LT((s.hard_iron_est_uT - Vec3(0.3, -0.2, 20.4)).norm(), 1.0);
}

TEST(HonestStart, UntilTheSplitIsResolvedTheFusedHeadingIsTheUncompensatedReadingCarriedByTheGyro) {
  // An uncalibrated device at rest: the first reading's split puts nearly all of it into dT
  // (the bounded prior), so the reading minus dT is a residual of a few uT. The fused heading
  // must not come from it: it is the raw reading's, gyro-carried, and says so.
  Scenario sc = claim_scenario(true);
  const SimRun run = simulate(sc);
  ReplaySettings s = replay_defaults();
  s.earth_field = sc.earth_field;
  s.gravity_filter = sc.gravity_filter;
  Replay r(run.rec, s);
  double worst_gap_deg = 0.0, gap_to_compensated_deg = 0.0;
  int at_rest = 0;
  bool saw_rest = false;
  while (r.step()) {
    if (r.snapshot().t_s > 7.5) break;
    if (!r.snapshot().has_truth || r.snapshot().t_s < 1.0) continue;
    saw_rest = true;
    EXPECT_EQ(r.estimator().heading_source(), HeadingSource::kUncompensated) << r.snapshot().t_s;
    const double fused = r.estimator().attitude().heading_fused_rad;
    worst_gap_deg = std::max(worst_gap_deg, std::abs(deg(wrap_pi(fused - r.snapshot().heading_raw_rad))));
    const Vec3 compensated = r.snapshot().mag_body_uT - r.snapshot().hard_iron_body_est_uT;
    gap_to_compensated_deg += std::abs(
        deg(wrap_pi(fused - magnetic_heading(compensated, r.estimator().attitude().tilt) - r.estimator().declination_rad())));
    ++at_rest;
  }
  ASSERT_TRUE(saw_rest);
  // The raw reading's heading (low-passed: within its noise), never that of m - dT.
  EXPECT_LT(worst_gap_deg, 3.0) << "the fused heading at rest is the uncompensated reading's";
  EXPECT_GT(gap_to_compensated_deg / at_rest, 20.0) << "the reading minus an unresolved dT is another heading";
  r.run();
  const ReplaySummary sum = r.summary();
  ASSERT_GE(sum.heading_sources.size(), 2u);
  EXPECT_EQ(sum.heading_sources.front().source, HeadingSource::kUncompensated);
  EXPECT_GT(sum.heading_sources[1].t_s, 8.0);  // the filter's only once the tumble split T and dT
  EXPECT_EQ(sum.heading_sources[1].source, HeadingSource::kFilter);
  EXPECT_LE(sum.trusted_outside_3sigma_share, 0.02);
}

TEST(DeviceProfile, TheProfileSetsTheSensorModelAndNoLogic) {
  const DeviceProfile unknown, mpu = io::find_device_profile("mpu6050-hmc5883l"),
                                myon = io::find_device_profile("myon-aktos-t");
  const ReplaySettings u = replay_defaults(unknown), m = replay_defaults(mpu), b = replay_defaults(myon);
  EXPECT_EQ(m.filter.gyro_model.scale_factor, mpu.gyro.scale_factor);
  EXPECT_EQ(m.filter.gyro_model.bias_deg_s, mpu.gyro.bias_stability_deg_s);
  EXPECT_EQ(m.gyro_bias.unremoved_sigma_deg_s, mpu.gyro.turn_on_bias_deg_s);
  EXPECT_EQ(m.filter.soft_iron_sigma, mpu.magnetometer.soft_iron);
  EXPECT_EQ(b.filter.hard_iron_prior_uT, 1.0);
  EXPECT_EQ(u.filter.hard_iron_prior_uT, 0.0);
  // Every threshold of the filter's own logic is the same whatever the device.
  for (const ReplaySettings* s : {&m, &b}) {
    EXPECT_EQ(s->filter.heading_fallback_sigma_deg, u.filter.heading_fallback_sigma_deg);
    EXPECT_EQ(s->observability.min_spread_deg, u.observability.min_spread_deg);
    EXPECT_EQ(s->observability.resolution_uT, u.observability.resolution_uT);
    EXPECT_EQ(s->observability.window_s, u.observability.window_s);
    EXPECT_EQ(s->filter.unresolved_change_to_field, u.filter.unresolved_change_to_field);
    EXPECT_EQ(s->filter.gate.nis_gate, u.filter.gate.nis_gate);
    EXPECT_EQ(s->filter.claim_test_sigmas, u.filter.claim_test_sigmas);
    EXPECT_EQ(s->filter.field_variation_uT, u.filter.field_variation_uT);
  }
}

TEST(DeviceProfile, TheBuiltInProfilesParseRoundTripAndUnknownIsTheDefault) {
  const std::vector<DeviceProfile> all = io::builtin_devices();
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all.front().name, "unknown");
  const io::Json unknown = io::device_profile_to_json(all.front()), defaults = io::device_profile_to_json(DeviceProfile{});
  for (const char* part : {"gyro", "magnetometer", "calibration"})
    EXPECT_EQ(unknown[part], defaults[part]) << "assets/devices/unknown.json states DeviceProfile's defaults: " << part;
  for (const DeviceProfile& d : all) {
    EXPECT_FALSE(d.summary.empty()) << d.name;
    EXPECT_FALSE(d.source.empty()) << d.name;
    const DeviceProfile back = io::parse_device_profile(io::device_profile_to_json(d).dump(), d.name);
    EXPECT_EQ(io::device_profile_to_json(back), io::device_profile_to_json(d)) << d.name;
  }
  EXPECT_THROW(io::parse_device_profile(R"({"gyro": {"noise_deg_s": -1}})", "neg"), io::SettingsError);
  EXPECT_THROW(io::parse_device_profile(R"({"gyro": {"wobble": 1}})", "key"), io::SettingsError);
  EXPECT_THROW(io::parse_device_profile(R"({"calibration": {"hard_iron_residual_uT": 2}})", "uncal"), io::SettingsError);
  EXPECT_THROW(io::parse_device_profile("{", "broken"), io::SettingsError);
  EXPECT_THROW(io::find_device_profile("nope"), io::SettingsError);
}

}  // namespace
}  // namespace magcone
