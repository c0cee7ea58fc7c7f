// Attitude from gravity and field (paper's (1)-(3)): tilt, tilt-compensated heading, raw heading with hard iron.
#include <gtest/gtest.h>

#include <cmath>

#include "magcone/attitude.hpp"
#include "magcone/conventions.hpp"
#include "magcone/replay.hpp"  // heading_error_part
#include "magcone/rng.hpp"

namespace magcone {
namespace {

constexpr double kDeclination_rad = 0.12;  // ~7 deg east

Vec3 field_nav_uT() { return field_nav_from_angles(50.0, rad(66.0), kDeclination_rad); }
Vec3 gravity_body(const Mat3& C) { return C.transpose() * Vec3(0.0, 0.0, kStandardGravity_m_s2); }

EulerZYX random_euler(Rng& rng, double max_pitch_deg) {
  return {rng.uniform(-kPi, kPi), rad(rng.uniform(-max_pitch_deg, max_pitch_deg)), rng.uniform(-kPi, kPi)};
}

TEST(Attitude, TiltFromGravityRecoversPitchAndRoll) {
  Rng rng(601);
  for (int i = 0; i < 2000; ++i) {
    const EulerZYX e = random_euler(rng, 85.0);
    const Tilt t = tilt_from_gravity(gravity_body(C_nav_body_from_euler(e)));
    EXPECT_NEAR(t.pitch_rad, e.pitch_rad, 1e-12) << i;
    EXPECT_NEAR(wrap_pi(t.roll_rad - e.roll_rad), 0.0, 1e-12) << i;
    EXPECT_NEAR(t.sin_pitch, std::sin(e.pitch_rad), 1e-12);
    EXPECT_NEAR(t.cos_pitch, std::cos(e.pitch_rad), 1e-12);
    EXPECT_NEAR(t.sin_roll, std::sin(e.roll_rad), 1e-12);
    EXPECT_NEAR(t.cos_roll, std::cos(e.roll_rad), 1e-12);
  }
  // Only the direction of gravity matters.
  const Vec3 G = gravity_body(C_nav_body_from_euler({0.0, 0.3, -0.4}));
  EXPECT_NEAR(tilt_from_gravity(3.0 * G).pitch_rad, 0.3, 1e-14);
  EXPECT_NEAR(tilt_from_gravity(3.0 * G).roll_rad, -0.4, 1e-14);
}

// report_tilt: in the reported attitude Rz(psi) C_tilt_out the reported down is vertical;
// the correction from the levelling tilt turns about a horizontal axis (no twist: the two
// attitudes' heading error is 0 whatever psi) by the angle between the two downs (the least
// rotation); pitch and roll are those of the reported down, the yaw the levelled field's.
TEST(Attitude, ReportedTiltMakesItsDownVerticalAndKeepsTheHeading) {
  Rng rng(611);
  for (int i = 0; i < 2000; ++i) {
    const EulerZYX e = random_euler(rng, 80.0);
    const Mat3 C = C_nav_body_from_euler(e);
    const Vec3 G = gravity_body(C);
    const Vec3 axis = Vec3(rng.normal(), rng.normal(), rng.normal()).normalized();
    const Vec3 down = Eigen::AngleAxisd(rad(rng.uniform(0.0, 5.0)), axis) * G;
    const Vec3 T = C.transpose() * field_nav_uT();
    AttitudeEstimate a = attitude_from_vectors(G, 0.01 * Mat3::Identity(), T, Mat3::Identity(), T, kDeclination_rad, 1.0);
    const Mat3 level = a.C_tilt_out;
    const EulerZYX before = a.euler;
    const double fused_before = a.heading_fused_rad;
    EXPECT_LT((level - C_level_from(a.tilt)).norm(), 1e-15);
    report_tilt(a, 2.0 * down);
    ASSERT_TRUE(a.tilt_reported_apart);
    EXPECT_LT((a.C_tilt_out * down.normalized() - Vec3::UnitZ()).norm(), 1e-12) << i;
    EXPECT_LT((a.C_tilt_out * a.C_tilt_out.transpose() - Mat3::Identity()).norm(), 1e-12);
    for (const double psi : {0.0, 1.0, -2.5}) {
      const Mat3 Rz = Eigen::AngleAxisd(psi, Vec3::UnitZ()).toRotationMatrix();
      EXPECT_NEAR(heading_error_part(Rz * a.C_tilt_out, Rz * level), 0.0, 1e-12) << i;
    }
    const Eigen::AngleAxisd turn(Mat3(a.C_tilt_out * level.transpose()));
    EXPECT_NEAR(turn.angle(), angle_between(down, G), 1e-9) << i;
    const Tilt t = tilt_from_gravity(down);
    EXPECT_NEAR(a.euler.pitch_rad, t.pitch_rad, 1e-12);
    EXPECT_NEAR(wrap_pi(a.euler.roll_rad - t.roll_rad), 0.0, 1e-12);
    EXPECT_EQ(a.euler.yaw_rad, before.yaw_rad);
    EXPECT_EQ(a.heading_fused_rad, fused_before);
  }
}

TEST(Attitude, AttitudeFromVectorsRecoversEulerAnglesIncludingDeclination) {
  Rng rng(602);
  const Vec3 T_nav = field_nav_uT();
  for (int i = 0; i < 2000; ++i) {
    const EulerZYX e = random_euler(rng, 85.0);
    const Mat3 C = C_nav_body_from_euler(e);
    const Vec3 T_body_uT = C.transpose() * T_nav;
    const AttitudeEstimate a = attitude_from_vectors(gravity_body(C), Mat3::Zero(), T_body_uT, Mat3::Zero(), T_body_uT, kDeclination_rad, rad(2.0));
    EXPECT_NEAR(wrap_pi(a.euler.yaw_rad - e.yaw_rad), 0.0, 1e-10) << i;
    EXPECT_NEAR(a.euler.pitch_rad, e.pitch_rad, 1e-12) << i;
    EXPECT_NEAR(wrap_pi(a.euler.roll_rad - e.roll_rad), 0.0, 1e-12) << i;
    EXPECT_NEAR(wrap_pi(a.heading_raw_rad - e.yaw_rad), 0.0, 1e-10) << i;  // no hard iron here
  }
}

TEST(Attitude, MagneticHeadingMatchesMethodFormula) {
  Rng rng(603);
  for (int i = 0; i < 1000; ++i) {
    const double pitch = rad(rng.uniform(-85.0, 85.0)), roll = rng.uniform(-kPi, kPi);
    const Vec3 T = rng.normal3(30.0);
    const Tilt tilt = tilt_from_gravity(gravity_body(C_nav_body_from_euler({0.7, pitch, roll})));
    // method.md: X_h = T_x cos(theta) + T_y sin(phi) sin(theta) + T_z cos(phi) sin(theta),
    //            Y_h = T_y cos(phi) - T_z sin(phi),  psi = atan2(-Y_h, X_h).
    const double X_h = T.x() * std::cos(pitch) + T.y() * std::sin(roll) * std::sin(pitch) + T.z() * std::cos(roll) * std::sin(pitch);
    const double Y_h = T.y() * std::cos(roll) - T.z() * std::sin(roll);
    EXPECT_NEAR(wrap_pi(magnetic_heading(T, tilt) - std::atan2(-Y_h, X_h)), 0.0, 1e-12) << i;
  }
  // Level, nose 40 deg east of magnetic north, field (H, 0, Z) in the magnetic frame.
  const double yaw = rad(40.0);
  const Vec3 T_body = C_nav_body_from_euler({yaw, 0.0, 0.0}).transpose() * Vec3(20.0, 0.0, 45.0);
  EXPECT_NEAR(magnetic_heading(T_body, tilt_from_gravity(Vec3(0.0, 0.0, 9.8))), yaw, 1e-14);
}

TEST(Attitude, RawHeadingWithHardIronIsTheHeadingOfTheOffsetReading) {
  Rng rng(604);
  const Vec3 T_nav = field_nav_uT();
  const Vec3 hard_iron_uT(15.0, -10.0, 25.0);
  double sum_sq_raw_error = 0.0;
  const int n = 1000;
  for (int i = 0; i < n; ++i) {
    const EulerZYX e = random_euler(rng, 85.0);
    const Mat3 C = C_nav_body_from_euler(e);
    const Vec3 T_body_uT = C.transpose() * T_nav;
    const Vec3 raw_uT = T_body_uT + hard_iron_uT;
    const Vec3 G = gravity_body(C);
    const AttitudeEstimate a = attitude_from_vectors(G, Mat3::Zero(), T_body_uT, Mat3::Zero(), raw_uT, kDeclination_rad, rad(2.0));
    // The compensated heading is still the truth; the raw one is the offset reading's heading.
    EXPECT_NEAR(wrap_pi(a.euler.yaw_rad - e.yaw_rad), 0.0, 1e-10) << i;
    const double expected_raw = wrap_pi(magnetic_heading(raw_uT, tilt_from_gravity(G)) + kDeclination_rad);
    EXPECT_NEAR(wrap_pi(a.heading_raw_rad - expected_raw), 0.0, 1e-14) << i;
    sum_sq_raw_error += std::pow(wrap_pi(a.heading_raw_rad - e.yaw_rad), 2);
  }
  // A 32 uT hard iron against a 20 uT horizontal field: tens of degrees of heading error.
  EXPECT_GT(deg(std::sqrt(sum_sq_raw_error / n)), 20.0);
}

TEST(Attitude, HeadingSigmaMatchesANumericalJacobian) {
  // sigma^2 = J P J^T with J = d(heading)/dT: check J against central differences by
  // feeding a covariance that picks one axis at a time.
  Rng rng(611);
  for (int i = 0; i < 200; ++i) {
    const EulerZYX e = random_euler(rng, 80.0);
    const Mat3 C = C_nav_body_from_euler(e);
    const Vec3 T = C.transpose() * field_nav_uT();
    const Tilt tilt = tilt_from_gravity(gravity_body(C));
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-5;
      Vec3 dT = Vec3::Zero();
      dT[k] = h;
      const double numeric = wrap_pi(magnetic_heading(T + dT, tilt) - magnetic_heading(T - dT, tilt)) / (2 * h);
      Mat3 cov = Mat3::Zero();
      cov(k, k) = 1.0;
      EXPECT_NEAR(heading_sigma(T, tilt, cov, gravity_body(C), Mat3::Zero()), std::abs(numeric), 1e-7) << i << " axis " << k;
    }
  }
}

TEST(Attitude, HeadingSigmaOfGravityMatchesTheTwistOfANumericalAttitude) {
  // The heading error that matters is the twist about the vertical of C_est C_true^T
  // (metrics.hpp). Tilting G alone changes the estimated attitude; its twist per unit
  // change of G, along each axis, must be what J_G = -(T . G / |G|^2) J says.
  Rng rng(612);
  for (int i = 0; i < 200; ++i) {
    const EulerZYX e = random_euler(rng, 75.0);
    const Mat3 C = C_nav_body_from_euler(e);
    const Vec3 T = C.transpose() * field_nav_uT();
    const Vec3 G = gravity_body(C);
    const Mat3 C0 = C_nav_body_from_euler(attitude_from_vectors(G, Mat3::Zero(), T, Mat3::Zero(), T, 0.0, 1.0).euler);
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-4;
      Vec3 dG = Vec3::Zero();
      dG[k] = h;
      auto twist = [&](const Vec3& g) {
        const Mat3 Ck = C_nav_body_from_euler(attitude_from_vectors(g, Mat3::Zero(), T, Mat3::Zero(), T, 0.0, 1.0).euler);
        return twist_about_nav_down(Ck * C0.transpose());
      };
      const double numeric = (twist(G + dG) - twist(G - dG)) / (2 * h);
      Mat3 cov = Mat3::Zero();
      cov(k, k) = 1.0;
      EXPECT_NEAR(heading_sigma(T, tilt_from_gravity(G), Mat3::Zero(), G, cov), std::abs(numeric), 2e-6)
          << i << " axis " << k;
    }
  }
}

