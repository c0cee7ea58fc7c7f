// Offline sphere and ellipsoid fits (calibration.hpp): exact recovery on noise-free data,
// stated tolerances with noise (fixed seeds), and clear failures on sets that cannot
// determine the fit (too few, non-finite, one rotation axis, not an ellipsoid).
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/SVD>

#include "magcone/calibration.hpp"
#include "magcone/rng.hpp"
#include "magcone/simulation.hpp"

namespace magcone {
namespace {

const Vec3 kHardIron(15.0, -10.0, 25.0);
constexpr double kField = 50.0;

// Unit vectors uniformly distributed over the sphere.
std::vector<Vec3> directions(int n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Vec3> u;
  for (int i = 0; i < n; ++i) u.push_back(rng.normal3(1.0).normalized());
  return u;
}

// m = S (B u) + h + noise.
std::vector<Vec3> readings(const std::vector<Vec3>& u, const Mat3& S, const Vec3& h, double noise_uT, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Vec3> m;
  for (const Vec3& d : u) m.push_back(S * (kField * d) + h + rng.normal3(noise_uT));
  return m;
}

// Readings of a body spinning about one fixed body axis: the field turns on a circle.
std::vector<Vec3> circle(const Vec3& axis, int n, double noise_uT, std::uint64_t seed) {
  Rng rng(seed);
  const Vec3 T0 = field_nav_from_angles(kField, rad(66.0), 0.0);
  std::vector<Vec3> m;
  for (int i = 0; i < n; ++i)
    m.push_back(rotation_from_rotvec(-axis.normalized() * (2.0 * kPi * i / n)) * T0 + kHardIron + rng.normal3(noise_uT));
  return m;
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

Mat3 symmetric_soft_iron() {
  Mat3 S;
  S << 1.10, 0.05, 0.02,
       0.05, 0.93, -0.04,
       0.02, -0.04, 1.03;
  return S;
}

// ---------------------------------------------------------------------------------------
TEST(CalibrationSphere, RecoversCenterAndRadiusExactlyWithoutNoise) {
  const SphereFit f = fit_sphere(readings(directions(200, 1), Mat3::Identity(), kHardIron, 0.0, 2));
  EXPECT_LT((f.center_uT - kHardIron).norm(), 1e-9);
  EXPECT_NEAR(f.radius_uT, kField, 1e-9);
  EXPECT_LT(f.rms_residual_uT, 1e-9);
  EXPECT_EQ(f.samples, 200u);
  EXPECT_GT(f.spread_ratio, 0.8);  // uniform directions: isotropic spread
}

TEST(CalibrationSphere, FourReadingsInGeneralPositionDetermineTheSphere) {
  const std::vector<Vec3> u{Vec3(1, 1, 1).normalized(), Vec3(1, -1, -1).normalized(), Vec3(-1, 1, -1).normalized(),
                            Vec3(-1, -1, 1).normalized()};
  const SphereFit f = fit_sphere(readings(u, Mat3::Identity(), kHardIron, 0.0, 3));
  EXPECT_LT((f.center_uT - kHardIron).norm(), 1e-9);
  EXPECT_NEAR(f.radius_uT, kField, 1e-9);
}

TEST(CalibrationSphere, NoisyReadingsWithinStatedToleranceAndCovariance) {
  // 2000 readings, 0.3 uT noise: the center's 1-sigma is 0.3 / sqrt(2000 / 3) = 0.012 uT
  // per axis; the tolerance 0.05 uT is four of those.
  const int n = 2000;
  const double noise = 0.3;
  const SphereFit f = fit_sphere(readings(directions(n, 4), Mat3::Identity(), kHardIron, noise, 5));
  const Vec3 err = f.center_uT - kHardIron;
  EXPECT_LT(err.norm(), 0.05);
  EXPECT_NEAR(f.radius_uT, kField, 0.05);
  EXPECT_NEAR(f.rms_residual_uT, noise, 0.03);
  const double expected_var = noise * noise * 3.0 / n;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(f.center_cov_uT2(i, i), expected_var, 0.25 * expected_var);
    EXPECT_LT(std::abs(err(i)), 4.0 * std::sqrt(f.center_cov_uT2(i, i)));
  }
}

TEST(CalibrationSphere, AFortyDegreeCapOfDirectionsIsEnough) {
  // One hemisphere's worth of manoeuvring is not needed: a cap of +-40 deg passes the
  // spread check and still determines the center (exactly, without noise).
  std::vector<Vec3> u;
  for (const Vec3& d : directions(4000, 6))
    if (d.z() > std::cos(rad(40.0))) u.push_back(d);
  ASSERT_GT(u.size(), 200u);
  const SphereFit f = fit_sphere(readings(u, Mat3::Identity(), kHardIron, 0.0, 7));
  EXPECT_LT((f.center_uT - kHardIron).norm(), 1e-9);
  EXPECT_GT(f.spread_ratio, FitOptions{}.min_spread_ratio);
  EXPECT_LT(f.spread_ratio, 0.5);
  // Its center is far less certain along the cap's axis than across it.
  EXPECT_GT(f.center_cov_uT2(2, 2), 3.0 * f.center_cov_uT2(0, 0));
}

TEST(CalibrationSphere, SingleAxisRotationIsDegenerate) {
  const std::string exact = error_of([] { fit_sphere(circle(Vec3::UnitX(), 360, 0.0, 8)); });
  EXPECT_NE(exact.find("do not span enough directions"), std::string::npos) << exact;
  EXPECT_NE(exact.find("plane"), std::string::npos) << exact;
  // With noise the circle's thickness is only the noise: still rejected.
  const std::string noisy = error_of([] { fit_sphere(circle(Vec3(0.3, 1.0, 0.2), 360, 0.3, 9)); });
  EXPECT_NE(noisy.find("do not span enough directions"), std::string::npos) << noisy;
}

TEST(CalibrationSphere, TooFewReadingsThrow) {
  std::vector<Vec3> m = readings(directions(3, 10), Mat3::Identity(), kHardIron, 0.0, 11);
  const std::string msg = error_of([&] { fit_sphere(m); });
  EXPECT_NE(msg.find("at least 4 readings, got 3"), std::string::npos) << msg;
  EXPECT_THROW(fit_sphere({}), std::invalid_argument);
}

TEST(CalibrationSphere, NonFiniteReadingsThrow) {
  std::vector<Vec3> m = readings(directions(50, 12), Mat3::Identity(), kHardIron, 0.0, 13);
  m[17].y() = std::numeric_limits<double>::quiet_NaN();
  const std::string msg = error_of([&] { fit_sphere(m); });
  EXPECT_NE(msg.find("reading 17 is not finite"), std::string::npos) << msg;
  m[17].y() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(fit_sphere(m), std::invalid_argument);
}

TEST(CalibrationSphere, IdenticalOrCollinearReadingsThrow) {
  const std::vector<Vec3> same(10, kHardIron);
  EXPECT_NE(error_of([&] { fit_sphere(same); }).find("do not span enough directions"), std::string::npos);
  std::vector<Vec3> line;
  for (int i = 0; i < 10; ++i) line.push_back(kHardIron + Vec3(1, 2, 3) * i);
  const std::string msg = error_of([&] { fit_sphere(line); });
  EXPECT_NE(msg.find("line"), std::string::npos) << msg;
}

// ---------------------------------------------------------------------------------------
TEST(CalibrationEllipsoid, RecoversSymmetricSoftIronAndHardIronExactly) {
  const Mat3 S = symmetric_soft_iron();
  const std::vector<Vec3> m = readings(directions(300, 20), S, kHardIron, 0.0, 21);
  FitOptions opt;
  opt.target_radius_uT = kField;
  const EllipsoidFit f = fit_ellipsoid(m, opt);
  EXPECT_LT((f.center_uT - kHardIron).norm(), 1e-9);
  EXPECT_LT((f.W - S.inverse()).norm(), 1e-9);  // S symmetric: W = S^-1 exactly
  EXPECT_DOUBLE_EQ(f.radius_uT, kField);
  EXPECT_LT(f.rms_residual_uT, 1e-9);
  EXPECT_EQ(f.samples, 300u);
  // Semi-axes of the raw ellipsoid: B times the singular values of S.
  const Vec3 sv = Eigen::JacobiSVD<Mat3>(S).singularValues();
  EXPECT_LT((f.semi_axes_uT - kField * sv.reverse()).norm(), 1e-9);
}

TEST(CalibrationEllipsoid, DefaultRadiusKeepsTheVolume) {
  const Mat3 S = symmetric_soft_iron();
  const EllipsoidFit f = fit_ellipsoid(readings(directions(300, 22), S, kHardIron, 0.0, 23));
  EXPECT_NEAR(f.W.determinant(), 1.0, 1e-12);
  EXPECT_NEAR(f.radius_uT, kField * std::cbrt(S.determinant()), 1e-9);
  EXPECT_LT((f.W - S.inverse() * f.radius_uT / kField).norm(), 1e-9);
}

TEST(CalibrationEllipsoid, NonSymmetricSoftIronIsRecoveredUpToItsRotation) {
  // Magnitudes cannot see a rotation: S = R P gives the symmetric W = (S S^T)^-1/2 * B, and
  // every corrected reading has the field's magnitude.
  const Mat3 S = Eigen::AngleAxisd(rad(12.0), Vec3(1, 2, 3).normalized()).toRotationMatrix() * symmetric_soft_iron();
  const std::vector<Vec3> m = readings(directions(300, 24), S, kHardIron, 0.0, 25);
  FitOptions opt;
  opt.target_radius_uT = kField;
  const EllipsoidFit f = fit_ellipsoid(m, opt);
  EXPECT_LT((f.center_uT - kHardIron).norm(), 1e-9);
  EXPECT_LT((f.W - f.W.transpose()).norm(), 1e-15);
  EXPECT_LT((f.W * f.W - (S * S.transpose()).inverse()).norm(), 1e-9);
  for (const Vec3& r : m) EXPECT_NEAR(apply(f, r).norm(), kField, 1e-9);
}

TEST(CalibrationEllipsoid, NoisyReadingsWithinStatedTolerance) {
  // 3000 readings, 0.3 uT noise: center within 0.03 uT, W within 0.001 (measured 0.007 uT
  // and 0.0002).
  const Mat3 S = symmetric_soft_iron();
  FitOptions opt;
  opt.target_radius_uT = kField;
  const EllipsoidFit f = fit_ellipsoid(readings(directions(3000, 26), S, kHardIron, 0.3, 27), opt);
  EXPECT_LT((f.center_uT - kHardIron).norm(), 0.03);
  EXPECT_LT((f.W - S.inverse()).cwiseAbs().maxCoeff(), 0.001);
  EXPECT_NEAR(f.rms_residual_uT, 0.3 * (S.inverse().norm() / std::sqrt(3.0)), 0.05);
}

TEST(CalibrationEllipsoid, SphereGivesAScaledIdentity) {
  FitOptions opt;
  opt.target_radius_uT = 40.0;
  const EllipsoidFit f = fit_ellipsoid(readings(directions(100, 28), Mat3::Identity(), kHardIron, 0.0, 29), opt);
  EXPECT_LT((f.W - Mat3::Identity() * 40.0 / kField).norm(), 1e-9);
  EXPECT_LT((f.center_uT - kHardIron).norm(), 1e-9);
}

TEST(CalibrationEllipsoid, RejectsAHyperboloid) {
  // x^2 + y^2 - z^2 = 1 (one sheet): A = diag(3, 3, -3) after the trace normalisation.
  std::vector<Vec3> m;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) {
      const double u = -1.0 + 2.0 * i / 19.0, v = 2.0 * kPi * j / 20.0;
      m.push_back(kField * Vec3(std::cosh(u) * std::cos(v), std::cosh(u) * std::sin(v), std::sinh(u)) + kHardIron);
    }
  const std::string msg = error_of([&] { fit_ellipsoid(m); });
  EXPECT_NE(msg.find("not an ellipsoid"), std::string::npos) << msg;
  // The sphere fit takes any set that spans the directions; it just fits badly.
  EXPECT_GT(fit_sphere(m).rms_residual_uT, 5.0);
}

TEST(CalibrationEllipsoid, TwoSpinAxesFixTheSphereButNotTheEllipsoid) {
  // Spins about x and then z: every quadric "sphere + l (plane_1)(plane_2)" holds both
  // circles, so the 9-parameter design is rank deficient; the 4-parameter sphere is fine.
  std::vector<Vec3> m = circle(Vec3::UnitX(), 90, 0.0, 30);
  const std::vector<Vec3> m2 = circle(Vec3::UnitZ(), 90, 0.0, 31);
  m.insert(m.end(), m2.begin(), m2.end());
  EXPECT_LT((fit_sphere(m).center_uT - kHardIron).norm(), 1e-9);
  const std::string msg = error_of([&] { fit_ellipsoid(m); });
  EXPECT_NE(msg.find("rank deficient"), std::string::npos) << msg;
}

TEST(CalibrationEllipsoid, DegenerateTooFewAndNonFiniteThrow) {
  EXPECT_NE(error_of([] { fit_ellipsoid(circle(Vec3(1, 1, 0), 200, 0.0, 32)); }).find("do not span enough directions"),
            std::string::npos);
  const std::vector<Vec3> eight = readings(directions(8, 33), Mat3::Identity(), kHardIron, 0.0, 34);
  EXPECT_NE(error_of([&] { fit_ellipsoid(eight); }).find("at least 9 readings, got 8"), std::string::npos);
  std::vector<Vec3> m = readings(directions(50, 35), Mat3::Identity(), kHardIron, 0.0, 36);
  m[3].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(error_of([&] { fit_ellipsoid(m); }).find("reading 3 is not finite"), std::string::npos);
}

// ---------------------------------------------------------------------------------------
// On the simulator's tumble: the offline fits recover what the in-flight filter estimates.
std::vector<Vec3> simulated_tumble_readings(const Mat3& soft_iron) {
  Scenario sc;
  sc.duration_s = 20.0;
  sc.seed = 1;
  sc.magnetometer.soft_iron = soft_iron;
  MotionSegment seg;
  seg.type = SegmentType::kTumble;
  seg.rate_deg_s = 40.0;
  seg.rate2_deg_s = 15.0;
  sc.motion.segments = {seg};
  Simulation sim(sc);
  std::vector<Vec3> m;
  while (sim.step())
    if (sim.snapshot().sensors.has_mag) m.push_back(sim.snapshot().sensors.mag_body_uT);
  return m;
}

TEST(CalibrationSimulated, SphereFitOfATumbleFindsTheHardIron) {
  // 2001 readings over 20 s: the center's 1-sigma is about 0.013 uT per axis.
  const SphereFit f = fit_sphere(simulated_tumble_readings(Mat3::Identity()));
  const Vec3 err = f.center_uT - Scenario{}.magnetometer.hard_iron_uT;
  EXPECT_LT(err.norm(), 0.05);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::sqrt(f.center_cov_uT2(i, i)), 0.02);
    EXPECT_LT(std::abs(err(i)), 4.0 * std::sqrt(f.center_cov_uT2(i, i)));
  }
  EXPECT_NEAR(f.radius_uT, Scenario{}.earth_field.magnitude_uT, 0.05);
  EXPECT_NEAR(f.rms_residual_uT, Scenario{}.magnetometer.noise_uT, 0.03);
}

TEST(CalibrationSimulated, EllipsoidFitOfATumbleFindsSoftAndHardIron) {
  const Mat3 S = symmetric_soft_iron();
  FitOptions opt;
  opt.target_radius_uT = Scenario{}.earth_field.magnitude_uT;
  const EllipsoidFit f = fit_ellipsoid(simulated_tumble_readings(S), opt);
  EXPECT_LT((f.center_uT - Scenario{}.magnetometer.hard_iron_uT).norm(), 0.1);
  EXPECT_LT((f.W - S.inverse()).cwiseAbs().maxCoeff(), 0.003);
  // The sphere fit cannot absorb the soft iron: its residual is far above the noise.
  EXPECT_GT(fit_sphere(simulated_tumble_readings(S)).rms_residual_uT, 1.0);
}

}  // namespace
}  // namespace magcone
