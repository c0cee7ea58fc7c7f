// Magnetometer filter [T; dT] with block-structured Phi and H (mag_filter.hpp).
#include "magcone/mag_filter.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>

#include "magcone/process_noise.hpp"
#include "magcone/small_products.hpp"

namespace magcone {

using state::kEarthField;
using state::kHardIron;

constexpr double kAcceptWeight = 2.0;

namespace {

// c = P_nn - P_ns^2 / P_ss: the variance of the split n = [v; -u] / sqrt 2 given its own sum
// s = [v; u] / sqrt 2.
StateVec sum_of(const StateVec& n) {
  StateVec sum = n;
  sum.segment<3>(kHardIron) = -n.segment<3>(kHardIron);
  return sum;
}

// By blocks, with n = [p; q] and sum = [p; -q]: a = p^T P_TT p, b = p^T P_Td q, d = q^T P_dd q
// give n^T P n = a + 2b + d, sum^T P sum = a - 2b + d, n^T P sum = a - d (P symmetric).
double split_given_sum(const StateMat& Pm, const StateVec& n) {
  const Vec3 p = n.segment<3>(kEarthField), q = n.segment<3>(kHardIron);
  const double a = p.dot(Pm.block<3, 3>(kEarthField, kEarthField) * p);
  const double b = p.dot(Pm.block<3, 3>(kEarthField, kHardIron) * q);
  const double d = q.dot(Pm.block<3, 3>(kHardIron, kHardIron) * q);
  const double ss = a - 2.0 * b + d, ns = a - d;
  return a + 2.0 * b + d - (ss > 0.0 ? ns * ns / ss : 0.0);
}

// Raises the split variance along each floored direction back to its floor (adding the
// shortfall times n n^T raises c by exactly that).
void raise_to_floors(StateMat& P, const std::vector<std::pair<StateVec, double>>& floors) {
  for (const auto& [n, floor] : floors) {
    const double lost = floor - split_given_sum(P, n);
    if (lost > 0.0) P += lost * (n * n.transpose());
  }
}

using CrossMat = Eigen::Matrix<double, state::kSize, 9>;

// D = C H_s^T with H_s = E_3 (x) T^T: D(r, i) = sum_j C(r, 3 i + j) T_j.
GainMat soft_iron_d(const CrossMat& C, const Vec3& T) {
  GainMat D;
  for (int i = 0; i < 3; ++i) D.col(i) = C.middleCols<3>(3 * i) * T;
  return D;
}

// C <- C - K (H C + s^2 H_s), H = [E E]: the considered entries are not corrected, and the
// gain carries their share of each reading into [T; dT].
void update_cross(CrossMat& C, const GainMat& K, const Vec3& T, double s2) {
  const Eigen::Matrix<double, 3, 9> HC = C.topRows<3>() + C.bottomRows<3>();
  C -= K * HC;
  for (int i = 0; i < 3; ++i) C.middleCols<3>(3 * i) -= (s2 * K.col(i)) * T.transpose();
}

// E_3 (x) v^T: S v = kron_row(v) vec(S), vec row by row.
Eigen::Matrix<double, 3, 9> kron_row(const Vec3& v) {
  Eigen::Matrix<double, 3, 9> H = Eigen::Matrix<double, 3, 9>::Zero();
  for (int i = 0; i < 3; ++i) H.block<1, 3>(i, 3 * i) = v.transpose();
  return H;
}

}  // namespace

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
  const double sigma_before = settings_.soft_iron_sigma;
  const bool considered = considers_soft_iron(), estimated = estimates_soft_iron();
  settings_ = settings;
  aid_B_uT_ = field_aid_magnitude_uT;
  // C belongs to P_ss: a soft iron considered or learnt again, or with another sigma, starts
  // uncorrelated (a C of the old P_ss could leave the joint covariance indefinite).
  if (considers_soft_iron() != considered || estimates_soft_iron() != estimated ||
      settings_.soft_iron_sigma != sigma_before)
    reset_soft_iron();
}

