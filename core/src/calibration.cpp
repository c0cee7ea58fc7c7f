// Sphere and ellipsoid fits of magnetometer readings (calibration.hpp).
#include "magcone/calibration.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace magcone {

namespace {

// Never accept less than this spread ratio, whatever the options say: below it the
// out-of-plane spread is round-off and the least-squares solution is arbitrary.
constexpr double kSpreadRatioFloor = 1e-6;
// Column-pivoted QR: |R_nn| / |R_11| below this means a rank-deficient design.
constexpr double kDesignRcondFloor = 1e-10;

std::string num(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

// The readings centred on their mean and scaled by their RMS distance from it, d_k =
// (m_k - mean) / scale, plus the spread check shared by both fits.
struct Normalised {
  Vec3 mean = Vec3::Zero();
  double scale = 1.0;
  std::vector<Vec3> d;
  double spread_ratio = 0.0;
};

Normalised normalise(const std::vector<Vec3>& m, std::size_t min_samples, const char* fit, const FitOptions& opt) {
  const std::string who = std::string(fit) + " fit: ";
  if (m.size() < min_samples)
    throw std::invalid_argument(who + "needs at least " + std::to_string(min_samples) + " readings, got " +
                                std::to_string(m.size()));
  for (std::size_t k = 0; k < m.size(); ++k)
    if (!m[k].allFinite()) throw std::invalid_argument(who + "reading " + std::to_string(k) + " is not finite");
  if (!(opt.min_spread_ratio >= 0.0) || !std::isfinite(opt.target_radius_uT))
    throw std::invalid_argument(who + "min_spread_ratio must be >= 0 and target_radius_uT finite");

  Normalised n;
  for (const Vec3& v : m) n.mean += v;
  n.mean /= static_cast<double>(m.size());
  double sum_sq = 0.0;
  for (const Vec3& v : m) sum_sq += (v - n.mean).squaredNorm();
  n.scale = std::sqrt(sum_sq / static_cast<double>(m.size()));
  if (!(n.scale > 0.0) || n.scale < 1e-12 * std::max(1.0, n.mean.norm()))
    throw std::invalid_argument(who + "all readings are the same: they do not span enough directions");

  n.d.reserve(m.size());
  Mat3 cov = Mat3::Zero();
  for (const Vec3& v : m) {
    n.d.push_back((v - n.mean) / n.scale);
    cov += n.d.back() * n.d.back().transpose();
  }
  cov /= static_cast<double>(m.size());  // trace 1
  // Singular values of the centred design are sqrt(N * eig(cov)): their ratio is the
  // spread of the readings along their weakest principal direction over the strongest.
  const Eigen::SelfAdjointEigenSolver<Mat3> es(cov, Eigen::EigenvaluesOnly);
  const Vec3 ev = es.eigenvalues().cwiseMax(0.0);
  n.spread_ratio = std::sqrt(ev(0) / ev(2));
  const double limit = std::max(opt.min_spread_ratio, kSpreadRatioFloor);
  if (!(n.spread_ratio >= limit))
    throw std::invalid_argument(
        who + "the readings do not span enough directions (weakest/strongest spread " + num(n.spread_ratio) +
        " < " + num(limit) + "): they lie close to a " + (ev(1) / ev(2) < limit * limit ? "line" : "plane") +
        ", as from a rotation about one fixed axis; rotate the sensor about changing axes");
  return n;
}

// Least squares D p = y by column-pivoted QR; throws when D is rank deficient.
Eigen::VectorXd solve_design(const Eigen::MatrixXd& D, const Eigen::VectorXd& y, const char* fit) {
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(D);
  const Eigen::Index n = D.cols();
  const double r11 = std::abs(qr.matrixR()(0, 0));
  const double rnn = std::abs(qr.matrixR()(n - 1, n - 1));
  if (!(rnn > kDesignRcondFloor * r11))
    throw std::invalid_argument(std::string(fit) + " fit: the readings do not span enough directions to determine " +
                                "the fit (design matrix rank deficient, 1/condition " + num(rnn / r11) + ")");
  return qr.solve(y);
}

}  // namespace

SphereFit fit_sphere(const std::vector<Vec3>& readings_uT, const FitOptions& options) {
  const Normalised n = normalise(readings_uT, 4, "sphere", options);
  const auto N = static_cast<Eigen::Index>(n.d.size());

  // |d - c'|^2 = r'^2  <=>  d^T d = [d^T 1] [2 c'; r'^2 - c'^T c'].
  Eigen::MatrixXd D(N, 4);
  Eigen::VectorXd y(N);
  for (Eigen::Index k = 0; k < N; ++k) {
    const Vec3& d = n.d[static_cast<std::size_t>(k)];
    D.row(k) << d.x(), d.y(), d.z(), 1.0;
    y(k) = d.squaredNorm();
  }
  const Eigen::VectorXd p = solve_design(D, y, "sphere");
  const Vec3 c = 0.5 * p.head<3>();
  const double r2 = p(3) + c.squaredNorm();  // = mean |d|^2 + |c|^2 > 0 for centred d
  if (!(r2 > 0.0)) throw std::invalid_argument("sphere fit: no real sphere fits the readings");

  SphereFit fit;
  fit.center_uT = n.mean + n.scale * c;
  fit.radius_uT = n.scale * std::sqrt(r2);
  fit.spread_ratio = n.spread_ratio;
  fit.samples = readings_uT.size();

  double ssr = 0.0;
  Vec3 u_sum = Vec3::Zero();
  Mat3 uu = Mat3::Zero();
  for (const Vec3& m : readings_uT) {
    const Vec3 e = m - fit.center_uT;
    const double len = e.norm();
    ssr += (len - fit.radius_uT) * (len - fit.radius_uT);
    if (len > 0.0) {
      const Vec3 u = e / len;
      u_sum += u;
      uu += u * u.transpose();
    }
  }
  fit.rms_residual_uT = std::sqrt(ssr / static_cast<double>(N));
  // Residual |m - c| - r has Jacobian [-u^T, -1] in (c, r); eliminating r leaves the
  // scatter of the directions about their mean as the information on c.
  const Mat3 S = uu - u_sum * u_sum.transpose() / static_cast<double>(N);
  const double sigma2 = ssr / static_cast<double>(std::max<Eigen::Index>(N - 4, 1));
  fit.center_cov_uT2 = sigma2 * S.ldlt().solve(Mat3::Identity());
  return fit;
}

EllipsoidFit fit_ellipsoid(const std::vector<Vec3>& readings_uT, const FitOptions& options) {
  const Normalised n = normalise(readings_uT, 9, "ellipsoid", options);
  const auto N = static_cast<Eigen::Index>(n.d.size());

  // A = E + [[al, h, g], [h, be, f], [g, f, -al - be]] keeps tr(A) = 3, so
  //   -|d|^2 = al (x^2 - z^2) + be (y^2 - z^2) + 2h xy + 2g xz + 2f yz + b^T d + d0.
  // The traceless forms are closed under rotation and the linear terms absorb any shift,
  // so the fit does not depend on the sensor's axes, offset or scale.
  Eigen::MatrixXd D(N, 9);
  Eigen::VectorXd y(N);
  for (Eigen::Index k = 0; k < N; ++k) {
    const Vec3& d = n.d[static_cast<std::size_t>(k)];
    const double x = d.x(), yy = d.y(), z = d.z();
    D.row(k) << x * x - z * z, yy * yy - z * z, 2.0 * x * yy, 2.0 * x * z, 2.0 * yy * z, x, yy, z, 1.0;
    y(k) = -d.squaredNorm();
  }
  const Eigen::VectorXd p = solve_design(D, y, "ellipsoid");
  Mat3 A;
  A << 1.0 + p(0), p(2), p(3),
       p(2), 1.0 + p(1), p(4),
       p(3), p(4), 1.0 - p(0) - p(1);
  const Vec3 b = p.segment<3>(5);
  const double d0 = p(8);

  const Eigen::SelfAdjointEigenSolver<Mat3> es(A);
  const Vec3 lambda = es.eigenvalues();  // ascending
  if (!(lambda(0) > 1e-9 * lambda(2)))
    throw std::invalid_argument("ellipsoid fit: the fitted quadric is not an ellipsoid (eigenvalues of A " +
                                num(lambda(0)) + ", " + num(lambda(1)) + ", " + num(lambda(2)) +
                                "): the readings cover too little of the sphere of directions, or hold outliers");
  const Vec3 c = -0.5 * es.eigenvectors() * (es.eigenvectors().transpose() * b).cwiseQuotient(lambda);
  const double k = c.dot(A * c) - d0;  // (d - c)^T A (d - c) = k on the ellipsoid
  if (!(k > 0.0)) throw std::invalid_argument("ellipsoid fit: the fitted quadric is an empty (imaginary) ellipsoid");

  EllipsoidFit fit;
  fit.center_uT = n.mean + n.scale * c;
  // In uT: (m - c)^T A / (k s^2) (m - c) = 1, semi-axes s sqrt(k / lambda_i).
  const Vec3 semi = (n.scale * (k / lambda.array()).sqrt()).matrix();
  fit.semi_axes_uT = semi.reverse();  // ascending
  fit.radius_uT = options.target_radius_uT > 0.0 ? options.target_radius_uT : std::cbrt(semi.prod());
  fit.W = es.eigenvectors() * (fit.radius_uT / semi.array()).matrix().asDiagonal() * es.eigenvectors().transpose();
  fit.W = (0.5 * (fit.W + fit.W.transpose())).eval();  // symmetric to the last bit
  fit.spread_ratio = n.spread_ratio;
  fit.samples = readings_uT.size();

  double ssr = 0.0;
  for (const Vec3& m : readings_uT) {
    const double e = (fit.W * (m - fit.center_uT)).norm() - fit.radius_uT;
    ssr += e * e;
  }
  fit.rms_residual_uT = std::sqrt(ssr / static_cast<double>(N));
  return fit;
}

}  // namespace magcone
