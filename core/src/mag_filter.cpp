// Magnetometer filter [T; dT] with block-structured Phi and H (mag_filter.hpp).
#include "magcone/mag_filter.hpp"

#include <Eigen/Eigenvalues>

namespace magcone {

using state::kEarthField;
using state::kHardIron;

Mat3 body_vector_transition(const Vec3& gyro_body_rad_s, double dt_s, Propagation form) {
  const Vec3 theta = gyro_body_rad_s * dt_s;
  if (form == Propagation::kFirstOrder) return Mat3::Identity() - skew(theta);
  return rotation_from_rotvec(-theta);
}

MagFilter::MagFilter(const MagFilterSettings& settings, double field_aid_magnitude_uT)
    : settings_(settings), aid_B_uT_(field_aid_magnitude_uT) {
  reset();
}

void MagFilter::set_settings(const MagFilterSettings& settings, double field_aid_magnitude_uT) {
  settings_ = settings;
  aid_B_uT_ = field_aid_magnitude_uT;
}

void MagFilter::reset() {
  x_.setZero();
  P_ = StateMat::Identity() * (settings_.p0_range_uT * settings_.p0_range_uT);
  A_.setIdentity();
  K_.setZero();
  innovation_uT_.setZero();
  S_.setIdentity();
  aid_innovation_uT_ = 0.0;
}

void MagFilter::predict(const Mat3& A) {
  A_ = A;
  auto T = x_.segment<3>(kEarthField);
  T = (A * T).eval();
  // P = Phi P Phi^T + Gamma Q Gamma^T with Phi = diag(A, E):
  //   P_TT <- A P_TT A^T + Q,  P_Td <- A P_Td,  P_dT <- P_Td^T,  P_dd unchanged.
  const Mat3 P_TT = A * P_.block<3, 3>(kEarthField, kEarthField) * A.transpose();
  const Mat3 P_Td = A * P_.block<3, 3>(kEarthField, kHardIron);
  P_.block<3, 3>(kEarthField, kEarthField) = 0.5 * (P_TT + P_TT.transpose()) + settings_.q_uT2 * Mat3::Identity();
  P_.block<3, 3>(kEarthField, kHardIron) = P_Td;
  P_.block<3, 3>(kHardIron, kEarthField) = P_Td.transpose();
}

namespace {

// Inverse of a symmetric 3x3 matrix by its adjugate: one division and no square roots,
// where a Cholesky factor would chain three of each. S >= R = r^2 E keeps it well posed.
Mat3 symmetric_inverse3(const Mat3& S) {
  const double c00 = S(1, 1) * S(2, 2) - S(1, 2) * S(1, 2);
  const double c01 = S(0, 2) * S(1, 2) - S(0, 1) * S(2, 2);
  const double c02 = S(0, 1) * S(1, 2) - S(0, 2) * S(1, 1);
  const double c11 = S(0, 0) * S(2, 2) - S(0, 2) * S(0, 2);
  const double c12 = S(0, 1) * S(0, 2) - S(0, 0) * S(1, 2);
  const double c22 = S(0, 0) * S(1, 1) - S(0, 1) * S(0, 1);
  const double inv_det = 1.0 / (S(0, 0) * c00 + S(0, 1) * c01 + S(0, 2) * c02);
  Mat3 inv;
  inv << c00, c01, c02, c01, c11, c12, c02, c12, c22;
  return inv * inv_det;
}

}  // namespace

void MagFilter::update(const Vec3& mag_body_uT) {
  // With H = [E E]:  M = P H^T = P_left + P_right (6x3),  H P H^T = M_top + M_bottom.
  const GainMat M = P_.leftCols<3>() + P_.rightCols<3>();
  S_ = M.topRows<3>() + M.bottomRows<3>();
  S_.diagonal().array() += settings_.r_uT * settings_.r_uT;
  K_ = M * symmetric_inverse3(S_);
  innovation_uT_ = mag_body_uT - (x_.segment<3>(kEarthField) + x_.segment<3>(kHardIron));
  x_ += K_ * innovation_uT_;
  // P -= K M^T (= M S^-1 M^T): one triangle computed and mirrored, so P stays symmetric.
  for (int c = 0; c < state::kSize; ++c) {
    for (int r = c; r < state::kSize; ++r) {
      const double v = P_(r, c) - (K_(r, 0) * M(c, 0) + K_(r, 1) * M(c, 1) + K_(r, 2) * M(c, 2));
      P_(r, c) = v;
      P_(c, r) = v;
    }
  }
}

bool MagFilter::field_aid_ready() const {
  if (!settings_.field_aid.enabled) return false;
  Eigen::SelfAdjointEigenSolver<Mat3> eig;
  eig.computeDirect(P_.block<3, 3>(kEarthField, kEarthField), Eigen::EigenvaluesOnly);
  const double gate = settings_.field_aid.gate_uT;
  return eig.eigenvalues()[1] <= gate * gate;  // ascending: [1] is the second largest
}

bool MagFilter::align_with_field_map(const Vec3& down_body, double inclination_rad) {
  Eigen::SelfAdjointEigenSolver<Mat3> eig;
  eig.computeDirect(P_.block<3, 3>(kEarthField, kEarthField));
  const Vec3 u = eig.eigenvectors().col(2);  // weakest direction
  const double sigma_perp_uT = std::sqrt(std::max(0.0, eig.eigenvalues()[1]));
  const Vec3 T = x_.segment<3>(kEarthField);
  const Vec3 T_perp = T - u * u.dot(T);
  const double c2 = aid_B_uT_ * aid_B_uT_ - T_perp.squaredNorm();
  // T_perp longer than the map's B: not yet pinned down (or the map is wrong): wait.
  if (c2 < 0.0) return false;
  const bool settled = sigma_perp_uT < 0.05 * settings_.field_aid.gate_uT;
  const double c = std::sqrt(c2);
  const Vec3 down = down_body.normalized();
  auto sin_dip = [&](double along_u) { return (T_perp + along_u * u).dot(down) / aid_B_uT_; };
  const double target = std::sin(inclination_rad);
  const double miss_pos = std::abs(sin_dip(c) - target), miss_neg = std::abs(sin_dip(-c) - target);
  // The two roots' dips differ by 2 c |u . down| / B; each is uncertain by about
  // sigma_perp / B. Decide when that difference stands out, or once T_perp is settled.
  const bool decisive = std::abs(miss_pos - miss_neg) > 6.0 * sigma_perp_uT / aid_B_uT_;
  if (!decisive && !settled) return false;
  double best_c;
  if (!decisive || std::abs(miss_pos - miss_neg) < 1e-6)  // axis near horizontal: keep the nearer root
    best_c = u.dot(T) >= 0.0 ? c : -c;
  else
    best_c = miss_pos < miss_neg ? c : -c;
  const double shift = best_c - u.dot(T);
  x_.segment<3>(kEarthField) += shift * u;
  x_.segment<3>(kHardIron) -= shift * u;
  return true;
}

bool MagFilter::update_field_magnitude() {
  if (!settings_.field_aid.enabled) return false;
  const Vec3 T = x_.segment<3>(kEarthField);
  const double norm = T.norm();
  if (norm <= 0.0) return false;
  // Scalar EKF update: h = |T|, H_B = [t^T, 0], t = T / |T|.
  const Vec3 t = T / norm;
  const Eigen::Matrix<double, state::kSize, 1> m = P_.leftCols<3>() * t;  // P H_B^T
  const double r2 = settings_.field_aid.sigma_uT * settings_.field_aid.sigma_uT;
  const double s = t.dot(m.segment<3>(kEarthField)) + r2;
  const StateVec k = m / s;
  aid_innovation_uT_ = aid_B_uT_ - norm;
  x_ += k * aid_innovation_uT_;
  // Joseph form for a scalar measurement: P - k m^T - m k^T + s k k^T.
  StateMat P = P_ - k * m.transpose() - m * k.transpose() + s * (k * k.transpose());
  P_ = 0.5 * (P + P.transpose());
  return true;
}

Vec3 MagFilter::earth_field_3sigma_uT() const {
  return 3.0 * P_.diagonal().segment<3>(kEarthField).cwiseMax(0.0).cwiseSqrt();
}

Vec3 MagFilter::hard_iron_3sigma_uT() const {
  return 3.0 * P_.diagonal().segment<3>(kHardIron).cwiseMax(0.0).cwiseSqrt();
}

StateMat MagFilter::Phi() const {
  StateMat Phi = StateMat::Identity();
  Phi.block<3, 3>(kEarthField, kEarthField) = A_;
  return Phi;
}

}  // namespace magcone
