// The paper's magnetometer Kalman filter. State x = [T; dT] (state_layout.hpp), in uT:
//   predict:  x_{i+1} = Phi_i x_i,  Phi_i = [[A_i, 0], [0, E]],
//             A_i = exp(-[w_i x] dt) (exact, Rodrigues) or E - [w_i x] dt (first order),
//             P_{i+1} = Phi_i P_i Phi_i^T + diag(Q_T, q_d dt E),
//             Q_T = q E (process_model constant: the paper) or the Q that the gyro error
//             model implies for T (gyro_errors, process_noise.hpp: perpendicular to T,
//             growing with |T| and the turn); q_d = hard_iron_walk^2 (0 in the paper);
//   update:   y_i = mag_body_uT = H x_i + S_soft T_i + v_i,  H = [E E],  R = (r^2 + (s B)^2) E
//             (s = soft_iron_sigma, B = the map's field: the soft iron's own variance
//             H_s P_ss H_s^T = s^2 |T|^2 E at |T| = B),
//             S = H P H^T + R,  K = P H^T S^-1,  x += K (y - H x),
//             P -= K (P H^T)^T, one triangle computed and mirrored so P stays exactly
//             symmetric (positive definiteness over long runs is tested);
//   soft iron (soft_iron_consider, s > 0): S_soft is one constant matrix, its entries
//             sigma = vec(S_soft) (row by row, P_ss = s^2 E_9) considered, not estimated
//             (Schmidt): C = cov([T; dT], sigma) (6x9) is carried, H_s = E_3 (x) T^T at the
//             predicted T, D = C H_s^T: predict C_T <- A C_T; update M = P H^T + D,
//             S = H M + (H D)^T + R, any gain K: P <- P - K M^T - M K^T + K S K^T
//             (= P - K M^T at K = M S^-1), C <- C - K (H C + s^2 H_s); the |T| = B aid
//             C <- C - k t^T C_T; a gap C_T = 0. Without C, readings that share the same
//             S_soft T would average it out, and P would shrink below the error it leaves;
//   soft iron learnt (soft_iron_estimate, s > 0): T is the field as the magnetometer sees
//             it, T_m = W T with W = E + S_soft (so y = H x + v stays linear), carried by
//             A_m = W A W^-1; sigma = vec(S_soft) estimated from 0, P_ss = s^2 E_9 at the
//             start, R = r^2 E: predict u = W^-1 T_m, T_m <- A_m T_m,
//             F_s = dT_m'/dsigma = (E_3 (x) (A u)^T) - A_m (E_3 (x) u^T),
//             P_TT <- A_m P_TT A_m^T + A_m C_T F_s^T + F_s C_T^T A_m^T + F_s P_ss F_s^T + W Q W^T,
//             P_Td <- A_m P_Td + F_s C_d^T, C_T <- A_m C_T + F_s P_ss (Q from u);
//             update (H C = C_T + C_d): C <- C - K H C, and once learning,
//             K_s = (H C)^T S^-1, sigma += K_s nu, C += (K S - M) K_s^T (0 at the optimal K),
//             P_ss -= K_s H C; the aid takes |u| = B (its Jacobian in T_m and sigma). Until
//             every 3-sigma of T and dT is within soft_iron_learn_after_uT (and again after a
//             gap) K_s = 0: sigma is only considered, as a linearisation at a T still far off
//             would learn a soft iron the readings do not show;
//             NIS = nu^T S^-1 nu with nu = y - H x (chi-square, 3 dof, when consistent);
//   observable_update: after the first reading, nothing is learnt along the directions
//             n_j = [v_j; -u_j] / sqrt 2 the motion has not excited (the observability
//             monitor's directions whose turn is within what the gyro's errors fake: along
//             them only the sum T + dT is seen, the split between T and dT is not):
//             (1) the update leaves the splits alone, a Schmidt "consider" update
//             K' = (E - N N^T) K with N = [n_1 ... n_m] (orthonormal), whose covariance by
//             the Joseph form is exact for that gain, P' = P - K M^T + N (N^T K M^T N) N^T;
//             a correction of the sum along such an axis goes half to T, half to dT, or
//             (unresolved_change_to_field) all of it to T: K' = K - N N^T K + N S^T K with
//             S = [s_1 ... s_m], s_j = [v_j; u_j] / sqrt 2, and P in Joseph form for that gain;
//             (2) the variance of each split n_j given its own sum s_j = [v_j; u_j] / sqrt 2,
//             c = P_nn - P_ns^2 / P_ss, is then kept at least at its value before this
//             update (adding the shortfall times n n^T, which raises c by exactly that; the
//             value before, not after the previous update: in a fast turn the predict rotates
//             T's covariance past the fixed body axis v, and a reference from before it would
//             refill every axis in turn, pumping P up to the prior):
//             gyro noise posing as a turn (it is inside Phi, so the filter takes it for a
//             known rotation) would otherwise tell it a little about the split at every
//             step, directly or by correlating the split with the sum (then T alone along
//             the axis looks known). Refining the sum leaves c alone, adding variance only
//             ever makes P more cautious, and c is never raised above the prior's n^T P0 n.
//             The first reading always takes the full update: the prior's split of the sum
//             (bounded_prior: P0_TT = bound^2/3 E, the covariance of a field of magnitude
//             bound in an unknown direction) is knowledge, not noise;
//   gate (beyond the paper, settings.hpp MagGateSettings): a reading with NIS > nis_gate is
//             not used; failing for change_after_s (less twice the time passing) means
//             the hard iron changed: P_dd +=
//             nu nu^T + change_sigma^2 E and that reading is taken in full (no projection):
//             T, known from before, stays and the step goes into dT;
//   gap (beyond the paper): a predict over more than gap_s (a dropout, an unmeasured turn)
//             sets P_TT to P0_TT and P_Td to 0 (forget_field): T is unknown, dT kept;
// Initial x_0 = 0, P_0 = p0_range^2 E (bounded_prior: P0_TT as above; hard_iron_prior:
// P0_dd = sigma^2 E). Every product uses
// the 3x3 block structure of Phi and H; nothing 6x6 is multiplied densely.
#pragma once

