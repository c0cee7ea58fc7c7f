// Offline magnetometer calibration over a window of readings m_k (uT), the baselines a user
// would otherwise pick instead of estimating the hard iron in flight:
//   sphere (hard iron only):      |m_k - c| = r, solved linearly as
//                                 m^T m = 2 c^T m + (r^2 - c^T c)  (4 unknowns);
//   ellipsoid (hard + soft iron): m^T A m + b^T m + d = 0, A symmetric with tr(A) = 3 (the
//                                 normalisation that makes a sphere the special case A = E;
//                                 9 unknowns, linear), then c = -A^-1 b / 2 and
//                                 |W (m_k - c)| = radius with W = radius * sqrt(A / k),
//                                 k = c^T A c - d  (W symmetric positive definite).
// Both fits work on readings centred on their mean and scaled by their RMS distance from it,
// so the least-squares matrices are well conditioned at any field strength and offset.
// A set is degenerate when its readings do not span enough directions: the spread along its
// weakest principal direction over that along its strongest (the inverse condition number
// of the centred design, "spread_ratio") is below FitOptions::min_spread_ratio. Readings from
// a rotation about one axis lie on a circle: their out-of-plane spread is only the noise.
// Every failure throws std::invalid_argument with a message saying what is wrong.
#pragma once

#include <cstddef>
#include <vector>

#include "magcone/conventions.hpp"

namespace magcone {

struct FitOptions {
  // Readings whose weakest/strongest principal spread is below this are taken as planar.
  // Noise alone gives about sqrt(2) * noise / radius on a circle (0.01 for 0.3 uT on 40 uT);
  // a 30 deg cap of directions gives about 0.2, a level turn with +-10 deg of tilt 0.1.
  double min_spread_ratio = 0.05;
  // Radius of the corrected readings |W (m - c)| in the ellipsoid fit (e.g. the field
  // magnitude from a geomagnetic model); <= 0: the geometric mean of the semi-axes, so
  // that det W = 1 (the correction reshapes the readings without changing their volume).
  double target_radius_uT = 0.0;
};

struct SphereFit {
  Vec3 center_uT = Vec3::Zero();       // hard-iron estimate
  double radius_uT = 0.0;              // field magnitude as the sensor sees it
  double rms_residual_uT = 0.0;        // RMS of |m_k - c| - r
  // Linearised covariance of the center: rms^2 (sum_k (u_k - u_mean)(u_k - u_mean)^T)^-1,
  // u_k = (m_k - c) / |m_k - c|. Small only when the directions cover the sphere.
  Mat3 center_cov_uT2 = Mat3::Zero();
  double spread_ratio = 0.0;           // weakest / strongest principal spread of the readings
  std::size_t samples = 0;
};

struct EllipsoidFit {
  Vec3 center_uT = Vec3::Zero();       // hard-iron estimate
  Mat3 W = Mat3::Identity();           // soft-iron correction: corrected = W (m - center)
  double radius_uT = 0.0;              // radius of the corrected readings
  double rms_residual_uT = 0.0;        // RMS of |W (m_k - c)| - radius
  Vec3 semi_axes_uT = Vec3::Zero();    // of the raw ellipsoid, ascending
  double spread_ratio = 0.0;
  std::size_t samples = 0;
};

// At least 4 readings; throws std::invalid_argument on too few, non-finite or degenerate sets.
SphereFit fit_sphere(const std::vector<Vec3>& readings_uT, const FitOptions& options = {});

// At least 9 readings; also throws when the fitted quadric is not an ellipsoid.
EllipsoidFit fit_ellipsoid(const std::vector<Vec3>& readings_uT, const FitOptions& options = {});

inline Vec3 apply(const SphereFit& fit, const Vec3& m_uT) { return m_uT - fit.center_uT; }
inline Vec3 apply(const EllipsoidFit& fit, const Vec3& m_uT) { return fit.W * (m_uT - fit.center_uT); }

}  // namespace magcone