void MagFilter::reset_soft_iron() {
  C_.setZero();
  s_.setZero();
  // A soft iron is symmetric (an induced field, as the ellipsoid fit takes it): S_ij and S_ji
  // are one entry, each of 1-sigma s. An antisymmetric part would be a turn of the
  // magnetometer's axes against the gyro's, which the gyro barely shows and which would turn
  // the heading by as much.
  P_ss_.setZero();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      P_ss_(3 * i + j, 3 * i + j) = 1.0;
      P_ss_(3 * i + j, 3 * j + i) = 1.0;
    }
  P_ss_ *= settings_.soft_iron_sigma * settings_.soft_iron_sigma;
  soft_iron_learning_ = false;
}

Mat3 MagFilter::soft_iron_W() const {
  if (!estimates_soft_iron()) return Mat3::Identity();
  Mat3 W;
  W << s_(0), s_(1), s_(2), s_(3), s_(4), s_(5), s_(6), s_(7), s_(8);
  return W + Mat3::Identity();
}

Vec3 MagFilter::field_without_soft_iron_uT() const {
  const Vec3 T = x_.segment<3>(kEarthField);
  return estimates_soft_iron() ? Vec3(soft_iron_W().inverse() * T) : T;
}

Mat3 MagFilter::without_soft_iron(const Mat3& P_TT) const {
  if (!estimates_soft_iron()) return P_TT;
  const Mat3 Wi = soft_iron_W().inverse();
  return Wi * P_TT * Wi.transpose();
}

void MagFilter::reset() {
  x_.setZero();
  reset_soft_iron();
  P_ = StateMat::Identity() * (settings_.p0_range_uT * settings_.p0_range_uT);
  if (settings_.bounded_prior)
    P_.block<3, 3>(kEarthField, kEarthField) =
        Mat3::Identity() * (settings_.field_bound_uT * settings_.field_bound_uT / 3.0);
  if (settings_.hard_iron_prior_uT > 0.0)
    P_.block<3, 3>(kHardIron, kHardIron) = Mat3::Identity() * (settings_.hard_iron_prior_uT * settings_.hard_iron_prior_uT);
  A_.setIdentity();
  K_.setZero();
  innovation_uT_.setZero();
  S_.setIdentity();
  aid_innovation_uT_ = 0.0;
  nis_ = 0.0;
  Q_T_.setZero();
  tau_s_ = tau_root_ = 0.0;
  elapsed_s_ = since_update_s_ = update_interval_s_ = 0.0;
  first_update_done_ = projected_last_ = false;
  rejected_last_ = changed_last_ = false;
  reject_run_s_ = 0.0;
  rejected_count_ = change_count_ = 0;
  unresolved_.clear();
  split_floors_.clear();
  P0_ = P_;
}

void MagFilter::release_hard_iron_claim() {
  const std::size_t rejected = rejected_count_, changes = change_count_;
  settings_.hard_iron_prior_uT = 0.0;
  reset();
  rejected_count_ = rejected;
  change_count_ = changes;
}

void MagFilter::forget_field() {
  P_.block<3, 3>(kEarthField, kEarthField) = P0_.block<3, 3>(kEarthField, kEarthField);
  P_.block<3, 3>(kEarthField, kHardIron).setZero();
  P_.block<3, 3>(kHardIron, kEarthField).setZero();
  C_.topRows<3>().setZero();
  // Learning S again waits for T to be known again (a linearisation at the prior's T).
  soft_iron_learning_ = false;
}

void MagFilter::set_split_floors(const std::vector<std::pair<StateVec, double>>& floors) { split_floors_ = floors; }

double MagFilter::split_variance(const StateVec& n) const { return split_given_sum(P_, n); }

double MagFilter::prior_split_variance(const StateVec& n) const { return split_given_sum(P0_, n); }

void MagFilter::set_unresolved_directions(const std::vector<StateVec>& directions) {
  unresolved_.clear();
  for (StateVec d : directions) {  // orthonormal as the monitor gives them; made sure
    for (const StateVec& a : unresolved_) d -= a * a.dot(d);
    if (d.norm() > 1e-6) unresolved_.push_back(d.normalized());
  }
}

