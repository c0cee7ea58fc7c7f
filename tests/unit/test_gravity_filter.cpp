// Gravity channel: convergence to the true gravity vector, equality with a dense 3x3 Kalman
// filter for the paper's constant Q, and consistency of the gyro-error model's Q.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "magcone/gravity_filter.hpp"
#include "magcone/mag_filter.hpp"
#include "magcone/motion.hpp"
#include "magcone/rng.hpp"
#include "magcone/sensors.hpp"

namespace magcone {
namespace {

// The full 3x3 filter of the header's model, for reference.
struct DenseGravityKalman {
  double q, r;
  Vec3 G = Vec3::Zero();
  Mat3 P;
  explicit DenseGravityKalman(const GravityFilterSettings& s) : q(s.q_m_s2_sq), r(s.r_m_s2) {
    P = Mat3::Identity() * s.p0_range_m_s2 * s.p0_range_m_s2;
  }
  void predict(const Mat3& A) {
    G = A * G;
    P = A * P * A.transpose() + q * Mat3::Identity();
  }
  void update(const Vec3& accel_body_m_s2) {
    const Mat3 S = P + r * r * Mat3::Identity();
    const Mat3 K = P * S.inverse();
    G = G + K * (-accel_body_m_s2 - G);
    P = (Mat3::Identity() - K) * P;
  }
};

MotionSettings tumble() {
  MotionSettings m;
  m.initial_euler_deg = Vec3(30.0, 10.0, -5.0);
  MotionSegment seg;
  seg.type = SegmentType::kTumble;
  seg.duration_s = 1e3;
  seg.axis_body = Vec3(0.2, 1.0, 0.3);
  seg.rate_deg_s = 60.0;
  seg.axis2_body = Vec3(1.0, -0.4, 0.6);
  seg.rate2_deg_s = -25.0;
  m.segments = {seg};
  return m;
}

struct GravityRun {
  double final_error_m_s2 = 0.0;
  double final_angle_deg = 0.0;
  double worst_rel_G = 0.0, worst_rel_P = 0.0, worst_anisotropy = 0.0;
};

MagFilterSettings constant_model() {
  MagFilterSettings f;
  f.process_model = ProcessModel::kConstant;
  return f;
}

// 20 s of a tumble at 100 Hz, accelerometer at 50 Hz; the filter and the dense reference
// (the constant-Q model) get the same inputs.
GravityRun run(const GyroSettings& gyro, const AccelerometerSettings& accel, const MagFilterSettings& model = constant_model(),
               std::uint64_t seed = 501, double* nees_mean = nullptr) {
  const MotionProfile motion(tumble());
  SensorSimulator sensors(gyro, accel, MagnetometerSettings{}, Vec3(20.0, 0.0, 45.0));
  GravityFilterSettings gs;
  gs.r_m_s2 = std::max(accel.noise_m_s2, 1e-3);
  GravityFilter filter(gs, model);
  DenseGravityKalman ref(gs);
  Rng rng(seed);
  double nees_sum = 0.0;
  int nees_n = 0;
  const double dt_s = 0.01;
  GravityRun out;
  Mat3 C_prev = motion.at(0.0).C_nav_body;
  for (int k = 0; k <= 2000; ++k) {
    const double t_s = k * dt_s;
    const Mat3 C_now = motion.at(t_s).C_nav_body;
    const SensorSample s = sensors.sample(t_s, k == 0 ? 0.0 : dt_s, C_prev, C_now, rng);
    if (s.dt_s > 0.0) {
      const Mat3 A = body_vector_transition(s.gyro_body_rad_s, s.dt_s, Propagation::kExact);
      filter.predict(A, s.gyro_body_rad_s, s.dt_s);
      ref.predict(A);
    }
    if (s.has_accel) {
      filter.update(s.accel_body_m_s2);
      ref.update(s.accel_body_m_s2);
    }
    if (ref.G.norm() > 0.0) out.worst_rel_G = std::max(out.worst_rel_G, (filter.gravity_body_m_s2() - ref.G).norm() / ref.G.norm());
    out.worst_rel_P = std::max(out.worst_rel_P, (filter.P() - ref.P).norm() / ref.P.norm());
    const double p = ref.P.trace() / 3.0;
    out.worst_anisotropy = std::max(out.worst_anisotropy, (ref.P - p * Mat3::Identity()).norm() / p);
    if (t_s >= 5.0) {
      const Vec3 e = filter.gravity_body_m_s2() - C_now.transpose() * Vec3(0.0, 0.0, kStandardGravity_m_s2);
      // |G| = g is held exactly, so the error lies across G: NEES over that plane, 2 dof.
      const Vec3 d = filter.gravity_body_m_s2().normalized();
      Eigen::Matrix<double, 3, 2> B;
      B.col(0) = d.unitOrthogonal();
      B.col(1) = d.cross(B.col(0));
      const Eigen::Vector2d e2 = B.transpose() * e;
      const Eigen::Matrix2d P2 = B.transpose() * filter.P() * B;
      nees_sum += e2.dot(P2.ldlt().solve(e2));
      ++nees_n;
    }
    C_prev = C_now;
  }
  if (nees_mean) *nees_mean = nees_sum / nees_n;
  const Vec3 G_true = C_prev.transpose() * Vec3(0.0, 0.0, kStandardGravity_m_s2);
  out.final_error_m_s2 = (filter.gravity_body_m_s2() - G_true).norm();
  out.final_angle_deg = deg(angle_between(filter.gravity_body_m_s2(), G_true));
  return out;
}

TEST(GravityFilter, ConvergesToTrueGravityNoiseFree) {
  GyroSettings gyro;
  gyro.noise_deg_s = 0.0;
  AccelerometerSettings accel;
  accel.rate_hz = 50.0;
  accel.noise_m_s2 = 0.0;
  const GravityRun r = run(gyro, accel);
  EXPECT_LT(r.final_error_m_s2, 1e-6);
}

TEST(GravityFilter, ConvergesToTrueGravityWithNoise) {
  GyroSettings gyro;  // 0.05 deg/s noise
  AccelerometerSettings accel;
  accel.rate_hz = 50.0;  // 0.02 m/s^2 noise
  for (const MagFilterSettings& model : {constant_model(), MagFilterSettings{}}) {
    const GravityRun r = run(gyro, accel, model);
    EXPECT_LT(r.final_error_m_s2, 0.02);
    EXPECT_LT(r.final_angle_deg, 0.1);
  }
}

TEST(GravityFilter, GyroErrorModelKeepsTheMagnitudeAndIsConsistent) {
  // Gyro with a bias, a walk and scale-factor errors the filter's model states the size of:
  // the mean NEES over 20 seeds across G (2 dof) must sit near 2, where the paper's constant
  // Q, blind to them, is over-confident (measured: 1.6 against 6.3).
  GyroSettings gyro;
  gyro.bias_deg_s = Vec3(0.05, -0.03, 0.04);
  gyro.bias_walk_deg_s_sqrt_s = 0.003;
  gyro.scale_factor_error = Vec3(0.005, -0.004, 0.006);
  AccelerometerSettings accel;
  accel.rate_hz = 50.0;
  MagFilterSettings model;
  model.gyro_model.bias_deg_s = 0.05;
  model.gyro_model.bias_walk_deg_s_sqrt_s = 0.003;
  model.gyro_model.scale_factor = 0.006;
  double derived = 0.0, constant = 0.0;
  for (int k = 0; k < 20; ++k) {
    double n = 0.0;
    run(gyro, accel, model, 900 + k, &n);
    derived += n / 20;
    run(gyro, accel, constant_model(), 900 + k, &n);
    constant += n / 20;
  }
  EXPECT_GT(derived, 1.0);
  EXPECT_LT(derived, 3.0);
  EXPECT_GT(constant, 4.0);
}

TEST(GravityFilter, GyroErrorModelHoldsTheMagnitudeOfGravity) {
  GravityFilter f(GravityFilterSettings{}, MagFilterSettings{});
  f.update(Vec3(0.3, -0.2, -9.0));
  EXPECT_NEAR(f.gravity_body_m_s2().norm(), kStandardGravity_m_s2, 1e-12);
  // Its Q acts across G: a step along G's own axis adds nothing along G.
  f.update(Vec3(0.0, 0.0, -9.8));
  const Mat3 P0 = f.P();
  const Vec3 d = f.gravity_body_m_s2().normalized();
  f.predict(Mat3::Identity(), Vec3(0.3, 0.1, -0.2), 0.01);
  const Mat3 dP = f.P() - P0;
  EXPECT_GT(dP.trace(), 0.0);
  EXPECT_LT(std::abs(d.dot(dP * d)), 1e-2 * dP.trace());  // only the estimate's own uncertainty adds along G
}

TEST(GravityFilter, ConstantModelCovarianceIsIsotropicAndEqualsDenseFilter) {
  GyroSettings gyro;
  AccelerometerSettings accel;
  accel.rate_hz = 50.0;
  const GravityRun r = run(gyro, accel);
  // With P0, Q, R multiples of E and A a rotation, the dense filter's P stays p E ...
  EXPECT_LT(r.worst_anisotropy, 1e-12);
  // ... and the filter reproduces it and its estimate (to the rounding of a 3x3 inverse
  // against P's scale of 10^4 at the start).
  EXPECT_LT(r.worst_rel_P, 1e-8);
  EXPECT_LT(r.worst_rel_G, 1e-10);
}

TEST(GravityFilter, ConstantModelScalarVarianceRecursion) {
  GravityFilterSettings s;
  s.q_m_s2_sq = 1e-4;
  s.r_m_s2 = 0.5;
  s.p0_range_m_s2 = 10.0;
  GravityFilter f(s, constant_model());
  EXPECT_DOUBLE_EQ(f.variance_m2_s4(), 100.0);
  EXPECT_EQ(f.gravity_body_m_s2().norm(), 0.0);
  // Update: k = p / (p + r^2), G = k * G_meas, p = (1 - k) p.
  f.update(Vec3(0.0, 0.0, -9.8));
  const double k = 100.0 / (100.0 + 0.25);
  EXPECT_NEAR(f.variance_m2_s4(), (1.0 - k) * 100.0, 1e-12);
  EXPECT_LT((f.gravity_body_m_s2() - k * Vec3(0.0, 0.0, 9.8)).norm(), 1e-12);
  // Exact rotation: p + q, G rotated.
  const double p1 = f.variance_m2_s4();
  const Mat3 A = body_vector_transition(Vec3(0.5, -0.2, 0.1), 0.01, Propagation::kExact);
  const Vec3 G1 = f.gravity_body_m_s2();
  f.predict(A, Vec3(0.5, -0.2, 0.1), 0.01);
  EXPECT_NEAR(f.variance_m2_s4(), p1 + 1e-4, 1e-14);
  EXPECT_LT((f.gravity_body_m_s2() - A * G1).norm(), 1e-14);
  // First order: A is no rotation, P = p A A^T + q E, whose mean per axis is
  // p tr(A A^T) / 3 + q = p (1 + 2 |theta|^2 / 3) + q.
  const Vec3 theta = Vec3(0.5, -0.2, 0.1) * 0.01;
  const double p2 = f.variance_m2_s4();
  const Mat3 A1 = body_vector_transition(Vec3(0.5, -0.2, 0.1), 0.01, Propagation::kFirstOrder);
  f.predict(A1, Vec3(0.5, -0.2, 0.1), 0.01);
  EXPECT_NEAR(f.variance_m2_s4(), p2 * (1.0 + 2.0 * theta.squaredNorm() / 3.0) + 1e-4, 1e-14);
  EXPECT_LT((f.P() - (p2 * A1 * A1.transpose() + 1e-4 * Mat3::Identity())).norm(), 1e-14);
  f.reset();
  EXPECT_DOUBLE_EQ(f.variance_m2_s4(), 100.0);
  EXPECT_EQ(f.gravity_body_m_s2().norm(), 0.0);
}

// Linear acceleration: a slow tumble at 100 Hz whose accelerometer also carries the body's
// own acceleration: pushes (a sustained 3 m/s^2, horizontal in nav, turning slowly, for 1 s
// every 5 s: the velocity changes for good), taps (a knock of 38 m/s^2, mostly horizontal, for 20 ms and its rebound, every 3 s) or a shake (3 m/s^2 back and forth at
// 1 Hz, horizontal, from a standstill: a hand moving the sensor about a place). Returns the
// largest and mean tilt error from 5 s on and the mean NEES across G (2 dof) there.
enum Disturbance { kPushes = 1, kTaps = 2, kShake = 4 };

struct AccelRun {
  double worst_tilt_deg = 0.0, mean_tilt_deg = 0.0, nees = 0.0;
  double reported_worst_tilt_deg = 0.0, reported_mean_tilt_deg = 0.0;  // tilt_gravity_body_m_s2
};

AccelRun run_with_accelerations(const GravityFilterSettings& gs, int disturbances, std::uint64_t seed = 77,
                                const Vec3& gyro_scale_error = Vec3::Zero()) {
  MotionSettings m = tumble();
  m.segments[0].rate_deg_s = 20.0;
  m.segments[0].rate2_deg_s = -10.0;
  const MotionProfile motion(m);
  GyroSettings gyro;  // 0.05 deg/s noise, no bias: the gyro the filter's model describes
  gyro.scale_factor_error = gyro_scale_error;  // unless an error it does not know is asked for
  AccelerometerSettings accel;  // 0.02 m/s^2 noise, every sample
  SensorSimulator sensors(gyro, accel, MagnetometerSettings{}, Vec3(20.0, 0.0, 45.0));
  GravityFilter filter(gs, MagFilterSettings{});
  Rng rng(seed);
  AccelRun out;
  double nees_sum = 0.0, tilt_sum = 0.0, reported_sum = 0.0;
  int n = 0;
  const double dt_s = 0.01;
  Mat3 C_prev = motion.at(0.0).C_nav_body;
  for (int k = 0; k <= 4000; ++k) {
    const double t_s = k * dt_s;
    const Mat3 C_now = motion.at(t_s).C_nav_body;
    SensorSample s = sensors.sample(t_s, k == 0 ? 0.0 : dt_s, C_prev, C_now, rng);
    Vec3 a_nav = Vec3::Zero();
    const int in5 = k % 500, in3 = k % 300;  // samples into the 5 s and 3 s cycles
    if ((disturbances & kPushes) && k > 400 && in5 >= 200 && in5 < 300)
      a_nav += Vec3(3.0 * std::sin(0.7 * t_s), 3.0 * std::cos(0.7 * t_s), 0.0);
    if ((disturbances & kTaps) && k > 400 && in3 >= 100 && in3 < 104)  // a knock and the rebound
      a_nav += (in3 < 102 ? 1.0 : -1.0) * Vec3(30.0, -20.0, 10.0);
    if ((disturbances & kShake) && k > 400) a_nav += Vec3(3.0, 1.0, 0.0) * std::cos(2.0 * kPi * (t_s - 4.0));
    s.accel_body_m_s2 += C_now.transpose() * a_nav;  // specific force gains the body's acceleration
    if (s.dt_s > 0.0) filter.predict(body_vector_transition(s.gyro_body_rad_s, s.dt_s, Propagation::kExact), s.gyro_body_rad_s, s.dt_s);
    if (s.has_accel) filter.update(s.accel_body_m_s2);
    if (t_s >= 5.0) {
      const Vec3 G_true = C_now.transpose() * Vec3(0.0, 0.0, kStandardGravity_m_s2);
      const double tilt = deg(angle_between(filter.gravity_body_m_s2(), G_true));
      out.worst_tilt_deg = std::max(out.worst_tilt_deg, tilt);
      tilt_sum += tilt;
      const double reported = deg(angle_between(filter.tilt_gravity_body_m_s2(), G_true));
      out.reported_worst_tilt_deg = std::max(out.reported_worst_tilt_deg, reported);
      reported_sum += reported;
      const Vec3 d = filter.gravity_body_m_s2().normalized();
      Eigen::Matrix<double, 3, 2> B;
      B.col(0) = d.unitOrthogonal();
      B.col(1) = d.cross(B.col(0));
      const Eigen::Vector2d e2 = B.transpose() * (filter.gravity_body_m_s2() - G_true);
      const Eigen::Matrix2d P2 = B.transpose() * filter.P() * B;
      nees_sum += e2.dot(P2.ldlt().solve(e2));
      ++n;
    }
    C_prev = C_now;
  }
  out.mean_tilt_deg = tilt_sum / n;
  out.reported_mean_tilt_deg = reported_sum / n;
  out.nees = nees_sum / n;
  return out;
}

GravityFilterSettings adaptive_settings() {
  GravityFilterSettings g = simulated_gravity_filter();
  g.accel_adaptive = true;
  return g;
}

GravityFilterSettings lowpass_settings(double r_m_s2) {
  GravityFilterSettings g = simulated_gravity_filter();
  g.r_m_s2 = r_m_s2;
  g.accel_lowpass_s = 1.0;
  return g;
}

TEST(GravityFilterLinearAcceleration, PushesAndTapsDoNotTiltTheAdaptiveChannel) {
  for (const int d : {int{kPushes}, int{kTaps}, kPushes | kTaps}) {
    const AccelRun plain = run_with_accelerations(simulated_gravity_filter(), d);
    const AccelRun adaptive = run_with_accelerations(adaptive_settings(), d);
    SCOPED_TRACE(d);
    // The plain channel (R = (0.02 m/s^2)^2) follows a 3 m/s^2 push a good part of the way
    // (all of it would be atan(3 / 9.8) = 17 deg) and is knocked over by each tap (measured
    // 6.0, 1.8 and 6.9 deg at worst); the adaptive one keeps to the gyro while the reading
    // shows more than gravity (0.03 to 0.06 deg).
    EXPECT_GT(plain.worst_tilt_deg, 1.5);
    EXPECT_LT(adaptive.worst_tilt_deg, 0.2);
    EXPECT_LT(adaptive.worst_tilt_deg, 0.1 * plain.worst_tilt_deg);
    // And its covariance still covers its error (across G, 2 dof): not over-confident.
    EXPECT_LT(adaptive.nees, 4.0);
  }
}

TEST(GravityFilterLinearAcceleration, NavFrameLowPassAveragesOutAShake) {
  // A shake's acceleration has no lasting mean in nav; gravity has nothing else. With the
  // same R (r = 0.1 m/s^2, a real accelerometer's noise) the plain channel follows the shake
  // (measured 0.59 deg at worst, 0.19 on average), the low-passed one a fifth of that.
  GravityFilterSettings plain_settings = simulated_gravity_filter();
  plain_settings.r_m_s2 = 0.1;
  const AccelRun plain = run_with_accelerations(plain_settings, kShake);
  const AccelRun lowpass = run_with_accelerations(lowpass_settings(0.1), kShake);
  EXPECT_GT(plain.worst_tilt_deg, 0.4);
  EXPECT_LT(lowpass.mean_tilt_deg, 0.3 * plain.mean_tilt_deg);
  EXPECT_LT(lowpass.worst_tilt_deg, 0.3 * plain.worst_tilt_deg);
  // Nothing but gravity and noise: no lag (the low-pass turns with the body) and the
  // covariance still covers the error.
  const AccelRun quiet = run_with_accelerations(lowpass_settings(0.02), 0);
  EXPECT_LT(quiet.worst_tilt_deg, 0.1);
  EXPECT_GT(quiet.nees, 0.5);
  EXPECT_LT(quiet.nees, 3.0);
}

TEST(GravityFilterLinearAcceleration, TheReportedTiltIsTheSecondOrderLowPassAndLeavesG) {
  // tilt_lowpass_s: the reported tilt is the reading low-passed (second order, 2.5 s) in the
  // gyro frame, and G is exactly what it is without it.
  GravityFilterSettings plain_settings = simulated_gravity_filter();
  plain_settings.r_m_s2 = 0.1;
  GravityFilterSettings tilt_settings = lowpass_settings(0.1);
  tilt_settings.tilt_lowpass_s = 2.5;
  const AccelRun plain = run_with_accelerations(plain_settings, kShake);
  const AccelRun lowpass = run_with_accelerations(lowpass_settings(0.1), kShake);
  const AccelRun tilt = run_with_accelerations(tilt_settings, kShake);
  EXPECT_EQ(tilt.mean_tilt_deg, lowpass.mean_tilt_deg) << "G does not depend on the reported tilt";
  EXPECT_EQ(tilt.nees, lowpass.nees);
  EXPECT_EQ(lowpass.reported_mean_tilt_deg, lowpass.mean_tilt_deg) << "off: the reported tilt is G's";
  // Under the shake it is off by about half what the plain channel is (measured 0.096
  // against 0.19 deg on average, 0.19 against 0.59 at worst). With a gyro the model describes
  // exactly, G's long memory is the better tilt (0.033 deg); while the body tumbles with
  // nothing but gravity, the low-pass does not lag (its delays turn with the body).
  EXPECT_LT(tilt.reported_mean_tilt_deg, 0.6 * plain.mean_tilt_deg);
  EXPECT_LT(tilt.reported_worst_tilt_deg, 0.4 * plain.worst_tilt_deg);
  GravityFilterSettings quiet_settings = lowpass_settings(0.02);
  quiet_settings.tilt_lowpass_s = 2.5;
  EXPECT_LT(run_with_accelerations(quiet_settings, 0).reported_worst_tilt_deg, 0.1);
  // What it is for: gyro errors the model does not know (scale factors of 1 to 2 %, as a
  // real, uncalibrated gyro's). G, trusting the gyro over a long memory, drifts by about
  // 1.2 deg on average; the low-pass, corrected within 2.5 s, by half that (0.64), with the
  // shake or without, on every seed.
  const Vec3 scale_error(0.02, -0.015, 0.01);
  for (const std::uint64_t seed : {77, 78, 79}) {
    for (const int d : {0, int{kShake}}) {
      SCOPED_TRACE(testing::Message() << "seed " << seed << ", disturbances " << d);
      const AccelRun g = run_with_accelerations(lowpass_settings(0.1), d, seed, scale_error);
      const AccelRun r = run_with_accelerations(tilt_settings, d, seed, scale_error);
      EXPECT_GT(g.mean_tilt_deg, 0.8);
      EXPECT_LT(r.reported_mean_tilt_deg, 0.6 * g.mean_tilt_deg);
      EXPECT_LT(r.reported_worst_tilt_deg, 0.6 * g.worst_tilt_deg);
    }
  }
}

TEST(GravityFilterLinearAcceleration, WithoutAccelerationsTheAdaptiveChannelIsThePlainOne) {
  // Nothing but gravity and noise: seen stays (almost always) 0, so R = r^2 E and the two
  // channels agree; both are consistent.
  const AccelRun plain = run_with_accelerations(simulated_gravity_filter(), 0);
  const AccelRun adaptive = run_with_accelerations(adaptive_settings(), 0);
  EXPECT_LT(adaptive.worst_tilt_deg, 0.1);
  EXPECT_NEAR(adaptive.mean_tilt_deg, plain.mean_tilt_deg, 0.1 * plain.mean_tilt_deg + 1e-3);
  EXPECT_GT(adaptive.nees, 1.0);
  EXPECT_LT(adaptive.nees, 3.0);
  const GravityFilterSettings gs = adaptive_settings();
  GravityFilter f(gs, MagFilterSettings{});
  f.update(Vec3(0.0, 0.0, -kStandardGravity_m_s2));
  EXPECT_DOUBLE_EQ(f.r_used_m_s2(), gs.r_m_s2);
  // A reading 5 m/s^2 longer than g: R grows by what lies beyond 3 r.
  f.predict(Mat3::Identity(), Vec3::Zero(), 0.01);
  f.update(Vec3(0.0, 0.0, -kStandardGravity_m_s2 - 5.0));
  const double seen = 5.0 - 3.0 * gs.r_m_s2;
  EXPECT_NEAR(f.r_used_m_s2(), std::sqrt(gs.r_m_s2 * gs.r_m_s2 + seen * seen), 1e-9);
  // ... and forgets it over accel_release_s.
  for (int k = 0; k < 1000; ++k) {
    f.predict(Mat3::Identity(), Vec3::Zero(), 0.01);
    f.update(Vec3(0.0, 0.0, -kStandardGravity_m_s2));
  }
  EXPECT_LT(f.r_used_m_s2(), 1.01 * gs.r_m_s2);
}

}  // namespace
}  // namespace magcone
