// True motion: body rate vs attitude derivative per segment type, continuity, segment bookkeeping.
#include <gtest/gtest.h>

#include <stdexcept>

#include "magcone/conventions.hpp"
#include "magcone/motion.hpp"
#include "magcone/rng.hpp"

namespace magcone {
namespace {

// w from [w x] (the skew part of a near-skew matrix).
Vec3 vee(const Mat3& m) {
  const Mat3 s = 0.5 * (m - m.transpose());
  return Vec3(s(2, 1), s(0, 2), s(1, 0));
}

// C^T dC/dt by a central difference: equals [w_body x] for v_nav = C v_body.
Mat3 body_rate_matrix_fd(const MotionProfile& m, double t_s, double h_s) {
  const Mat3 dC = (m.at(t_s + h_s).C_nav_body - m.at(t_s - h_s).C_nav_body) / (2.0 * h_s);
  return m.at(t_s).C_nav_body.transpose() * dC;
}

MotionSegment make_static(double duration_s) {
  MotionSegment s;
  s.type = SegmentType::kStatic;
  s.duration_s = duration_s;
  return s;
}

MotionSegment make_spin(double duration_s, const Vec3& axis, double rate_deg_s) {
  MotionSegment s;
  s.type = SegmentType::kSpin;
  s.duration_s = duration_s;
  s.axis_body = axis;
  s.rate_deg_s = rate_deg_s;
  return s;
}

MotionSegment make_tumble(double duration_s) {
  MotionSegment s;
  s.type = SegmentType::kTumble;
  s.duration_s = duration_s;
  s.axis_body = Vec3(0.3, 1.0, 0.2);  // not normalised on purpose: the profile normalises
  s.rate_deg_s = 60.0;
  s.axis2_body = Vec3(1.0, 0.0, 0.5);
  s.rate2_deg_s = -35.0;
  return s;
}

MotionSegment make_harmonic(double duration_s) {
  MotionSegment s;
  s.type = SegmentType::kHarmonic;
  s.duration_s = duration_s;
  s.yaw = {30.0, 0.2, 10.0, 5.0};
  s.pitch = {20.0, 0.3, 40.0, 0.0};
  s.roll = {25.0, 0.5, -30.0, -3.0};
  return s;
}

// static [0, 2), spin [2, 5), tumble [5, 9), harmonic [9, 14), spin [14, ...).
MotionSettings mixed_motion() {
  MotionSettings m;
  m.initial_euler_deg = Vec3(30.0, 10.0, -5.0);
  m.segments = {make_static(2.0), make_spin(3.0, Vec3(1.0, 2.0, -0.5), 45.0), make_tumble(4.0),
                make_harmonic(5.0), make_spin(1.0, Vec3(0.0, 0.0, 1.0), -20.0)};
  return m;
}

void expect_rate_matches_attitude_derivative(const MotionProfile& m, double t0_s, double t1_s) {
  const double h_s = 1e-5;
  for (int i = 0; i <= 40; ++i) {
    const double t = t0_s + (t1_s - t0_s) * (0.01 + 0.98 * i / 40.0);  // stay h away from boundaries
    const Mat3 W = body_rate_matrix_fd(m, t, h_s);
    const Vec3 w_body_rad_s = m.at(t).rate_body_rad_s;
    EXPECT_LT((W - skew(w_body_rad_s)).cwiseAbs().maxCoeff(), 1e-6) << "t = " << t;
    EXPECT_LT((vee(W) - w_body_rad_s).norm(), 1e-6) << "t = " << t;
  }
}

TEST(Motion, StaticSegmentHasZeroRateAndFixedAttitude) {
  const MotionProfile m(mixed_motion());
  ASSERT_EQ(m.segment(0).type, SegmentType::kStatic);
  expect_rate_matches_attitude_derivative(m, 0.0, 2.0);
  const Mat3 C0 = C_nav_body_from_euler({rad(30.0), rad(10.0), rad(-5.0)});
  for (double t : {0.0, 0.5, 1.9}) {
    EXPECT_LT((m.at(t).C_nav_body - C0).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_EQ(m.at(t).rate_body_rad_s.norm(), 0.0);
  }
}

TEST(Motion, SpinRateMatchesAttitudeDerivative) {
  const MotionProfile m(mixed_motion());
  ASSERT_EQ(m.segment(1).type, SegmentType::kSpin);
  expect_rate_matches_attitude_derivative(m, 2.0, 5.0);
  EXPECT_NEAR(m.at(3.0).rate_body_rad_s.norm(), rad(45.0), 1e-14);
  EXPECT_LT((m.at(3.0).rate_body_rad_s.normalized() - Vec3(1.0, 2.0, -0.5).normalized()).norm(), 1e-14);
}

TEST(Motion, TumbleRateMatchesAttitudeDerivative) {
  const MotionProfile m(mixed_motion());
  ASSERT_EQ(m.segment(2).type, SegmentType::kTumble);
  expect_rate_matches_attitude_derivative(m, 5.0, 9.0);
  // The rotation axis in body axes keeps changing (that is what makes it "tumble").
  const Vec3 w_a = m.at(5.5).rate_body_rad_s, w_b = m.at(7.5).rate_body_rad_s;
  EXPECT_GT(angle_between(w_a, w_b), rad(10.0));
}

TEST(Motion, HarmonicRateMatchesAttitudeDerivative) {
  const MotionProfile m(mixed_motion());
  ASSERT_EQ(m.segment(3).type, SegmentType::kHarmonic);
  expect_rate_matches_attitude_derivative(m, 9.0, 14.0);
}

TEST(Motion, HarmonicFollowsItsEulerLaw) {
  MotionSettings s;
  s.initial_euler_deg = Vec3(10.0, 5.0, -3.0);
  s.segments = {make_harmonic(100.0)};
  const MotionProfile m(s);
  const double tau = 1.7;
  auto law = [&](const HarmonicAngle& h, double start_deg) {
    return rad(start_deg) + rad(h.rate_deg_s) * tau +
           rad(h.amplitude_deg) * (std::sin(2.0 * kPi * h.frequency_hz * tau + rad(h.phase_deg)) - std::sin(rad(h.phase_deg)));
  };
  const EulerZYX expected{law(s.segments[0].yaw, 10.0), law(s.segments[0].pitch, 5.0), law(s.segments[0].roll, -3.0)};
  EXPECT_LT((m.at(tau).C_nav_body - C_nav_body_from_euler(expected)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Motion, SegmentsAreContinuousAtBoundaries) {
  const MotionProfile m(mixed_motion());
  ASSERT_EQ(m.segment_count(), 5);
  const double eps_s = 1e-9;
  for (int k = 1; k < m.segment_count(); ++k) {
    const double t_k = m.segment_start_s(k);
    const Mat3 before = m.at(t_k - eps_s).C_nav_body, after = m.at(t_k + eps_s).C_nav_body;
    // The largest rate here is ~1.3 rad/s, so 2 eps of motion is ~3e-9.
    EXPECT_LT((before - after).cwiseAbs().maxCoeff(), 1e-8) << "boundary " << k;
  }
}

TEST(Motion, SegmentIndexAndStarts) {
  const MotionProfile m(mixed_motion());
  EXPECT_DOUBLE_EQ(m.segment_start_s(0), 0.0);
  EXPECT_DOUBLE_EQ(m.segment_start_s(1), 2.0);
  EXPECT_DOUBLE_EQ(m.segment_start_s(2), 5.0);
  EXPECT_DOUBLE_EQ(m.segment_start_s(3), 9.0);
  EXPECT_DOUBLE_EQ(m.segment_start_s(4), 14.0);
  EXPECT_EQ(m.segment_index(-1.0), 0);
  EXPECT_EQ(m.segment_index(0.0), 0);
  EXPECT_EQ(m.segment_index(1.999), 0);
  EXPECT_EQ(m.segment_index(2.0), 1);
  EXPECT_EQ(m.segment_index(4.999), 1);
  EXPECT_EQ(m.segment_index(5.0), 2);
  EXPECT_EQ(m.segment_index(9.5), 3);
  EXPECT_EQ(m.segment_index(14.0), 4);
  EXPECT_EQ(m.segment_index(1e6), 4);  // the last segment runs on forever
}

TEST(Motion, LastSegmentRunsOnPastItsDuration) {
  const MotionProfile m(mixed_motion());
  const double t_last = m.segment_start_s(4);  // spin about body z at -20 deg/s, 1 s long
  const Mat3 C_start = m.at(t_last).C_nav_body;
  for (double tau : {0.5, 1.0, 3.0, 10.0}) {
    const Mat3 expected = C_start * rotation_from_rotvec(Vec3(0.0, 0.0, rad(-20.0) * tau));
    EXPECT_LT((m.at(t_last + tau).C_nav_body - expected).cwiseAbs().maxCoeff(), 1e-12) << tau;
    EXPECT_NEAR(m.at(t_last + tau).rate_body_rad_s.z(), rad(-20.0), 1e-15);
  }
  // Not frozen at the end of its nominal duration.
  EXPECT_GT((m.at(t_last + 3.0).C_nav_body - m.at(t_last + 1.0).C_nav_body).norm(), 0.5);
}

TEST(Motion, SpinKeepsTheAxisFixedInNav) {
  const MotionProfile m(mixed_motion());
  const Vec3 axis_body = Vec3(1.0, 2.0, -0.5).normalized();
  const Vec3 axis_nav = m.at(2.0).C_nav_body * axis_body;
  for (double t = 2.0; t < 5.0; t += 0.37) {
    EXPECT_LT((m.at(t).C_nav_body * axis_body - axis_nav).norm(), 1e-14) << t;
  }
  // Any other body axis moves.
  EXPECT_GT((m.at(4.5).C_nav_body * Vec3::UnitZ() - m.at(2.0).C_nav_body * Vec3::UnitZ()).norm(), 0.5);
}

TEST(Motion, EulerRatesToBodyRateMatchesFiniteDifference) {
  Rng rng(201);
  const double h = 1e-5;
  for (int i = 0; i < 500; ++i) {
    const EulerZYX e{rng.uniform(-kPi, kPi), rad(rng.uniform(-85.0, 85.0)), rng.uniform(-kPi, kPi)};
    const EulerZYX r{rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0)};
    auto C_at = [&](double s) {
      return C_nav_body_from_euler({e.yaw_rad + r.yaw_rad * s, e.pitch_rad + r.pitch_rad * s, e.roll_rad + r.roll_rad * s});
    };
    const Mat3 W = C_at(0.0).transpose() * (C_at(h) - C_at(-h)) / (2.0 * h);
    EXPECT_LT((vee(W) - euler_rates_to_body_rate(e, r)).norm(), 1e-8) << i;
  }
  // Pure yaw rate when level is a rate about body z; pure roll rate about body x.
  const Vec3 yaw_only = euler_rates_to_body_rate({0.4, 0.0, 0.0}, {0.7, 0.0, 0.0});
  EXPECT_LT((yaw_only - Vec3(0.0, 0.0, 0.7)).norm(), 1e-15);
  const Vec3 roll_only = euler_rates_to_body_rate({0.4, 0.3, 0.2}, {0.0, 0.0, 0.7});
  EXPECT_LT((roll_only - Vec3(0.7, 0.0, 0.0)).norm(), 1e-15);
}

TEST(Motion, RejectsBadSettings) {
  MotionSettings none;
  none.segments.clear();
  EXPECT_THROW(MotionProfile{none}, std::invalid_argument);
  MotionSettings zero_axis;
  zero_axis.segments = {make_spin(1.0, Vec3::Zero(), 10.0)};
  EXPECT_THROW(MotionProfile{zero_axis}, std::invalid_argument);
  MotionSettings zero_axis2;
  zero_axis2.segments = {make_tumble(1.0)};
  zero_axis2.segments[0].axis2_body = Vec3::Zero();
  EXPECT_THROW(MotionProfile{zero_axis2}, std::invalid_argument);
}

}  // namespace
}  // namespace magcone