Mat3 MagFilter::process_noise(const Vec3& T, const Mat3& P_TT, const Vec3& gyro_body_rad_s, double dt_s) {
  if (settings_.process_model == ProcessModel::kConstant) return settings_.q_uT2 * Mat3::Identity();
  // The rate error acts on the T the step starts from (process_noise.hpp).
  const GyroErrorRates rates = gyro_error_rates(settings_.gyro_model, gyro_body_rad_s, elapsed_s_);
  const double dt_meas = update_interval_s_ > 0.0 ? update_interval_s_ : dt_s;
  tau_s_ = magcone::correlation_horizon_s(T, rates.correlated_rad2_s2, std::sqrt(measurement_variance_uT2()), dt_meas,
                                          dt_s, kMaxCorrelationHorizon_s, tau_root_);
  return vector_process_noise(T, P_TT, rotation_error_variance(rates, dt_s, tau_s_));
}

void MagFilter::predict_learning_soft_iron(const Mat3& A, const Vec3& gyro_body_rad_s, double dt_s) {
  const Mat3 W = soft_iron_W(), Wi = W.inverse();
  const Mat3 A_m = W * A * Wi;
  const Vec3 T_m = x_.segment<3>(kEarthField);
  const Vec3 u = Wi * T_m;
  const Mat3 P_TT = P_.block<3, 3>(kEarthField, kEarthField);
  // The gyro's errors turn the field itself, u; the magnetometer sees W times that.
  Q_T_ = W * process_noise(u, Wi * P_TT * Wi.transpose(), gyro_body_rad_s, dt_s) * W.transpose();
  const Eigen::Matrix<double, 3, 9> F_s = kron_row(A * u) - A_m * kron_row(u);
  const Eigen::Matrix<double, 3, 9> C_T = C_.topRows<3>(), C_d = C_.bottomRows<3>();
  const Mat3 cross = A_m * C_T * F_s.transpose();
  const Mat3 P_TT_new = A_m * P_TT * A_m.transpose() + cross + cross.transpose() + F_s * P_ss_ * F_s.transpose();
  const Mat3 P_Td = A_m * P_.block<3, 3>(kEarthField, kHardIron) + F_s * C_d.transpose();
  P_.block<3, 3>(kEarthField, kEarthField) = symmetrised_plus(P_TT_new, Q_T_);
  P_.block<3, 3>(kEarthField, kHardIron) = P_Td;
  P_.block<3, 3>(kHardIron, kEarthField) = P_Td.transpose();
  C_.topRows<3>() = A_m * C_T + F_s * P_ss_;
  x_.segment<3>(kEarthField) = A_m * T_m;
}

void MagFilter::predict(const Mat3& A, const Vec3& gyro_body_rad_s, double dt_s) {
  A_ = A;
  elapsed_s_ += dt_s;
  since_update_s_ += dt_s;
  if (estimates_soft_iron()) {
    predict_learning_soft_iron(A, gyro_body_rad_s, dt_s);
  } else {
    predict_field(A, gyro_body_rad_s, dt_s);
  }
  const double field_walk = settings_.field_walk_uT_sqrt_s;
  if (field_walk > 0.0) P_.diagonal().segment<3>(kEarthField).array() += field_walk * field_walk * dt_s;
  const double walk = settings_.hard_iron_walk_uT_sqrt_s;
  if (walk > 0.0) P_.diagonal().segment<3>(kHardIron).array() += walk * walk * dt_s;
}

void MagFilter::predict_field(const Mat3& A, const Vec3& gyro_body_rad_s, double dt_s) {
  auto T = x_.segment<3>(kEarthField);
  const Mat3 P_TT_prior = P_.block<3, 3>(kEarthField, kEarthField);
  Q_T_ = process_noise(Vec3(T), P_TT_prior, gyro_body_rad_s, dt_s);
  T = mul3(A, Vec3(T));
  // P = Phi P Phi^T + Q with Phi = diag(A, E):
  //   P_TT <- A P_TT A^T + Q_T,  P_Td <- A P_Td,  P_dT <- P_Td^T,  P_dd <- P_dd + q_d dt E.
  const Mat3 P_TT = mul3_a_p_at(A, P_TT_prior);
  const Mat3 P_Td = mul3(A, Mat3(P_.block<3, 3>(kEarthField, kHardIron)));
  P_.block<3, 3>(kEarthField, kEarthField) = symmetrised_plus(P_TT, Q_T_);
  P_.block<3, 3>(kEarthField, kHardIron) = P_Td;
  P_.block<3, 3>(kHardIron, kEarthField) = P_Td.transpose();
  if (considers_soft_iron()) C_.topRows<3>() = A * C_.topRows<3>();
}

