// Error metrics: running RMS/mean, convergence tracking, NEES, heading and attitude error signs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "magcone/conventions.hpp"
#include "magcone/fast_atan2.hpp"
#include "magcone/metrics.hpp"

namespace magcone {
namespace {

TEST(Metrics, RunningRms) {
  RunningRms r;
  EXPECT_TRUE(std::isnan(r.rms()));
  EXPECT_EQ(r.count(), 0u);
  r.add(3.0);
  r.add(-4.0);
  EXPECT_EQ(r.count(), 2u);
  EXPECT_DOUBLE_EQ(r.rms(), std::sqrt(12.5));
  r.add(0.0);
  EXPECT_DOUBLE_EQ(r.rms(), std::sqrt(25.0 / 3.0));
}

TEST(Metrics, RunningMean) {
  RunningMean m;
  EXPECT_TRUE(std::isnan(m.mean()));
  for (double v : {1.0, 2.0, 3.0, 6.0}) m.add(v);
  EXPECT_DOUBLE_EQ(m.mean(), 3.0);
  m.add(-12.0);
  EXPECT_DOUBLE_EQ(m.mean(), 0.0);
}

TEST(Metrics, ConvergenceTrackerConverges) {
  ConvergenceTracker c(1.0);
  EXPECT_FALSE(c.converged());
  c.add(0.0, 5.0);
  c.add(1.0, 3.0);
  c.add(2.0, 1.0);  // equal to the threshold is not below it
  EXPECT_FALSE(c.converged());
  c.add(3.0, 0.5);
  c.add(4.0, 0.2);
  ASSERT_TRUE(c.converged());
  EXPECT_DOUBLE_EQ(c.time_s(), 3.0);
}

TEST(Metrics, ConvergenceTrackerReDiverges) {
  ConvergenceTracker c(1.0);
  c.add(0.0, 2.0);
  c.add(1.0, 0.5);
  c.add(2.0, 0.4);
  ASSERT_TRUE(c.converged());
  EXPECT_DOUBLE_EQ(c.time_s(), 1.0);
  c.add(3.0, 1.5);  // leaves the band: the earlier convergence no longer counts
  EXPECT_FALSE(c.converged());
  EXPECT_TRUE(std::isnan(c.time_s()));
  c.add(4.0, 0.1);
  c.add(5.0, 0.3);
  ASSERT_TRUE(c.converged());
  EXPECT_DOUBLE_EQ(c.time_s(), 4.0);
  c.add(6.0, std::numeric_limits<double>::quiet_NaN());  // a NaN error is not "below"
  EXPECT_FALSE(c.converged());
}

TEST(Metrics, ConvergenceTrackerNeverConverges) {
  ConvergenceTracker c(0.1);
  for (int i = 0; i < 100; ++i) c.add(0.1 * i, 0.2 + 0.01 * std::sin(i));
  EXPECT_FALSE(c.converged());
  EXPECT_TRUE(std::isnan(c.time_s()));
}

TEST(Metrics, ConvergenceTrackerConvergedFromFirstSample) {
  ConvergenceTracker c(1.0);
  for (int i = 0; i < 10; ++i) c.add(2.5 + i, 0.5);
  ASSERT_TRUE(c.converged());
  EXPECT_DOUBLE_EQ(c.time_s(), 2.5);
}

TEST(Metrics, NeesMatchesHandComputation) {
  StateVec e;
  e << 1.0, 1.0, 1.0, 1.0, 1.0, 1.0;
  StateMat P = StateMat::Zero();
  P.diagonal() << 1.0, 2.0, 3.0, 4.0, 5.0, 6.0;
  EXPECT_NEAR(nees(e, P), 1.0 + 1.0 / 2 + 1.0 / 3 + 1.0 / 4 + 1.0 / 5 + 1.0 / 6, 1e-14);
  // Correlated pair: [[2, 1], [1, 2]]^-1 = [[2, -1], [-1, 2]] / 3.
  StateMat Q = StateMat::Identity();
  Q(0, 0) = 2.0;
  Q(1, 1) = 2.0;
  Q(0, 1) = Q(1, 0) = 1.0;
  StateVec a = StateVec::Zero();
  a(0) = 1.0;
  EXPECT_NEAR(nees(a, Q), 2.0 / 3.0, 1e-14);
  a(1) = 1.0;  // e^T P^-1 e = (2 - 1 - 1 + 2) / 3
  EXPECT_NEAR(nees(a, Q), 2.0 / 3.0, 1e-14);
  a(1) = -1.0;  // (2 + 1 + 1 + 2) / 3
  EXPECT_NEAR(nees(a, Q), 2.0, 1e-14);
  // Not positive definite: NaN.
  StateMat bad = StateMat::Identity();
  bad(3, 3) = -1.0;
  EXPECT_TRUE(std::isnan(nees(e, bad)));
}

TEST(Metrics, HeadingErrorSign) {
  const EulerZYX truth{rad(30.0), rad(10.0), rad(-5.0)};
  const Mat3 C_true = C_nav_body_from_euler(truth);
  EXPECT_NEAR(heading_error({rad(35.0), truth.pitch_rad, truth.roll_rad}, C_true), rad(5.0), 1e-12);  // est - truth
  EXPECT_NEAR(heading_error({rad(22.0), truth.pitch_rad, truth.roll_rad}, C_true), rad(-8.0), 1e-12);
  EXPECT_NEAR(heading_error(truth, C_true), 0.0, 1e-12);
  // Wraps: est -179 vs truth 179 is +2 deg.
  const Mat3 C_north = C_nav_body_from_euler({rad(179.0), 0.0, 0.0});
  EXPECT_NEAR(heading_error({rad(-179.0), 0.0, 0.0}, C_north), rad(2.0), 1e-12);
}

TEST(Metrics, AttitudeErrorsSigns) {
  const EulerZYX truth{rad(30.0), rad(10.0), rad(-5.0)};
  const Mat3 C_true = C_nav_body_from_euler(truth);
  const Vec3 G_true = C_true.transpose() * Vec3(0.0, 0.0, kStandardGravity_m_s2);
  // Exact tilt, heading +4 deg, raw heading -7 deg.
  const AttitudeErrors a = attitude_errors({truth.yaw_rad + rad(4.0), truth.pitch_rad, truth.roll_rad},
                                           truth.yaw_rad - rad(7.0), G_true, C_true);
  EXPECT_NEAR(a.heading_rad, rad(4.0), 1e-12);
  EXPECT_NEAR(a.heading_raw_rad, rad(-7.0), 1e-12);
  EXPECT_NEAR(a.pitch_rad, 0.0, 1e-12);
  EXPECT_NEAR(a.roll_rad, 0.0, 1e-12);
  EXPECT_NEAR(a.tilt_rad, 0.0, 1e-14);
  // Pitch +2 deg, roll -3 deg, gravity estimate tilted by 3 deg.
  const Vec3 G_tilted = Eigen::AngleAxisd(rad(3.0), G_true.unitOrthogonal()) * G_true;  // axis normal to G
  const AttitudeErrors b = attitude_errors({truth.yaw_rad, truth.pitch_rad + rad(2.0), truth.roll_rad - rad(3.0)},
                                           truth.yaw_rad, G_tilted, C_true);
  EXPECT_NEAR(b.pitch_rad, rad(2.0), 1e-12);
  EXPECT_NEAR(b.roll_rad, rad(-3.0), 1e-12);
  EXPECT_NEAR(b.tilt_rad, rad(3.0), 1e-12);
  // Roll wraps across +-180.
  const Mat3 C_inverted = C_nav_body_from_euler({0.0, 0.0, rad(179.0)});
  EXPECT_NEAR(attitude_errors({0.0, 0.0, rad(-178.0)}, 0.0, C_inverted.transpose() * Vec3::UnitZ(), C_inverted).roll_rad,
              rad(3.0), 1e-12);
}

// The scoring atan2 against the library's, over every octant, ratios from 1e-12 to 1e12,
// and the special values (which it hands to the library).
TEST(Metrics, FastAtan2MatchesTheLibrary) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), e(-12.0, 12.0);
  double worst = 0.0;
  for (int i = 0; i < 400000; ++i) {
    const double y = u(rng) * std::pow(10.0, e(rng)), x = u(rng) * std::pow(10.0, e(rng));
    worst = std::max(worst, std::abs(fast_atan2(y, x) - std::atan2(y, x)));
  }
  EXPECT_LT(worst, 1e-15);
  for (double t : {0.0, 0.25, 0.66, 0.6600000001, 1.0}) {  // the branch points
    EXPECT_NEAR(fast_atan2(t, 1.0), std::atan(t), 1e-16 + 2e-16 * t);
    EXPECT_NEAR(fast_atan2(1.0, t), 0.5 * kPi - std::atan(t), 4e-16);
  }
  const double inf = std::numeric_limits<double>::infinity();
  for (double y : {0.0, -0.0, 1.0, -1.0, inf, -inf})
    for (double x : {0.0, -0.0, 1.0, -1.0, inf, -inf}) {
      const double a = fast_atan2(y, x), b = std::atan2(y, x);
      EXPECT_NEAR(a, b, 4e-16) << y << " " << x;
      EXPECT_EQ(std::signbit(a), std::signbit(b)) << y << " " << x;
    }
  EXPECT_TRUE(std::isnan(fast_atan2(std::nan(""), 1.0)));
  EXPECT_TRUE(std::isnan(fast_atan2(1.0, std::nan(""))));
}

}  // namespace
}  // namespace magcone