TEST(Attitude, HeadingSigmaAddsTheSitesDeclinationSigmaButTheFallbackIgnoresIt) {
  const Mat3 C = C_nav_body_from_euler({rad(30.0), rad(10.0), rad(-5.0)});
  const Vec3 T = C.transpose() * field_nav_uT();
  const Vec3 G = gravity_body(C);
  const AttitudeEstimate plain = attitude_from_vectors(G, Mat3::Zero(), T, Mat3::Identity() * 0.01, T, 0.0, rad(2.0));
  const AttitudeEstimate site = attitude_from_vectors(G, Mat3::Zero(), T, Mat3::Identity() * 0.01, T, 0.0, rad(2.0), rad(3.0));
  EXPECT_NEAR(site.heading_sigma_rad, std::hypot(plain.heading_sigma_rad, rad(3.0)), 1e-15);
  EXPECT_EQ(site.heading_field_sigma_rad, plain.heading_field_sigma_rad);
  EXPECT_TRUE(site.fused_uses_filter);
  // A tilt uncertainty raises the heading sigma, not the fallback test (both headings share G).
  const AttitudeEstimate tilted = attitude_from_vectors(G, Mat3::Identity() * 0.1, T, Mat3::Identity() * 0.01, T, 0.0, rad(2.0));
  EXPECT_GT(tilted.heading_sigma_rad, 2.0 * plain.heading_sigma_rad);
  EXPECT_EQ(tilted.heading_field_sigma_rad, plain.heading_field_sigma_rad);
  EXPECT_TRUE(tilted.fused_uses_filter);
}

TEST(Attitude, FusedHeadingFallsBackWhileTheFilterIsUnsure) {
  const Mat3 C = C_nav_body_from_euler({rad(30.0), rad(10.0), rad(-5.0)});
  const Vec3 T = C.transpose() * field_nav_uT();
  const Vec3 raw = T + Vec3(15.0, -10.0, 25.0);
  const Vec3 G = gravity_body(C);
  const AttitudeEstimate sure = attitude_from_vectors(G, Mat3::Zero(), T, Mat3::Identity() * 0.01, raw, 0.0, rad(2.0));
  EXPECT_TRUE(sure.fused_uses_filter);
  EXPECT_EQ(sure.heading_fused_rad, sure.euler.yaw_rad);
  EXPECT_LT(sure.heading_sigma_rad, rad(1.0));
  const AttitudeEstimate unsure = attitude_from_vectors(G, Mat3::Zero(), T, Mat3::Identity() * 100.0, raw, 0.0, rad(2.0));
  EXPECT_FALSE(unsure.fused_uses_filter);
  EXPECT_EQ(unsure.heading_fused_rad, unsure.heading_raw_rad);
  EXPECT_GT(unsure.heading_sigma_rad, rad(2.0));
}

}  // namespace
}  // namespace magcone