void MagFilter::update(const Vec3& mag_body_uT) {
  const double interval_s = since_update_s_;
  if (since_update_s_ > 0.0)
    update_interval_s_ = update_interval_s_ > 0.0 ? 0.9 * update_interval_s_ + 0.1 * since_update_s_ : since_update_s_;
  since_update_s_ = 0.0;
  if (estimates_soft_iron() && first_update_done_ && !soft_iron_learning_) {
    const double bound = settings_.soft_iron_learn_after_uT / 3.0;
    soft_iron_learning_ = P_.diagonal().maxCoeff() <= bound * bound;
  }
  // With H = [E E]:  M = P H^T = P_left + P_right (6x3),  H P H^T = M_top + M_bottom.
  GainMat M;
  Mat3 S_inv;
  const bool consider = considers_soft_iron();
  const Vec3 T_lin = x_.segment<3>(kEarthField);  // where H_s is taken
  const double s2 = settings_.soft_iron_sigma * settings_.soft_iron_sigma;
  auto innovation_covariance = [&] {
    M = P_.leftCols<3>() + P_.rightCols<3>();
    // Entry by entry: M's bottom rows start between its vector stores, and a vector load
    // across two stores waits for both to retire.
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) S_(r, c) = M(r, c) + M(r + 3, c);
    if (consider) {
      // M += D, S = H M + (H D)^T + R: the reading's covariance with [T; dT] through S_soft.
      const GainMat D = soft_iron_d(C_, T_lin);
      M += D;
      const Mat3 HD = D.topRows<3>() + D.bottomRows<3>();
      S_ += HD + HD.transpose();
    }
    // Considered, the soft iron's own variance s^2 |T|^2 is taken at no less than the map's
    // B: never below what the joint covariance with sigma implies, so it stays positive.
    S_.diagonal().array() += consider ? settings_.r_uT * settings_.r_uT + s2 * std::max(aid_B_uT_ * aid_B_uT_, T_lin.squaredNorm())
                                      : measurement_variance_uT2();
    S_inv = symmetric_inverse3(S_);
  };
  innovation_covariance();
  innovation_uT_ = mag_body_uT - (x_.segment<3>(kEarthField) + x_.segment<3>(kHardIron));
  nis_ = innovation_uT_.dot(S_inv * innovation_uT_);
  rejected_last_ = changed_last_ = false;
  const MagGateSettings& gate = settings_.gate;
  if (gate.enabled && first_update_done_) {
    if (nis_ <= gate.nis_gate) {
      // A reading that passes now and then does not end a lasting disturbance: the run
      // shrinks by twice the time accepted, so it grows while over a third are rejected.
      reject_run_s_ = std::max(0.0, reject_run_s_ - kAcceptWeight * interval_s);
    } else {
      reject_run_s_ += interval_s;
      if (reject_run_s_ < gate.change_after_s) {
        rejected_last_ = true;
        ++rejected_count_;
        return;
      }
      // The hard iron has changed: dT's covariance grows by the step the innovation shows
      // (nu nu^T) and change_sigma^2 E, and this reading is taken in full.
      P_.block<3, 3>(kHardIron, kHardIron) += innovation_uT_ * innovation_uT_.transpose() +
                                              Mat3::Identity() * (gate.change_sigma_uT * gate.change_sigma_uT);
      reject_run_s_ = 0.0;
      changed_last_ = true;
      ++change_count_;
      innovation_covariance();
    }
  }
  K_ = M * S_inv;
  projected_last_ = settings_.observable_update && first_update_done_ && !unresolved_.empty() && !changed_last_;
  first_update_done_ = true;
  if (!projected_last_) {
    x_ += K_ * innovation_uT_;
    if (consider) update_cross(C_, K_, T_lin, s2);
    if (estimates_soft_iron()) update_soft_iron(M);
    // P -= K M^T (= M S^-1 M^T): one triangle computed and mirrored, so P stays symmetric.
    for (int c = 0; c < state::kSize; ++c) {
      for (int r = c; r < state::kSize; ++r) {
        const double v = P_(r, c) - (K_(r, 0) * M(c, 0) + K_(r, 1) * M(c, 1) + K_(r, 2) * M(c, 2));
        P_(r, c) = v;
        P_(c, r) = v;
      }
    }
    if (!split_floors_.empty() && !changed_last_) raise_to_floors(P_, split_floors_);
    return;
  }
  // (1) Schmidt update that leaves the splits alone: K' = (E - N N^T) K,
  // P' = P - G + N (N^T G N) N^T with G = K M^T and N = [n_1 ... n_m].
  const int m = static_cast<int>(unresolved_.size());
  Eigen::Matrix<double, state::kSize, Eigen::Dynamic, 0, state::kSize, 3> N(state::kSize, m);
  for (int j = 0; j < m; ++j) N.col(j) = unresolved_[j];
  StateMat P;
  if (!settings_.unresolved_change_to_field) {
    K_ -= N * (N.transpose() * K_);
    const StateMat G = M * S_inv * M.transpose();
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3> NtGN = N.transpose() * G * N;
    P = P_ - G + N * NtGN * N.transpose();
  } else {
    // A change c of the sum along s_j = [v; u] / sqrt 2 goes to T alone: remove the n_j part
    // of the gain and move its s_j part onto n_j too, so that [v; u] c / sqrt 2 becomes
    // [v; -u] c / sqrt 2 + [v; u] c / sqrt 2 = [2 v c / sqrt 2; 0]. The gain is not the
    // optimal one, so P follows it in Joseph form.
    const Eigen::Matrix<double, Eigen::Dynamic, 3, 0, 3, 3> NtK = N.transpose() * K_;
    GainMat K = K_ - N * NtK;
    for (int j = 0; j < m; ++j) {
      const StateVec& n = unresolved_[j];
      K += n * (sum_of(n).transpose() * K_);
    }
    K_ = K;
    if (consider) {
      // P - K M^T - M K^T + K S K^T: Joseph's form with the considered soft iron in M and S.
      const StateMat KMt = K_ * M.transpose();
      P = P_ - KMt - KMt.transpose() + K_ * S_ * K_.transpose();
    } else {
      // (E - K H) P (E - K H)^T + K R K^T with H = [E E].
      Eigen::Matrix<double, state::kSize, state::kSize> IKH = StateMat::Identity();
      IKH.leftCols<3>() -= K_;
      IKH.rightCols<3>() -= K_;
      P = IKH * P_ * IKH.transpose() + measurement_variance_uT2() * (K_ * K_.transpose());
    }
  }
  x_ += K_ * innovation_uT_;
  if (consider) update_cross(C_, K_, T_lin, s2);
  if (estimates_soft_iron()) update_soft_iron(M);
  // (2) No information kept about the split n_j = [v; -u] / sqrt 2 beyond what its own
  // sum s_j = [v; u] / sqrt 2 says: c = P_nn - P_ns^2 / P_ss does not fall below its value
  // before this update (refining the sum leaves c alone).
  for (const StateVec& n : unresolved_) {
    const double c = split_given_sum(P, n);
    // Never beyond the prior's split variance: the restored variance ratchets otherwise.
    // With unresolved_change_to_field, the prior's split given the sum (2 pT pd / (pT +
    // pd)): a calibrated dT's variance stays within its prior however long the motion leaves
    // it unresolved.
    const double prior = settings_.unresolved_change_to_field ? split_given_sum(P0_, n) : n.dot(P0_ * n);
    const double lost = std::min(split_given_sum(P_, n), prior) - c;  // P_: still the prior of this update
    if (lost > 0.0) P += lost * (n * n.transpose());
  }
  raise_to_floors(P, split_floors_);
  P_ = 0.5 * (P + P.transpose());
}