#include <Eigen/Core>

#include <utility>
#include <vector>

#include "magcone/conventions.hpp"
#include "magcone/settings.hpp"
#include "magcone/state_layout.hpp"

namespace magcone {

using StateVec = Eigen::Matrix<double, state::kSize, 1>;
using StateMat = Eigen::Matrix<double, state::kSize, state::kSize>;
using GainMat = Eigen::Matrix<double, state::kSize, 3>;

// A = the transition of a body-frame vector fixed in nav over one gyro step.
Mat3 body_vector_transition(const Vec3& gyro_body_rad_s, double dt_s, Propagation form);

class MagFilter {
 public:
  // field_aid_magnitude_uT: B used by the |T| = B aid (ignored when the aid is off).
  MagFilter(const MagFilterSettings& settings, double field_aid_magnitude_uT);

  void reset();
  // A calibration claim (hard_iron_prior_uT > 0) the readings contradict: the filter starts
  // again from the prior that knows nothing of dT (P0_dd = p0_range^2 E), its counts kept;
  // the next reading is split as a first one.
  void release_hard_iron_claim();
  // After an unmeasured turn (a gap, settings().gap_s): P_TT back to the prior's, T's
  // correlation with dT dropped; x and P_dd kept. The next reading puts what it sees of the
  // sum into T, dT being the better known.
  void forget_field();
  // One gyro step: A = body_vector_transition(gyro_body_rad_s, dt_s, propagation); the
  // rate enters the gyro_errors Q.
  void predict(const Mat3& A, const Vec3& gyro_body_rad_s, double dt_s);
  // The directions (unit, orthonormal, [T part; dT part]) the next updates must learn
  // nothing along (used with observable_update); empty: none.
  void set_unresolved_directions(const std::vector<StateVec>& directions);
  // Directions n (unit, [T part; dT part], the weak directions [v; -u] / sqrt 2) whose split
  // the readings cannot pin better than floor_uT2 (the model's errors, which do not average
  // out): after an update that learnt along n, its variance given the sum is raised back to
  // that floor, so P never claims more than the data can show.
  void set_split_floors(const std::vector<std::pair<StateVec, double>>& floors);
  // The variance of the split n given its own sum s = [v; u] / sqrt 2 (n = [v; -u] / sqrt 2).
  double split_variance(const StateVec& n) const;
  // The same under the prior P0.
  double prior_split_variance(const StateVec& n) const;
  void update(const Vec3& mag_body_uT);
  // True once the aid's gate condition holds (see the model above).
  bool field_aid_ready() const;
  // Moves T along its weakest direction u to the root of |T| = B whose dip angle, with
  // down_body the unit down direction in body axes, is nearest inclination_rad; dT moves
  // the opposite way so the predicted reading is unchanged. Returns false (and changes
  // nothing) while the choice is not yet safe: |T_perp| above B (not yet pinned down, or a
  // wrong map), or the two roots' dips closer than six times their uncertainty, unless
  // T_perp is already known to 5 % of the gate (then the root nearer the estimate is kept).
  bool align_with_field_map(const Vec3& down_body, double inclination_rad);
  // |T| = B pseudo-measurement (EKF step). Returns whether it was applied.
  bool update_field_magnitude();

