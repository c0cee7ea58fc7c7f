// Frame conventions: Euler ZYX <-> C_nav_body, Rodrigues rotations, skew, wrap_pi, twist, field angles, sin_cos;
// the written-out 3x3 products (small_products.hpp) against Eigen's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "magcone/conventions.hpp"
#include "magcone/rng.hpp"
#include "magcone/small_products.hpp"

namespace magcone {
namespace {

Mat3 Rz(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }

Vec3 random_unit(Rng& rng) {
  Vec3 v = rng.normal3(1.0);
  while (v.norm() < 1e-6) v = rng.normal3(1.0);
  return v.normalized();
}

Mat3 angle_axis_reference(const Vec3& rotvec) {
  const double angle = rotvec.norm();
  if (angle == 0.0) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, rotvec / angle).toRotationMatrix();
}

TEST(Conventions, EulerRoundTripOverRandomAttitudes) {
  Rng rng(101);
  for (int i = 0; i < 5000; ++i) {
    const EulerZYX e{rng.uniform(-kPi, kPi), rad(rng.uniform(-89.0, 89.0)), rng.uniform(-kPi, kPi)};
    const Mat3 C = C_nav_body_from_euler(e);
    const EulerZYX back = euler_from_C_nav_body(C);
    EXPECT_NEAR(wrap_pi(back.yaw_rad - e.yaw_rad), 0.0, 1e-11) << i;
    EXPECT_NEAR(back.pitch_rad - e.pitch_rad, 0.0, 1e-11) << i;
    EXPECT_NEAR(wrap_pi(back.roll_rad - e.roll_rad), 0.0, 1e-11) << i;
    // And the matrix is Rz * Ry * Rx as documented.
    const Mat3 ref = (Eigen::AngleAxisd(e.yaw_rad, Vec3::UnitZ()) * Eigen::AngleAxisd(e.pitch_rad, Vec3::UnitY()) *
                      Eigen::AngleAxisd(e.roll_rad, Vec3::UnitX()))
                         .toRotationMatrix();
    EXPECT_LT((C - ref).cwiseAbs().maxCoeff(), 1e-14) << i;
  }
}

TEST(Conventions, YawNinetyPutsNoseEast) {
  const Mat3 C = C_nav_body_from_euler({rad(90.0), 0.0, 0.0});
  const Vec3 nose_nav = C * Vec3::UnitX();
  EXPECT_LT((nose_nav - Vec3(0.0, 1.0, 0.0)).norm(), 1e-15);
  // The right wing then points south.
  EXPECT_LT((C * Vec3::UnitY() - Vec3(-1.0, 0.0, 0.0)).norm(), 1e-15);
}

TEST(Conventions, PositivePitchLiftsTheNose) {
  const Vec3 nose_nav = C_nav_body_from_euler({0.0, rad(30.0), 0.0}) * Vec3::UnitX();
  EXPECT_NEAR(nose_nav.x(), std::cos(rad(30.0)), 1e-15);
  EXPECT_NEAR(nose_nav.y(), 0.0, 1e-15);
  EXPECT_NEAR(nose_nav.z(), -0.5, 1e-15);  // nav z is down: negative z is up
}

TEST(Conventions, PositiveRollPutsRightWingDown) {
  const Vec3 wing_nav = C_nav_body_from_euler({0.0, 0.0, rad(30.0)}) * Vec3::UnitY();
  EXPECT_NEAR(wing_nav.x(), 0.0, 1e-15);
  EXPECT_NEAR(wing_nav.y(), std::cos(rad(30.0)), 1e-15);
  EXPECT_NEAR(wing_nav.z(), 0.5, 1e-15);  // positive nav z: down
}

TEST(Conventions, RotvecRoundTripOverRandomAngles) {
  Rng rng(102);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 v = random_unit(rng) * rng.uniform(1e-3, kPi - 1e-3);
    const Vec3 back = rotvec_from_rotation(rotation_from_rotvec(v));
    EXPECT_LT((back - v).norm(), 1e-12 * v.norm() + 1e-14) << i;
  }
}

