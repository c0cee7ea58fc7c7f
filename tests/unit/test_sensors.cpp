// Sensor models: ideal gyro + exact propagation, mean rate, mag/accel models, rates, seeds, noise, bias walk.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "magcone/mag_filter.hpp"
#include "magcone/motion.hpp"
#include "magcone/rng.hpp"
#include "magcone/sensors.hpp"

namespace magcone {
namespace {

GyroSettings ideal_gyro() {
  GyroSettings g;
  g.rate_hz = 100.0;
  g.bias_deg_s = Vec3::Zero();
  g.noise_deg_s = 0.0;
  g.bias_walk_deg_s_sqrt_s = 0.0;
  g.scale_factor_error = Vec3::Zero();
  g.range_deg_s = 1e5;
  return g;
}

AccelerometerSettings ideal_accel() {
  AccelerometerSettings a;
  a.noise_m_s2 = 0.0;
  a.bias_m_s2 = Vec3::Zero();
  return a;
}

MagnetometerSettings ideal_mag() {
  MagnetometerSettings m;
  m.noise_uT = 0.0;
  return m;
}

Vec3 field_nav_uT() { return field_nav_from_angles(50.0, rad(66.0), rad(3.0)); }

MotionSettings tumble_motion(double rate_deg_s, double rate2_deg_s) {
  MotionSettings s;
  s.initial_euler_deg = Vec3(30.0, 10.0, -5.0);
  MotionSegment seg;
  seg.type = SegmentType::kTumble;
  seg.duration_s = 1e3;
  seg.axis_body = Vec3(0.2, 1.0, 0.3);
  seg.rate_deg_s = rate_deg_s;
  seg.axis2_body = Vec3(1.0, -0.4, 0.6);
  seg.rate2_deg_s = rate2_deg_s;
  s.segments = {seg};
  return s;
}

// Propagates T_body with the ideal gyro over `steps` and returns the largest relative error
// against the truth C^T T_nav. With use_true_rate the instantaneous true rate replaces the
// gyro at the step start (to show the mean rate is what makes the propagation exact).
double max_propagation_error(const MotionSettings& motion, int steps, bool use_true_rate) {
  const MotionProfile m(motion);
  const Vec3 T_nav = field_nav_uT();
  SensorSimulator sensors(ideal_gyro(), ideal_accel(), ideal_mag(), T_nav);
  Rng rng(301);
  const double dt_s = 0.01;
  Mat3 C_prev = m.at(0.0).C_nav_body;
  Vec3 T_body_uT = C_prev.transpose() * T_nav;
  double worst = 0.0;
  for (int k = 1; k <= steps; ++k) {
    const double t_s = k * dt_s;
    const MotionState truth = m.at(t_s);
    const SensorSample s = sensors.sample(t_s, dt_s, C_prev, truth.C_nav_body, rng);
    const Vec3 w = use_true_rate ? m.at(t_s - dt_s).rate_body_rad_s : s.gyro_body_rad_s;
    T_body_uT = body_vector_transition(w, dt_s, Propagation::kExact) * T_body_uT;
    const Vec3 T_true_uT = truth.C_nav_body.transpose() * T_nav;
    worst = std::max(worst, (T_body_uT - T_true_uT).norm() / T_true_uT.norm());
    C_prev = truth.C_nav_body;
  }
  return worst;
}

TEST(Sensors, IdealGyroAndExactPropagationReproduceTruth) {
  // Per-step angles 0.011 rad (series branch of Rodrigues) and 0.07 rad (sin/cos branch).
  EXPECT_LT(max_propagation_error(tumble_motion(60.0, -35.0), 1000, false), 1e-9);
  EXPECT_LT(max_propagation_error(tumble_motion(400.0, 150.0), 1000, false), 1e-9);
  // The instantaneous rate at the step start is not the mean rate of a tumble: visibly worse.
  EXPECT_GT(max_propagation_error(tumble_motion(400.0, 150.0), 1000, true), 1e-6);
}

TEST(Sensors, MeanBodyRate) {
  const Mat3 C0 = C_nav_body_from_euler({0.3, -0.2, 0.8});
  const Vec3 w_body_rad_s = Vec3(0.4, -1.1, 2.0);
  const double dt_s = 0.01;
  for (double t : {0.0, 0.37, 2.5}) {
    const Mat3 C_prev = C0 * rotation_from_rotvec(w_body_rad_s * t);
    const Mat3 C_now = C0 * rotation_from_rotvec(w_body_rad_s * (t + dt_s));
    EXPECT_LT((mean_body_rate(C_prev, C_now, dt_s) - w_body_rad_s).norm(), 1e-11);
    // It inverts C_now = C_prev exp([w x] dt).
    EXPECT_LT((C_prev * rotation_from_rotvec(mean_body_rate(C_prev, C_now, dt_s) * dt_s) - C_now).cwiseAbs().maxCoeff(), 1e-14);
  }
  EXPECT_EQ(mean_body_rate(C0, C0 * rotation_from_rotvec(Vec3(0.1, 0, 0)), 0.0).norm(), 0.0);
}

TEST(Sensors, NoiseFreeMagnetometerIsSoftIronTimesFieldPlusHardIron) {
  MagnetometerSettings mag = ideal_mag();
  mag.hard_iron_uT = Vec3(15.0, -10.0, 25.0);
  mag.soft_iron << 1.05, 0.02, -0.01, 0.02, 0.97, 0.03, -0.01, 0.03, 1.01;
  const Vec3 T_nav = field_nav_uT();
  SensorSimulator sensors(ideal_gyro(), ideal_accel(), mag, T_nav);
  Rng rng(302);
  const Mat3 C = C_nav_body_from_euler({1.2, -0.4, 2.1});
  const SensorSample s = sensors.sample(0.0, 0.0, C, C, rng);
  ASSERT_TRUE(s.has_mag);
  const Vec3 expected_uT = mag.soft_iron * (C.transpose() * T_nav) + mag.hard_iron_uT;
  EXPECT_LT((s.mag_body_uT - expected_uT).norm(), 1e-13);
}

TEST(Sensors, AccelerometerReadsSpecificForce) {
  SensorSimulator sensors(ideal_gyro(), ideal_accel(), ideal_mag(), field_nav_uT());
  Rng rng(303);
  const Mat3 level = C_nav_body_from_euler({0.7, 0.0, 0.0});  // yaw does not matter
  const SensorSample s = sensors.sample(0.0, 0.0, level, level, rng);
  ASSERT_TRUE(s.has_accel);
  EXPECT_LT((s.accel_body_m_s2 - Vec3(0.0, 0.0, -kStandardGravity_m_s2)).norm(), 1e-14);
  // Tilted: -G_body = -C^T (0, 0, g); nose up 30 deg sees +g sin 30 along body x.
  SensorSimulator tilted_sensors(ideal_gyro(), ideal_accel(), ideal_mag(), field_nav_uT());
  const Mat3 nose_up = C_nav_body_from_euler({0.0, rad(30.0), 0.0});
  const SensorSample t = tilted_sensors.sample(0.0, 0.0, nose_up, nose_up, rng);
  EXPECT_NEAR(t.accel_body_m_s2.x(), kStandardGravity_m_s2 * 0.5, 1e-13);
  EXPECT_LT((t.accel_body_m_s2 + nose_up.transpose() * Vec3(0.0, 0.0, kStandardGravity_m_s2)).norm(), 1e-14);
}

TEST(Sensors, ReadingsClipAtRange) {
  GyroSettings gyro = ideal_gyro();
  gyro.range_deg_s = 10.0;
  AccelerometerSettings accel = ideal_accel();
  accel.range_m_s2 = 5.0;
  MagnetometerSettings mag = ideal_mag();
  mag.range_uT = 60.0;
  mag.hard_iron_uT = Vec3(100.0, -100.0, 0.0);
  SensorSimulator sensors(gyro, accel, mag, field_nav_uT());
  Rng rng(304);
  const Mat3 C_prev = Mat3::Identity();
  const Mat3 C_now = rotation_from_rotvec(Vec3(rad(30.0) * 0.01, rad(-5.0) * 0.01, 0.0));  // 30 and -5 deg/s
  const SensorSample s = sensors.sample(0.0, 0.01, C_prev, C_now, rng);
  EXPECT_NEAR(s.gyro_body_rad_s.x(), rad(10.0), 1e-15);  // clipped
  EXPECT_NEAR(s.gyro_body_rad_s.y(), rad(-5.0), 1e-9);   // inside the range: untouched
  EXPECT_NEAR(s.accel_body_m_s2.z(), -5.0, 1e-15);
  EXPECT_NEAR(s.mag_body_uT.x(), 60.0, 1e-15);
  EXPECT_NEAR(s.mag_body_uT.y(), -60.0, 1e-15);
  EXPECT_NEAR(s.mag_body_uT.z(), (C_now.transpose() * field_nav_uT()).z(), 1e-12);  // 45.7 uT: inside
}

TEST(Sensors, SlowSensorsDeliverEveryNthGyroSample) {
  GyroSettings gyro = ideal_gyro();
  gyro.rate_hz = 100.0;
  AccelerometerSettings accel = ideal_accel();
  accel.rate_hz = 50.0;
  MagnetometerSettings mag = ideal_mag();
  mag.rate_hz = 20.0;
  SensorSimulator sensors(gyro, accel, mag, field_nav_uT());
  Rng rng(305);
  const Mat3 C = Mat3::Identity();
  int mags = 0, accels = 0;
  for (int k = 0; k < 1000; ++k) {
    const SensorSample s = sensors.sample(k * 0.01, k == 0 ? 0.0 : 0.01, C, C, rng);
    EXPECT_EQ(s.has_mag, k % 5 == 0) << k;
    EXPECT_EQ(s.has_accel, k % 2 == 0) << k;
    mags += s.has_mag;
    accels += s.has_accel;
  }
  EXPECT_EQ(mags, 200);
  EXPECT_EQ(accels, 500);
  // reset() starts the schedule again.
  sensors.reset();
  EXPECT_TRUE(sensors.sample(0.0, 0.0, C, C, rng).has_mag);
  EXPECT_FALSE(sensors.sample(0.01, 0.01, C, C, rng).has_mag);
}

std::vector<SensorSample> noisy_run(std::uint64_t seed) {
  GyroSettings gyro;
  gyro.bias_walk_deg_s_sqrt_s = 0.01;
  SensorSimulator sensors(gyro, AccelerometerSettings{}, MagnetometerSettings{}, field_nav_uT());
  const MotionProfile m(tumble_motion(60.0, -35.0));
  Rng rng(seed);
  std::vector<SensorSample> out;
  Mat3 C_prev = m.at(0.0).C_nav_body;
  for (int k = 0; k < 50; ++k) {
    const Mat3 C_now = m.at(k * 0.01).C_nav_body;
    out.push_back(sensors.sample(k * 0.01, k == 0 ? 0.0 : 0.01, C_prev, C_now, rng));
    C_prev = C_now;
  }
  return out;
}

TEST(Sensors, SameSeedSameSamplesDifferentSeedDiffers) {
  const auto a = noisy_run(42), b = noisy_run(42), c = noisy_run(43);
  ASSERT_EQ(a.size(), b.size());
  double diff_same = 0.0, diff_other = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    diff_same += (a[k].gyro_body_rad_s - b[k].gyro_body_rad_s).norm() + (a[k].mag_body_uT - b[k].mag_body_uT).norm() +
                 (a[k].accel_body_m_s2 - b[k].accel_body_m_s2).norm();
    diff_other += (a[k].mag_body_uT - c[k].mag_body_uT).norm();
  }
  EXPECT_EQ(diff_same, 0.0);
  EXPECT_GT(diff_other, 1.0);  // 50 samples of 0.3 uT noise per axis
}

TEST(Sensors, MeasuredNoiseStdMatchesSettings) {
  GyroSettings gyro = ideal_gyro();
  gyro.noise_deg_s = 0.05;
  AccelerometerSettings accel = ideal_accel();
  accel.noise_m_s2 = 0.02;
  MagnetometerSettings mag = ideal_mag();
  mag.noise_uT = 0.3;
  const Vec3 T_nav = field_nav_uT();
  SensorSimulator sensors(gyro, accel, mag, T_nav);
  Rng rng(306);
  const Mat3 C = C_nav_body_from_euler({0.5, 0.2, -0.3});
  const Vec3 mag_true_uT = mag.soft_iron * (C.transpose() * T_nav) + mag.hard_iron_uT;
  const Vec3 accel_true = -C.transpose() * Vec3(0.0, 0.0, kStandardGravity_m_s2);
  const int n = 20000;
  Vec3 sq_mag = Vec3::Zero(), sq_gyro = Vec3::Zero(), sq_accel = Vec3::Zero();
  for (int k = 1; k <= n; ++k) {
    const SensorSample s = sensors.sample(k * 0.01, 0.01, C, C, rng);
    sq_mag += (s.mag_body_uT - mag_true_uT).cwiseAbs2();
    sq_gyro += s.gyro_body_rad_s.cwiseAbs2();
    sq_accel += (s.accel_body_m_s2 - accel_true).cwiseAbs2();
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::sqrt(sq_mag[i] / n), 0.3, 0.05 * 0.3) << i;
    EXPECT_NEAR(std::sqrt(sq_gyro[i] / n), rad(0.05), 0.05 * rad(0.05)) << i;
    EXPECT_NEAR(std::sqrt(sq_accel[i] / n), 0.02, 0.05 * 0.02) << i;
  }
}

