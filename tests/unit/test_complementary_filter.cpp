// The invariant complementary filter (complementary_filter.hpp) on the simulator: it finds
// the attitude when the magnetometer is clean, is biased in heading (and only in heading)
// by hard iron, converges at the rate its gains say, whatever the sensor rates; plus its
// TRIAD start on asynchronous readings, the accelerometer gate, the bias integrator and the
// settings' JSON round trip.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "magcone/complementary_filter.hpp"
#include "magcone/io/json_settings.hpp"
#include "magcone/metrics.hpp"
#include "magcone/simulation.hpp"

namespace magcone {
namespace {

const Vec3 kHardIron(15.0, -10.0, 25.0);
constexpr double kDeclinationDeg = 8.0;

Scenario scenario(SegmentType type, const Vec3& hard_iron, double duration_s) {
  Scenario sc;
  sc.name = "complementary";
  sc.duration_s = duration_s;
  sc.seed = 21;
  sc.earth_field.declination_deg = kDeclinationDeg;
  sc.magnetometer.hard_iron_uT = hard_iron;
  MotionSegment seg;
  seg.type = type;
  seg.duration_s = duration_s;  // tumble: 30 deg/s about x carried round z at 20 deg/s
  sc.motion.segments = {seg};
  return sc;
}

struct CfRun {
  std::vector<double> t_s, heading_err_deg, tilt_err_deg;
  std::vector<Vec3> gravity_est;  // C^T e_z, the estimated down direction in body axes
  double heading_final_rms_deg = 0.0, tilt_final_rms_deg = 0.0;
  double heading_final_mean_deg = 0.0;
  double heading_raw_final_mean_deg = 0.0;  // the paper's uncompensated heading of the same readings
  double kalman_heading_final_rms_deg = 0.0;
  Vec3 bias_est_rad_s = Vec3::Zero();
  // First time after which |heading error| (or tilt error) stays below the threshold.
  double settle_s(double threshold_deg, bool tilt = false) const {
    const auto& e = tilt ? tilt_err_deg : heading_err_deg;
    for (std::size_t i = e.size(); i-- > 0;)
      if (std::abs(e[i]) >= threshold_deg) return i + 1 < t_s.size() ? t_s[i + 1] : 1e9;
    return 0.0;
  }
};

// Runs the filter on the scenario's sensors; `start` (relative to the true initial
// attitude, C0 = start_nav * C_true(0) * start_body) replaces TRIAD when given.
CfRun run_cf(const Scenario& sc, const ComplementaryFilterSettings& settings, bool start_off = false,
        const Mat3& start_nav = Mat3::Identity(), const Mat3& start_body = Mat3::Identity(), double final_window_s = 10.0) {
  Simulation sim(sc);
  ComplementaryFilter cf(settings, rad(sc.earth_field.declination_deg));
  CfRun r;
  RunningRms heading_rms, tilt_rms;
  RunningMean heading_mean, heading_raw_mean;
  bool first = true;
  while (sim.step()) {
    const Snapshot& s = sim.snapshot();
    if (first && start_off) cf.reset(start_nav * s.C_nav_body_true * start_body);
    first = false;
    cf.step(s.sensors);
    const Mat3 C = cf.C_nav_body();
    const double he = deg(twist_about_nav_down(C * s.C_nav_body_true.transpose()));
    EXPECT_NEAR(he, deg(heading_error(cf.euler(), s.C_nav_body_true)), 1e-9);
    const double te = deg(angle_between(C.transpose() * Vec3::UnitZ(), s.C_nav_body_true.transpose() * Vec3::UnitZ()));
    r.t_s.push_back(s.t_s);
    r.heading_err_deg.push_back(he);
    r.tilt_err_deg.push_back(te);
    r.gravity_est.push_back(C.transpose() * Vec3::UnitZ());
    if (s.t_s >= sc.duration_s - final_window_s - 1e-9) {
      heading_rms.add(he);
      tilt_rms.add(te);
      heading_mean.add(he);
      heading_raw_mean.add(deg(s.errors.heading_raw_rad));
    }
  }
  r.heading_final_rms_deg = heading_rms.rms();
  r.tilt_final_rms_deg = tilt_rms.rms();
  r.heading_final_mean_deg = heading_mean.mean();
  r.heading_raw_final_mean_deg = heading_raw_mean.mean();
  r.kalman_heading_final_rms_deg = sim.summary().heading_err_final_rms_deg;
  r.bias_est_rad_s = cf.gyro_bias_rad_s();
  return r;
}

Mat3 Rz(double a_deg) { return Eigen::AngleAxisd(rad(a_deg), Vec3::UnitZ()).toRotationMatrix(); }
Mat3 Rx(double a_deg) { return Eigen::AngleAxisd(rad(a_deg), Vec3::UnitX()).toRotationMatrix(); }

// ---------------------------------------------------------------------------------------
TEST(ComplementaryFilter, StaticWithoutHardIronConvergesToTheTruth) {
  // Start 40 deg off in heading and 10 deg in tilt: after 30 s only the noise is left
  // (0.3 uT on a 20 uT horizontal field, low-passed at k_mag = 0.5 1/s: about 0.05 deg).
  const CfRun r = run_cf(scenario(SegmentType::kStatic, Vec3::Zero(), 30.0), {}, true, Rz(40.0), Rx(10.0));
  EXPECT_GT(std::abs(r.heading_err_deg.front()), 35.0);
  EXPECT_GT(r.tilt_err_deg.front(), 5.0);
  EXPECT_LT(r.heading_final_rms_deg, 0.1);
  EXPECT_LT(r.tilt_final_rms_deg, 0.05);
  EXPECT_LT(r.settle_s(1.0), 10.0);
}

TEST(ComplementaryFilter, TumbleWithoutHardIronConvergesToTheTruth) {
  const CfRun r = run_cf(scenario(SegmentType::kTumble, Vec3::Zero(), 30.0), {}, true, Rz(-35.0), Rx(15.0));
  EXPECT_LT(r.heading_final_rms_deg, 0.1);
  EXPECT_LT(r.tilt_final_rms_deg, 0.05);
  EXPECT_LT(r.settle_s(1.0), 10.0);
}

TEST(ComplementaryFilter, TriadStartIsRightAtOnce) {
  const CfRun r = run_cf(scenario(SegmentType::kTumble, Vec3::Zero(), 5.0), {});
  // One reading's noise: 0.3 uT across a 20 uT horizontal field is about 1 deg.
  EXPECT_LT(std::abs(r.heading_err_deg.front()), 2.0);
  EXPECT_LT(r.tilt_err_deg.front(), 0.5);
  EXPECT_LT(*std::max_element(r.tilt_err_deg.begin(), r.tilt_err_deg.end()), 0.5);
}

TEST(ComplementaryFilter, HardIronBiasesTheHeadingOnly) {
  // At rest the filter settles on the uncompensated tilt-compensated heading: several
  // degrees off, exactly what the raw formula gives, while the tilt stays right.
  // (Heading 50 deg: at the default 30 deg this hard iron happens to lie along the field's
  // horizontal part, and the error vanishes.)
  Scenario at_rest = scenario(SegmentType::kStatic, kHardIron, 30.0);
  at_rest.motion.initial_euler_deg = Vec3(50.0, 10.0, -5.0);
  const CfRun rest = run_cf(at_rest, {});
  EXPECT_GT(std::abs(rest.heading_final_mean_deg), 5.0);
  EXPECT_NEAR(rest.heading_final_mean_deg, rest.heading_raw_final_mean_deg, 0.1);
  EXPECT_LT(rest.tilt_final_rms_deg, 0.05);

  // Tumbling, the hard iron turns with the body and the heading error swings by tens of
  // degrees; the paper's filter, which estimates dT, holds it under a degree on the same run.
  const Scenario tumble = scenario(SegmentType::kTumble, kHardIron, 30.0);
  const CfRun biased = run_cf(tumble, {});
  EXPECT_GT(biased.heading_final_rms_deg, 10.0);
  EXPECT_LT(biased.tilt_final_rms_deg, 0.05);
  EXPECT_LT(biased.kalman_heading_final_rms_deg, 1.0);

  // The magnetometer correction is about nav down only, so the tilt does not depend on
  // the reading at all: with and without hard iron (same seed, same gyro and accelerometer
  // noise) the estimated down directions agree to round-off at every step.
  const CfRun clean = run_cf(scenario(SegmentType::kTumble, Vec3::Zero(), 30.0), {});
  ASSERT_EQ(clean.gravity_est.size(), biased.gravity_est.size());
  double max_diff = 0.0;
  for (std::size_t i = 0; i < clean.gravity_est.size(); ++i)
    max_diff = std::max(max_diff, (clean.gravity_est[i] - biased.gravity_est[i]).norm());
  EXPECT_LT(max_diff, 1e-12);
  EXPECT_LT(clean.heading_final_rms_deg, 0.1);
}

TEST(ComplementaryFilter, GainsSetTheConvergenceSpeed) {
  // A pure 30 deg heading error decays as exp(-k_mag t): below 1 deg after ln(30) / k_mag.
  const Scenario sc = scenario(SegmentType::kStatic, Vec3::Zero(), 20.0);
  for (double k : {0.5, 2.0}) {
    ComplementaryFilterSettings s;
    s.k_mag_1_s = k;
    const CfRun r = run_cf(sc, s, true, Rz(30.0));
    EXPECT_NEAR(r.settle_s(1.0), std::log(30.0) / k, 0.05 * std::log(30.0) / k) << "k_mag " << k;
  }
  // A pure 10 deg tilt error decays as exp(-k_acc t): below 0.5 deg after ln(20) / k_acc.
  for (double k : {0.5, 2.0}) {
    ComplementaryFilterSettings s;
    s.k_acc_1_s = k;
    const CfRun r = run_cf(sc, s, true, Mat3::Identity(), Rx(10.0));
    EXPECT_NEAR(r.settle_s(0.5, true), std::log(20.0) / k, 0.05 * std::log(20.0) / k) << "k_acc " << k;
  }
}

TEST(ComplementaryFilter, SlowerSensorsKeepTheTimeConstant) {
  // Gains are per second: a 10 Hz magnetometer and a 25 Hz accelerometer converge in the
  // same time as 100 Hz ones.
  Scenario sc = scenario(SegmentType::kTumble, Vec3::Zero(), 20.0);
  const CfRun fast = run_cf(sc, {}, true, Rz(30.0), Rx(10.0));
  sc.magnetometer.rate_hz = 10.0;
  sc.accelerometer.rate_hz = 25.0;
  const CfRun slow = run_cf(sc, {}, true, Rz(30.0), Rx(10.0));
  EXPECT_NEAR(slow.settle_s(1.0), fast.settle_s(1.0), 0.1 * fast.settle_s(1.0));
  EXPECT_NEAR(slow.settle_s(0.5, true), fast.settle_s(0.5, true), 0.1 * fast.settle_s(0.5, true));
  EXPECT_LT(slow.heading_final_rms_deg, 0.3);
}

TEST(ComplementaryFilter, IntegralTermLearnsTheGyroBias) {
  Scenario sc = scenario(SegmentType::kStatic, Vec3::Zero(), 60.0);
  sc.gyro.bias_deg_s = Vec3(0.3, -0.2, 0.5);
  // Proportional only: a bias b leaves a standing error of about b / k (here 0.5 / 0.5 deg).
  const CfRun plain = run_cf(sc, {});
  EXPECT_GT(plain.heading_final_rms_deg, 0.5);
  EXPECT_EQ(plain.bias_est_rad_s, Vec3::Zero());
  ComplementaryFilterSettings s;
  s.k_bias_1_s = 0.1;
  const CfRun integral = run_cf(sc, s);
  EXPECT_LT(integral.heading_final_rms_deg, 0.15);
  EXPECT_LT(integral.tilt_final_rms_deg, 0.05);
  EXPECT_LT((integral.bias_est_rad_s - rad(1.0) * sc.gyro.bias_deg_s).cwiseAbs().maxCoeff(), rad(0.02));
}

// ---------------------------------------------------------------------------------------
// Hand-made, noise-free samples of a constant rotation.
struct Truth {
  Mat3 C0 = C_nav_body_from_euler({rad(50.0), rad(-20.0), rad(30.0)});
  Vec3 w = Vec3(0.4, -0.3, 0.6);  // rad/s, body
  Vec3 field_nav = field_nav_from_angles(50.0, rad(66.0), rad(kDeclinationDeg));
  Mat3 C(double t) const { return C0 * rotation_from_rotvec(w * t); }
  SensorSample sample(int k, double dt, bool accel, bool mag) const {
    SensorSample s;
    s.t_s = k * dt;
    s.dt_s = k == 0 ? 0.0 : dt;
    s.gyro_body_rad_s = k == 0 ? Vec3::Zero() : w;
    s.has_accel = accel;
    s.accel_body_m_s2 = -C(s.t_s).transpose() * Vec3(0, 0, kStandardGravity_m_s2);
    s.has_mag = mag;
    s.mag_body_uT = C(s.t_s).transpose() * field_nav;
    return s;
  }
};

TEST(ComplementaryFilter, AsynchronousStartCarriesTheFirstReadingWithTheGyro) {
  // The accelerometer speaks at step 0, the magnetometer only at step 50 (half a second and
  // 23 deg of turning later): TRIAD uses the gravity carried forward by the gyro.
  const Truth truth;
  ComplementaryFilter cf(ComplementaryFilterSettings{}, rad(kDeclinationDeg));
  const double dt = 0.01;
  for (int k = 0; k <= 50; ++k) {
    EXPECT_FALSE(cf.initialised());
    cf.step(truth.sample(k, dt, k == 0, k == 50));
  }
  ASSERT_TRUE(cf.initialised());
  EXPECT_LT(rotvec_from_rotation(cf.C_nav_body() * truth.C(0.5).transpose()).norm(), 1e-9);
  // Then the gyro alone keeps it (no noise: the corrections see zero error).
  for (int k = 51; k <= 300; ++k) cf.step(truth.sample(k, dt, k % 4 == 0, k % 10 == 0));
  EXPECT_LT(rotvec_from_rotation(cf.C_nav_body() * truth.C(3.0).transpose()).norm(), 1e-9);
  const EulerZYX e = cf.euler(), t = euler_from_C_nav_body(truth.C(3.0));
  EXPECT_NEAR(e.yaw_rad, t.yaw_rad, 1e-9);  // true heading: the declination is in the reference
  EXPECT_NEAR(e.pitch_rad, t.pitch_rad, 1e-9);
  EXPECT_NEAR(e.roll_rad, t.roll_rad, 1e-9);
}

TEST(ComplementaryFilter, AccelerometerGateSkipsManoeuvres) {
  const Truth truth;
  const Mat3 off = Rx(10.0);
  ComplementaryFilter cf(ComplementaryFilterSettings{}, rad(kDeclinationDeg));
  cf.reset(truth.C0 * off);
  const Vec3 down_true = truth.C0.transpose() * Vec3::UnitZ();
  const double tilt0 = deg(angle_between(cf.gravity_body_m_s2(), down_true));
  ASSERT_GT(tilt0, 5.0);
  SensorSample s = truth.sample(0, 0.01, true, false);
  s.dt_s = 0.1;                  // no rotation, but a 0.1 s interval for the gain
  s.gyro_body_rad_s.setZero();
  s.accel_body_m_s2 *= 1.5;      // 0.5 g of manoeuvre: beyond the 2 m/s^2 gate
  cf.step(s);
  EXPECT_LT((cf.C_nav_body() - truth.C0 * off).norm(), 1e-15);
  s.accel_body_m_s2 /= 1.5;      // back to 1 g: the error shrinks by exp(-k_acc 0.1 s)
  cf.step(s);
  EXPECT_NEAR(deg(angle_between(cf.gravity_body_m_s2(), down_true)), tilt0 * std::exp(-0.1), 1e-9);
}

TEST(ComplementaryFilter, ResetReplaysAndForgets) {
  const Scenario sc = scenario(SegmentType::kTumble, kHardIron, 3.0);
  ComplementaryFilterSettings s;
  s.k_bias_1_s = 0.2;
  ComplementaryFilter cf(s, rad(kDeclinationDeg));
  EXPECT_FALSE(cf.initialised());
  Simulation sim(sc);
  for (int i = 0; i < 200; ++i) {
    sim.step();
    cf.step(sim.snapshot().sensors);
  }
  const Mat3 first = cf.C_nav_body();
  const Vec3 first_bias = cf.gyro_bias_rad_s();
  EXPECT_NE(first_bias, Vec3::Zero());
  cf.reset();
  EXPECT_FALSE(cf.initialised());
  EXPECT_EQ(cf.gyro_bias_rad_s(), Vec3::Zero());
  sim.reset();
  for (int i = 0; i < 200; ++i) {
    sim.step();
    cf.step(sim.snapshot().sensors);
  }
  EXPECT_EQ(cf.C_nav_body(), first);
  EXPECT_EQ(cf.gyro_bias_rad_s(), first_bias);
}

// ---------------------------------------------------------------------------------------
TEST(ComplementaryFilterSettings, JsonRoundTrip) {
  ComplementaryFilterSettings s;
  s.k_acc_1_s = 2.5;
  s.k_mag_1_s = 0.75;
  s.k_bias_1_s = 0.125;
  s.accel_gate_m_s2 = 3.5;
  const io::Json j = io::to_json(s);
  EXPECT_EQ(j.size(), 4u);
  EXPECT_DOUBLE_EQ(j.at("k_mag_1_s").get<double>(), 0.75);
  const auto back = io::from_json<ComplementaryFilterSettings>(j);
  EXPECT_EQ(back.k_acc_1_s, s.k_acc_1_s);
  EXPECT_EQ(back.k_mag_1_s, s.k_mag_1_s);
  EXPECT_EQ(back.k_bias_1_s, s.k_bias_1_s);
  EXPECT_EQ(back.accel_gate_m_s2, s.accel_gate_m_s2);
  EXPECT_EQ(io::to_json(back), j);

  // Missing keys keep the documented defaults.
  const auto defaults = io::from_json<ComplementaryFilterSettings>(io::Json::object());
  EXPECT_EQ(defaults.k_acc_1_s, 1.0);
  EXPECT_EQ(defaults.k_mag_1_s, 0.5);
  EXPECT_EQ(defaults.k_bias_1_s, 0.0);
  EXPECT_EQ(defaults.accel_gate_m_s2, 2.0);
}

TEST(ComplementaryFilterSettings, JsonRejectsBadValuesWithTheKey) {
  try {
    io::from_json<ComplementaryFilterSettings>(io::Json{{"k_acc_1_s", -1.0}}, "baseline.");
    FAIL() << "accepted a negative gain";
  } catch (const io::SettingsError& e) {
    EXPECT_EQ(std::string(e.what()), "baseline.k_acc_1_s: must be in [0, 100] 1/s, got -1");
  }
  EXPECT_THROW(io::from_json<ComplementaryFilterSettings>(io::Json{{"k_mag", 1.0}}), io::SettingsError);
  EXPECT_THROW(io::from_json<ComplementaryFilterSettings>(io::Json{{"k_bias_1_s", "fast"}}), io::SettingsError);
}

}  // namespace
}  // namespace magcone