TEST(Conventions, RotvecRoundTripTinyAngle) {
  Rng rng(103);
  for (int i = 0; i < 100; ++i) {
    const Vec3 v = random_unit(rng) * 1e-9;
    const Mat3 R = rotation_from_rotvec(v);
    // To first order R = E + [v x]; the off-diagonal part must not be lost in round-off.
    EXPECT_LT((R - Mat3::Identity() - skew(v)).cwiseAbs().maxCoeff(), 1e-17);
    const Vec3 back = rotvec_from_rotation(R);
    EXPECT_LT((back - v).norm(), 1e-9 * v.norm()) << i;
  }
  EXPECT_EQ((rotation_from_rotvec(Vec3::Zero()) - Mat3::Identity()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(rotvec_from_rotation(Mat3::Identity()).norm(), 0.0);
}

TEST(Conventions, RotvecSeriesSwitchIsContinuous) {
  // Below |v| = 0.05 rad the coefficients come from a Taylor series, above from sin/cos.
  // Both sides must match the closed form (Eigen::AngleAxisd) to round-off, so the jump
  // across the switch is what the angle change itself gives.
  Rng rng(104);
  for (int i = 0; i < 50; ++i) {
    const Vec3 axis = random_unit(rng);
    const Vec3 below = axis * 0.0499999, above = axis * 0.0500001;
    const Mat3 R_below = rotation_from_rotvec(below), R_above = rotation_from_rotvec(above);
    const Mat3 ref_below = angle_axis_reference(below), ref_above = angle_axis_reference(above);
    EXPECT_LT((R_below - ref_below).cwiseAbs().maxCoeff(), 1e-15) << i;
    EXPECT_LT((R_above - ref_above).cwiseAbs().maxCoeff(), 1e-15) << i;
    EXPECT_LT(((R_above - R_below) - (ref_above - ref_below)).cwiseAbs().maxCoeff(), 1e-15) << i;
    // Exactly at the switch as well.
    EXPECT_LT((rotation_from_rotvec(axis * 0.05) - angle_axis_reference(axis * 0.05)).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(Conventions, RotvecRoundTripNearPi) {
  Rng rng(105);
  for (int i = 0; i < 100; ++i) {
    const Vec3 axis = random_unit(rng);
    const Vec3 v = axis * (kPi - 1e-6);
    const Vec3 back = rotvec_from_rotation(rotation_from_rotvec(v));
    EXPECT_LT((back - v).norm(), 1e-9) << i;
    // Exactly pi: v and -v are the same rotation, either answer is right.
    const Vec3 w = axis * kPi;
    const Vec3 back_pi = rotvec_from_rotation(rotation_from_rotvec(w));
    EXPECT_LT(std::min((back_pi - w).norm(), (back_pi + w).norm()), 1e-7) << i;
  }
}

TEST(Conventions, RotationFromRotvecIsProperOrthonormal) {
  Rng rng(106);
  for (int i = 0; i < 2000; ++i) {
    // Angles from tiny up to several turns (the rotation wraps, Rodrigues stays exact).
    const double angle = std::pow(10.0, rng.uniform(-8.0, 1.3));
    const Mat3 R = rotation_from_rotvec(random_unit(rng) * angle);
    EXPECT_LT((R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff(), 2e-15) << angle;
    EXPECT_NEAR(R.determinant(), 1.0, 2e-15) << angle;
  }
}

TEST(Conventions, RotationFromRotvecMatchesEigenAngleAxis) {
  Rng rng(107);
  for (int i = 0; i < 2000; ++i) {
    const double angle = std::pow(10.0, rng.uniform(-6.0, 1.0));
    const Vec3 v = random_unit(rng) * angle;
    EXPECT_LT((rotation_from_rotvec(v) - angle_axis_reference(v)).cwiseAbs().maxCoeff(), 2e-15) << angle;
  }
  // The sense of rotation: +90 deg about z takes x to y.
  EXPECT_LT((rotation_from_rotvec(Vec3(0.0, 0.0, kPi / 2)) * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-15);
}

TEST(Conventions, SkewIsTheCrossProduct) {
  Rng rng(108);
  for (int i = 0; i < 200; ++i) {
    const Vec3 v = rng.normal3(3.0), u = rng.normal3(2.0);
    EXPECT_LT((skew(v) * u - v.cross(u)).norm(), 1e-14);
    EXPECT_EQ((skew(v).transpose() + skew(v)).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(Conventions, WrapPi) {
  EXPECT_DOUBLE_EQ(wrap_pi(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_pi(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_pi(-kPi), kPi);  // the interval is (-pi, pi]
  EXPECT_NEAR(wrap_pi(3.0 * kPi / 2.0), -kPi / 2.0, 1e-15);
  EXPECT_NEAR(wrap_pi(-3.0 * kPi / 2.0), kPi / 2.0, 1e-15);
  EXPECT_NEAR(wrap_pi(0.5 + 20.0 * kPi), 0.5, 1e-13);
  EXPECT_NEAR(wrap_pi(-0.5 - 20.0 * kPi), -0.5, 1e-13);
  Rng rng(109);
  for (int i = 0; i < 1000; ++i) {
    const double a = rng.uniform(-100.0, 100.0);
    const double w = wrap_pi(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    const double turns = (a - w) / (2.0 * kPi);
    EXPECT_NEAR(turns, std::round(turns), 1e-12);
  }
}

// sin_cos is std::sin and std::cos bit for bit (under Emscripten musl's sincos): the series
// the simulation draws and every attitude built from angles stay what they were.
TEST(Conventions, SinCosIsTheLibrarysSinAndCos) {
  auto same = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  std::vector<double> angles = {0.0, -0.0, 1e-300, 0.7853981633974483, 0.7853981633974484, kPi / 2.0, kPi, 2.0 * kPi,
                                -kPi, 1e6, -1e22, 1e300, std::numeric_limits<double>::denorm_min(),
                                std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                                std::numeric_limits<double>::quiet_NaN()};
  Rng rng(23);
  for (int i = 0; i < 20000; ++i) angles.push_back(rng.uniform(-10.0, 10.0));
  for (int i = 0; i < 20000; ++i) angles.push_back(rng.uniform(-1e6, 1e6));
  for (int i = 0; i < 2000; ++i) angles.push_back(std::ldexp(rng.uniform(-1.0, 1.0), static_cast<int>(rng.uniform(-60.0, 1000.0))));
  int differ = 0;
  for (const double a : angles) {
    const SinCos sc = sin_cos(a);
    const double s = std::sin(a), c = std::cos(a);
    if (std::isnan(a) ? !(std::isnan(sc.sin) && std::isnan(sc.cos)) : !(same(sc.sin, s) && same(sc.cos, c))) ++differ;
  }
  EXPECT_EQ(differ, 0) << "of " << angles.size() << " angles";
}

TEST(Conventions, TwistAboutNavDownIsTheYawDifference) {
  Rng rng(110);
  for (int i = 0; i < 1000; ++i) {
    const double pitch = rad(rng.uniform(-89.0, 89.0)), roll = rng.uniform(-kPi, kPi);
    const double yaw_true = rng.uniform(-kPi, kPi), yaw_est = rng.uniform(-kPi, kPi);
    const Mat3 C_true = C_nav_body_from_euler({yaw_true, pitch, roll});
    const Mat3 C_est = C_nav_body_from_euler({yaw_est, pitch, roll});
    const double twist = twist_about_nav_down(C_est * C_true.transpose());
    EXPECT_NEAR(wrap_pi(twist - wrap_pi(yaw_est - yaw_true)), 0.0, 1e-12) << i;
  }
}

TEST(Conventions, TwistIsWellDefinedAtPitchNinety) {
  // At pitch 90 yaw and roll are degenerate, but a rotation about nav down is still a
  // heading change, and a pure tilt has no twist.
  const Mat3 C_true = C_nav_body_from_euler({0.3, kPi / 2.0, 0.1});
  for (double d : {-2.0, -0.2, 0.0, 0.05, 1.0, 3.0}) {
    EXPECT_NEAR(twist_about_nav_down(Rz(d) * C_true * C_true.transpose()), d, 1e-12) << d;
  }
  const Mat3 tilt = Eigen::AngleAxisd(0.4, Vec3::UnitX()).toRotationMatrix();
  EXPECT_NEAR(twist_about_nav_down(tilt), 0.0, 1e-15);
  EXPECT_NEAR(twist_about_nav_down(Rz(0.25) * tilt), 0.25, 1e-12);
}

TEST(Conventions, FieldNavFromAngles) {
  const double B = 50.0, incl = rad(66.0), decl = rad(10.0);
  const Vec3 f = field_nav_from_angles(B, incl, decl);
  EXPECT_NEAR(f.x(), B * std::cos(incl) * std::cos(decl), 1e-13);
  EXPECT_NEAR(f.y(), B * std::cos(incl) * std::sin(decl), 1e-13);  // east declination: positive east
  EXPECT_NEAR(f.z(), B * std::sin(incl), 1e-13);                   // positive dip: points down
  EXPECT_NEAR(f.norm(), B, 1e-13);
  EXPECT_GT(f.y(), 0.0);
  EXPECT_GT(f.z(), 0.0);
  EXPECT_LT((field_nav_from_angles(40.0, kPi / 2.0, 0.3) - Vec3(0.0, 0.0, 40.0)).norm(), 1e-13);
  EXPECT_LT((field_nav_from_angles(30.0, 0.0, 0.0) - Vec3(30.0, 0.0, 0.0)).norm(), 1e-15);
  EXPECT_LT((field_nav_from_angles(30.0, -kPi / 2.0, 0.0) - Vec3(0.0, 0.0, -30.0)).norm(), 1e-13);
}

TEST(Conventions, AngleBetween) {
  EXPECT_NEAR(angle_between(Vec3::UnitX(), Vec3::UnitY()), kPi / 2.0, 1e-15);
  EXPECT_NEAR(angle_between(Vec3(1, 0, 0), Vec3(-2, 0, 0)), kPi, 1e-15);
  EXPECT_NEAR(angle_between(Vec3(1, 1, 0), Vec3(3, 0, 0)), kPi / 4.0, 1e-15);
  EXPECT_NEAR(angle_between(Vec3(1, 0, 0), Vec3(1, 1e-9, 0)), 1e-9, 1e-22);
}

// The filters' predictions use the written-out products; they must give Eigen's results
// bit for bit (the goldens were made with Eigen's). Their order of summation is that of
// Eigen 3.4 on SSE2; a build without it (Wasm: no vector unit) sums Eigen's way only
// coefficient-wise, and there the two may differ in the last bit.
#if defined(__SSE2__) && !defined(EIGEN_DONT_VECTORIZE)
TEST(Conventions, WrittenOutProductsAreEigensBitForBit) {
  Rng rng(7);
  for (int i = 0; i < 20000; ++i) {
    Mat3 a, p;
    for (int k = 0; k < 9; ++k) {
      a.data()[k] = rng.normal();
      p.data()[k] = 1e3 * rng.normal();
    }
    const Vec3 v = rng.normal3(50.0);
    const Mat3 ab = a * p, apat = a * p * a.transpose();
    const Vec3 av = a * v;
    ASSERT_TRUE(mul3(a, p) == ab) << i;
    ASSERT_TRUE(mul3_a_p_at(a, p) == apat) << i;
    ASSERT_TRUE(mul3(a, v) == av) << i;
    const Mat3 sym = 0.5 * (p + p.transpose()) + a;
    ASSERT_TRUE(symmetrised_plus(p, a) == sym) << i;
  }
}
#endif

}  // namespace
}  // namespace magcone