void MagFilter::update_soft_iron(const GainMat& M) {
  // The reading does not see sigma directly (H_s = 0): its covariance with it is H C.
  const Eigen::Matrix<double, 3, 9> HC = C_.topRows<3>() + C_.bottomRows<3>();
  C_ -= K_ * HC;
  if (!soft_iron_learning_) return;
  const Eigen::Matrix<double, 9, 3> K_s = HC.transpose() * symmetric_inverse3(S_);
  s_ += K_s * innovation_uT_;
  // The joint Joseph form's cross block: C - K (H C) - M K_s^T + K S K_s^T.
  C_ += (K_ * S_ - M) * K_s.transpose();
  const Eigen::Matrix<double, 9, 9> P_ss = P_ss_ - K_s * HC;
  P_ss_ = 0.5 * (P_ss + P_ss.transpose());
}

double MagFilter::measurement_variance_uT2() const {
  if (estimates_soft_iron()) return settings_.r_uT * settings_.r_uT;
  const double soft = settings_.soft_iron_sigma * aid_B_uT_;
  return settings_.r_uT * settings_.r_uT + soft * soft;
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
  if (estimates_soft_iron()) return update_field_magnitude_learning_soft_iron();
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
  // |T| = B holds for the field itself: no soft iron in it, C <- C - k H_B C.
  if (considers_soft_iron()) C_ -= k * (t.transpose() * C_.topRows<3>());
  // Joseph form for a scalar measurement: P - k m^T - m k^T + s k k^T.
  StateMat P = P_ - k * m.transpose() - m * k.transpose() + s * (k * k.transpose());
  P_ = 0.5 * (P + P.transpose());
  return true;
}

