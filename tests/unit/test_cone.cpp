// Uncertainty cone (paper's Fig. 1): cone samples, pitch cut, TRIAD attitude, hard-iron shift, analyse_cone.
#include <gtest/gtest.h>

#include <cmath>

#include "magcone/attitude.hpp"
#include "magcone/cone.hpp"
#include "magcone/conventions.hpp"
#include "magcone/rng.hpp"

namespace magcone {
namespace {

constexpr double kDeclination_rad = 0.09;

Vec3 field_nav_uT() { return field_nav_from_angles(50.0, rad(66.0), kDeclination_rad); }
Vec3 gravity_body(const Mat3& C) { return C.transpose() * Vec3(0.0, 0.0, kStandardGravity_m_s2); }

EulerZYX random_euler(Rng& rng, double max_pitch_deg) {
  return {rng.uniform(-kPi, kPi), rad(rng.uniform(-max_pitch_deg, max_pitch_deg)), rng.uniform(-kPi, kPi)};
}

double max_abs(const Mat3& m) { return m.cwiseAbs().maxCoeff(); }

TEST(Cone, EverySampleReproducesTheReadingAndSitsOnTheCone) {
  Rng rng(701);
  const Vec3 T_nav = field_nav_uT();
  const Vec3 t_hat = T_nav.normalized();
  for (int i = 0; i < 50; ++i) {
    const Mat3 C_true = C_nav_body_from_euler(random_euler(rng, 80.0));
    const Vec3 m_body_uT = C_true.transpose() * T_nav + rng.normal3(5.0);  // any reading
    const Vec3 m_hat = m_body_uT.normalized();
    const UncertaintyCone cone = uncertainty_cone(m_body_uT, T_nav, 36);
    ASSERT_EQ(cone.attitudes.size(), 36u);
    ASSERT_EQ(cone.nose_nav.size(), 36u);
    ASSERT_EQ(cone.beta_rad.size(), 36u);
    EXPECT_LT((cone.axis_nav - t_hat).norm(), 1e-15);
    EXPECT_NEAR(cone.half_angle_rad, std::acos(m_hat.x()), 1e-12);
    for (std::size_t k = 0; k < cone.attitudes.size(); ++k) {
      const Mat3& C = cone.attitudes[k];
      EXPECT_LT(max_abs(C.transpose() * C - Mat3::Identity()), 1e-14);
      EXPECT_NEAR(C.determinant(), 1.0, 1e-14);
      EXPECT_LT((C.transpose() * t_hat - m_hat).norm(), 1e-12) << k;  // same body-frame reading
      EXPECT_LT((cone.nose_nav[k] - C.col(0)).norm(), 1e-15);
      EXPECT_NEAR(angle_between(cone.nose_nav[k], cone.axis_nav), cone.half_angle_rad, 1e-12) << k;
      EXPECT_NEAR(cone.beta_rad[k], 2.0 * kPi * k / 36.0, 1e-15);
    }
    // The samples go round the cone: beta = 0 and beta = pi are opposite noses.
    EXPECT_NEAR((cone.nose_nav[0] - cone.nose_nav[18]).norm(), 2.0 * std::sin(cone.half_angle_rad), 1e-12);
  }
}

TEST(Cone, ReadingNearlyOppositeToTheNavFieldIsStillReproduced) {
  // The reference attitude C_0 takes m_hat to t_nav; when the two vectors (in different
  // frames) are nearly opposite, a naive two-vector rotation loses ~eps / (1 + m.t).
  const Vec3 T_nav = field_nav_uT();
  const Vec3 t_hat = T_nav.normalized();
  const Vec3 normal = t_hat.unitOrthogonal();
  for (double d_rad : {0.5, 0.1, 1e-3, 1e-5, 1.5e-6, 1e-7, 1e-12, 0.0}) {
    const Vec3 m_hat = Eigen::AngleAxisd(kPi - d_rad, normal) * t_hat;
    const UncertaintyCone cone = uncertainty_cone(40.0 * m_hat, T_nav, 12);
    for (const Mat3& C : cone.attitudes) {
      EXPECT_LT(max_abs(C.transpose() * C - Mat3::Identity()), 1e-14) << d_rad;
      EXPECT_LT((C.transpose() * t_hat - m_hat).norm(), 1e-13) << d_rad;
    }
    const Mat3 C_beta = cone_attitude(40.0 * m_hat, T_nav, 0.3);
    EXPECT_LT((C_beta.transpose() * t_hat - m_hat).norm(), 1e-13) << d_rad;
  }
}

TEST(Cone, BetaZeroIsTheSmallestRotationFromReadingToField) {
  // beta = 0 is the smallest rotation taking m_hat to t_nav (so the samples move smoothly
  // with the reading): its angle is the angle between them, about m x t.
  Rng rng(706);
  for (int i = 0; i < 500; ++i) {
    const Vec3 m = rng.normal3(30.0), t = rng.normal3(30.0);
    const Vec3 rotvec = rotvec_from_rotation(cone_attitude(m, t, 0.0));
    EXPECT_NEAR(rotvec.norm(), angle_between(m, t), 1e-9) << i;
    EXPECT_LT(angle_between(rotvec, m.cross(t)), 1e-6) << i;
  }
}

TEST(Cone, ConeAttitudeMatchesSamples) {
  const Vec3 T_nav = field_nav_uT();
  const Vec3 m(10.0, -20.0, 40.0);
  const UncertaintyCone cone = uncertainty_cone(m, T_nav, 8);
  for (int k = 0; k < 8; ++k) EXPECT_LT(max_abs(cone_attitude(m, T_nav, cone.beta_rad[k]) - cone.attitudes[k]), 1e-14);
}

TEST(Cone, PitchCutGivesTwoCandidatesOneOfThemTheTruth) {
  Rng rng(702);
  const Vec3 T_nav = field_nav_uT();
  for (int i = 0; i < 500; ++i) {
    const EulerZYX e = random_euler(rng, 80.0);
    const Mat3 C_true = C_nav_body_from_euler(e);
    const Vec3 m_body_uT = C_true.transpose() * T_nav;
    const PitchCandidates c = candidates_with_pitch(m_body_uT, T_nav, e.pitch_rad);
    ASSERT_EQ(c.count, 2) << i;
    double best = 1e9;
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(c.euler[j].pitch_rad, e.pitch_rad, 1e-9) << i;
      EXPECT_NEAR(euler_from_C_nav_body(c.C_nav_body[j]).pitch_rad, e.pitch_rad, 1e-9) << i;
      EXPECT_LT((c.C_nav_body[j].transpose() * T_nav - m_body_uT).norm(), 1e-9 * m_body_uT.norm()) << i;
      EXPECT_LT(max_abs(c.C_nav_body[j] - cone_attitude(m_body_uT, T_nav, c.beta_rad[j])), 1e-12);
      best = std::min(best, max_abs(c.C_nav_body[j] - C_true));
    }
    EXPECT_LT(best, 1e-8) << i;
    // Two different headings (the other candidate is not the truth again).
    EXPECT_GT(max_abs(c.C_nav_body[0] - c.C_nav_body[1]), 1e-6) << i;
  }
}

TEST(Cone, UnreachablePitchGivesNoCandidate) {
  const Vec3 T_nav = field_nav_uT();  // dips 66 deg
  // The nose is 10 deg off the field, so the nose dips between 56 and 76 deg: pitch in [-76, -56].
  const Vec3 m_body_uT = 50.0 * Vec3(std::cos(rad(10.0)), std::sin(rad(10.0)), 0.0);
  EXPECT_EQ(candidates_with_pitch(m_body_uT, T_nav, 0.0).count, 0);
  EXPECT_EQ(candidates_with_pitch(m_body_uT, T_nav, rad(-50.0)).count, 0);
  EXPECT_EQ(candidates_with_pitch(m_body_uT, T_nav, rad(-80.0)).count, 0);
  EXPECT_EQ(candidates_with_pitch(m_body_uT, T_nav, rad(-66.0)).count, 2);
  EXPECT_EQ(candidates_with_pitch(m_body_uT, T_nav, rad(-57.0)).count, 2);
}

TEST(Cone, AttitudeWithGravityReturnsTheTruth) {
  Rng rng(703);
  const Vec3 T_nav = field_nav_uT();
  for (int i = 0; i < 1000; ++i) {
    const Mat3 C_true = C_nav_body_from_euler(random_euler(rng, 85.0));
    const Mat3 C = attitude_with_gravity(C_true.transpose() * T_nav, gravity_body(C_true), T_nav);
    EXPECT_LT(max_abs(C - C_true), 1e-12) << i;
  }
}

TEST(Cone, HardIronMovesTheConeAndTheHeadingLikeTheRawHeading) {
  Rng rng(704);
  const Vec3 T_nav = field_nav_uT();
  const Vec3 hard_iron_uT(15.0, -10.0, 25.0);
  int large = 0;
  for (int i = 0; i < 500; ++i) {
    const EulerZYX e = random_euler(rng, 80.0);
    const Mat3 C_true = C_nav_body_from_euler(e);
    const Vec3 T_body_uT = C_true.transpose() * T_nav;
    const Vec3 raw_uT = T_body_uT + hard_iron_uT;
    const Vec3 G = gravity_body(C_true);
    // The cone moves: its half angle is that of the tilted reading.
    const double half_true = uncertainty_cone(T_body_uT, T_nav, 1).half_angle_rad;
    const double half_raw = uncertainty_cone(raw_uT, T_nav, 1).half_angle_rad;
    EXPECT_NEAR(half_raw, angle_between(raw_uT, Vec3::UnitX()), 1e-12);
    EXPECT_NEAR(half_true, angle_between(T_body_uT, Vec3::UnitX()), 1e-12);
    // The unique attitude keeps the true tilt (gravity is exact) and its heading error is
    // the uncompensated heading error.
    const Mat3 C_raw = attitude_with_gravity(raw_uT, G, T_nav);
    const EulerZYX e_raw = euler_from_C_nav_body(C_raw);
    EXPECT_NEAR(e_raw.pitch_rad, e.pitch_rad, 1e-10) << i;
    EXPECT_NEAR(wrap_pi(e_raw.roll_rad - e.roll_rad), 0.0, 1e-10) << i;
    const double heading_error_cone = wrap_pi(e_raw.yaw_rad - e.yaw_rad);
    const double heading_error_raw = wrap_pi(magnetic_heading(raw_uT, tilt_from_gravity(G)) + kDeclination_rad - e.yaw_rad);
    EXPECT_NEAR(wrap_pi(heading_error_cone - heading_error_raw), 0.0, 1e-10) << i;
    if (std::abs(half_raw - half_true) > rad(1.0) && std::abs(heading_error_raw) > rad(1.0)) ++large;
  }
  EXPECT_GT(large, 400);  // the shift is not a rare effect
}

TEST(Cone, AnalyseConeBundlesTheParts) {
  Rng rng(705);
  const Vec3 T_nav = field_nav_uT();
  for (int i = 0; i < 100; ++i) {
    const EulerZYX e = random_euler(rng, 80.0);
    const Mat3 C_true = C_nav_body_from_euler(e);
    const Vec3 m_body_uT = C_true.transpose() * T_nav;
    const Vec3 G = gravity_body(C_true);
    const ConeAnalysis a = analyse_cone(m_body_uT, G, T_nav, 24);
    const UncertaintyCone cone = uncertainty_cone(m_body_uT, T_nav, 24);
    const PitchCandidates cand = candidates_with_pitch(m_body_uT, T_nav, tilt_from_gravity(G).pitch_rad);
    ASSERT_EQ(a.cone.attitudes.size(), 24u);
    EXPECT_DOUBLE_EQ(a.cone.half_angle_rad, cone.half_angle_rad);
    EXPECT_LT(max_abs(a.cone.attitudes[5] - cone.attitudes[5]), 1e-15);
    ASSERT_EQ(a.candidates.count, cand.count);
    ASSERT_EQ(a.candidates.count, 2);
    for (int j = 0; j < 2; ++j) EXPECT_LT(max_abs(a.candidates.C_nav_body[j] - cand.C_nav_body[j]), 1e-15);
    EXPECT_LT(max_abs(a.unique_C_nav_body - C_true), 1e-12);
    EXPECT_NEAR(wrap_pi(a.unique_euler.yaw_rad - e.yaw_rad), 0.0, 1e-11);
    EXPECT_NEAR(a.unique_euler.pitch_rad, e.pitch_rad, 1e-11);
    // Noise-free: the unique attitude is one of the two pitch candidates.
    EXPECT_LT(std::min(max_abs(a.candidates.C_nav_body[0] - a.unique_C_nav_body),
                       max_abs(a.candidates.C_nav_body[1] - a.unique_C_nav_body)),
              1e-8);
  }
}

}  // namespace
}  // namespace magcone