  const StateVec& x() const { return x_; }
  const StateMat& P() const { return P_; }
  // cov([T; dT], vec(S_soft)) of the considered soft iron (zero unless it is considered).
  const Eigen::Matrix<double, state::kSize, 9>& soft_iron_cross_cov() const { return C_; }
  bool considers_soft_iron() const {
    return settings_.soft_iron_consider && !settings_.soft_iron_estimate && settings_.soft_iron_sigma > 0.0;
  }
  bool estimates_soft_iron() const { return settings_.soft_iron_estimate && settings_.soft_iron_sigma > 0.0; }
  // Learning S now (estimates_soft_iron() and T, dT known well enough; see the model above).
  bool learns_soft_iron() const { return soft_iron_learning_; }
  // W = E + S_soft as estimated (E unless estimates_soft_iron()): T = W^-1 T_m is the Earth's
  // field in body axes without the device's soft iron.
  Mat3 soft_iron_W() const;
  const Eigen::Matrix<double, 9, 1>& soft_iron_vec() const { return s_; }
  const Eigen::Matrix<double, 9, 9>& soft_iron_cov() const { return P_ss_; }
  // W^-1 T_m and W^-1 P_TT W^-T (T and P_TT themselves unless S is estimated).
  Vec3 field_without_soft_iron_uT() const;
  Mat3 without_soft_iron(const Mat3& P_TT) const;
  Vec3 earth_field_body_uT() const { return x_.segment<3>(state::kEarthField); }
  Vec3 hard_iron_body_uT() const { return x_.segment<3>(state::kHardIron); }
  // 3-sigma bounds from the diagonal of P.
  Vec3 earth_field_3sigma_uT() const;
  Vec3 hard_iron_3sigma_uT() const;

  // Last step's matrices, for the "inside the filter" lesson.
  StateMat Phi() const;
  const Mat3& A() const { return A_; }
  const GainMat& K() const { return K_; }
  const Vec3& innovation_uT() const { return innovation_uT_; }
  const Mat3& innovation_cov_uT2() const { return S_; }
  double nis() const { return nis_; }                   // of the last update
  const Mat3& Q_T() const { return Q_T_; }              // of the last predict, uT^2
  double correlation_horizon_s() const { return tau_s_; }
  int projected_directions() const { return static_cast<int>(unresolved_.size()); }
  bool projected_last_update() const { return projected_last_; }
  bool first_update_done() const { return first_update_done_; }
  double field_aid_innovation_uT() const { return aid_innovation_uT_; }
  // The gate (settings().gate): the last reading was not used / re-inflated dT; counts.
  bool rejected_last_update() const { return rejected_last_; }
  bool hard_iron_change_last_update() const { return changed_last_; }
  std::size_t rejected_updates() const { return rejected_count_; }
  std::size_t hard_iron_changes() const { return change_count_; }

  const MagFilterSettings& settings() const { return settings_; }
  double measurement_variance_uT2() const;  // R = this times E
  double field_aid_magnitude_uT() const { return aid_B_uT_; }
  // A change of tuning mid-run (the GUI's live settings): x and P are kept, later steps use
  // the new Q, R, propagation form and aid settings. p0_range_uT only matters at reset().
  void set_settings(const MagFilterSettings& settings, double field_aid_magnitude_uT);

 private:
  MagFilterSettings settings_;
  double aid_B_uT_;
  StateVec x_;
  StateMat P_;
  Eigen::Matrix<double, state::kSize, 9> C_;
  Eigen::Matrix<double, 9, 1> s_ = Eigen::Matrix<double, 9, 1>::Zero();  // vec S_soft, row by row
  Eigen::Matrix<double, 9, 9> P_ss_ = Eigen::Matrix<double, 9, 9>::Zero();
  bool soft_iron_learning_ = false;
  void reset_soft_iron();
  Mat3 process_noise(const Vec3& T, const Mat3& P_TT, const Vec3& gyro_body_rad_s, double dt_s);
  void predict_learning_soft_iron(const Mat3& A, const Vec3& gyro_body_rad_s, double dt_s);
  void predict_field(const Mat3& A, const Vec3& gyro_body_rad_s, double dt_s);
  // The learnt soft iron's share of an update with the gain K_ (M = P H^T, S_ before it).
  void update_soft_iron(const GainMat& M);
  bool update_field_magnitude_learning_soft_iron();
  Mat3 A_ = Mat3::Identity();
  GainMat K_ = GainMat::Zero();
  Vec3 innovation_uT_ = Vec3::Zero();
  Mat3 S_ = Mat3::Identity();
  double aid_innovation_uT_ = 0.0;
  double nis_ = 0.0;
  Mat3 Q_T_ = Mat3::Zero();
  double tau_s_ = 0.0;
  double elapsed_s_ = 0.0, since_update_s_ = 0.0, update_interval_s_ = 0.0;
  double tau_root_ = 0.0;  // the correlation horizon's last cube root, where the next one starts
  bool first_update_done_ = false, projected_last_ = false;
  bool rejected_last_ = false, changed_last_ = false;
  double reject_run_s_ = 0.0;
  std::size_t rejected_count_ = 0, change_count_ = 0;
  std::vector<StateVec> unresolved_;  // n_j, orthonormal
  std::vector<std::pair<StateVec, double>> split_floors_;
  StateMat P0_ = StateMat::Zero();
};

}  // namespace magcone