TEST(Sensors, GyroBiasRandomWalkGrowsLikeSqrtTime) {
  GyroSettings gyro = ideal_gyro();
  gyro.bias_deg_s = Vec3(0.2, -0.1, 0.3);
  gyro.bias_walk_deg_s_sqrt_s = 0.5;
  SensorSimulator sensors(gyro, ideal_accel(), ideal_mag(), field_nav_uT());
  EXPECT_LT((sensors.gyro_bias_rad_s() - gyro.bias_deg_s * kRadPerDeg).norm(), 1e-15);
  Rng rng(307);
  const double dt_s = 0.01;
  const int n = 40000;  // 400 s
  std::vector<Vec3> bias{sensors.gyro_bias_rad_s()};
  for (int k = 1; k <= n; ++k) {
    sensors.sample(k * dt_s, dt_s, Mat3::Identity(), Mat3::Identity(), rng);
    bias.push_back(sensors.gyro_bias_rad_s());
  }
  // Increments over non-overlapping windows of length tau have std sigma * sqrt(tau).
  auto increment_std = [&](int lag) {
    double sq = 0.0;
    int count = 0;
    for (int k = 0; k + lag <= n; k += lag) {
      sq += (bias[k + lag] - bias[k]).squaredNorm();
      count += 3;
    }
    return std::sqrt(sq / count);
  };
  const double sigma = rad(0.5);
  EXPECT_NEAR(increment_std(100) / (sigma * std::sqrt(1.0)), 1.0, 0.15);
  EXPECT_NEAR(increment_std(400) / (sigma * std::sqrt(4.0)), 1.0, 0.2);
  EXPECT_NEAR(increment_std(400) / increment_std(25), std::sqrt(16.0), 0.2 * 4.0);
  // The gyro at rest reads the bias itself (no white noise here).
  const SensorSample s = sensors.sample((n + 1) * dt_s, dt_s, Mat3::Identity(), Mat3::Identity(), rng);
  EXPECT_LT((s.gyro_body_rad_s - sensors.gyro_bias_rad_s()).norm(), 1e-15);
  // reset() restores the constant bias.
  sensors.reset();
  EXPECT_LT((sensors.gyro_bias_rad_s() - gyro.bias_deg_s * kRadPerDeg).norm(), 1e-15);
}

TEST(Sensors, GyroScaleFactorError) {
  GyroSettings gyro = ideal_gyro();
  gyro.scale_factor_error = Vec3(0.01, -0.02, 0.0);
  SensorSimulator sensors(gyro, ideal_accel(), ideal_mag(), field_nav_uT());
  Rng rng(308);
  const Vec3 w = Vec3(0.5, 0.5, 0.5);
  const SensorSample s = sensors.sample(0.01, 0.01, Mat3::Identity(), rotation_from_rotvec(w * 0.01), rng);
  EXPECT_LT((s.gyro_body_rad_s - Vec3(0.505, 0.49, 0.5)).norm(), 1e-12);
}

}  // namespace
}  // namespace magcone