bool MagFilter::update_field_magnitude_learning_soft_iron() {
  // h = |u|, u = W^-1 T_m: dh/dT_m = t^T W^-1, dh/dsigma = -t^T W^-1 (E_3 (x) u^T).
  const Mat3 Wi = soft_iron_W().inverse();
  const Vec3 u = Wi * x_.segment<3>(kEarthField);
  const double norm = u.norm();
  if (norm <= 0.0) return false;
  const Vec3 t = u / norm;
  const Vec3 h_T = Wi.transpose() * t;
  const Eigen::Matrix<double, 9, 1> h_s = -(kron_row(u).transpose() * h_T);
  // m = cov([T_m; dT], h) and m_s = cov(sigma, h) over the joint [T_m; dT; sigma].
  const StateVec m = P_.leftCols<3>() * h_T + C_ * h_s;
  const Eigen::Matrix<double, 9, 1> m_s = C_.topRows<3>().transpose() * h_T + P_ss_ * h_s;
  const double r2 = settings_.field_aid.sigma_uT * settings_.field_aid.sigma_uT;
  const double s = h_T.dot(m.segment<3>(kEarthField)) + h_s.dot(m_s) + r2;
  const StateVec k = m / s;
  const Eigen::Matrix<double, 9, 1> k_s =
      soft_iron_learning_ ? Eigen::Matrix<double, 9, 1>(m_s / s) : Eigen::Matrix<double, 9, 1>::Zero();
  aid_innovation_uT_ = aid_B_uT_ - norm;
  x_ += k * aid_innovation_uT_;
  s_ += k_s * aid_innovation_uT_;
  // Joseph form for a scalar measurement, block by block: P - k m^T - m k^T + s k k^T.
  const StateMat P = P_ - k * m.transpose() - m * k.transpose() + s * (k * k.transpose());
  P_ = 0.5 * (P + P.transpose());
  C_ += -k * m_s.transpose() - m * k_s.transpose() + s * (k * k_s.transpose());
  const Eigen::Matrix<double, 9, 9> P_ss = P_ss_ - k_s * m_s.transpose() - m_s * k_s.transpose() + s * (k_s * k_s.transpose());
  P_ss_ = 0.5 * (P_ss + P_ss.transpose());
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
