// The paper's magnetometer Kalman filter. State x = [T; dT] (state_layout.hpp), in uT:
//   predict:  x_{i+1} = Phi_i x_i,  Phi_i = [[A_i, 0], [0, E]],
//             A_i = exp(-[w_i x] dt) (exact, Rodrigues) or E - [w_i x] dt (first order),
//             P_{i+1} = Phi_i P_i Phi_i^T + Gamma Q Gamma^T,  Gamma = [E; 0],  Q = q E;
//   update:   y_i = mag_body_uT = H x_i + v_i,  H = [E E],  R = r^2 E,
//             S = H P H^T + R,  K = P H^T S^-1,  x += K (y - H x),
//             P -= K (P H^T)^T, one triangle computed and mirrored so P stays exactly
//             symmetric (positive definiteness over long runs is tested);
//   aid:      |T| = B (optional): h(x) = |T|, H_B = [T^T / |T|, 0], R_B = sigma_B^2.
//             Linearised about T, it is started only once T is pinned down in all but its
//             weakest direction u (second eigenvalue of P_TT <= gate^2); before that its
//             information would land in the wrong component and stay there. At the start
//             the component of T along u is set to the root of |T| = B whose dip best
//             matches the known inclination (the sum T + dT along u is kept), as soon as
//             that choice is clear of the estimate's uncertainty.
// Initial x_0 = 0, P_0 = p0_range^2 E. Every product uses the 3x3 block structure of Phi
// and H; nothing 6x6 is multiplied densely.
#pragma once

#include <Eigen/Core>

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
  void predict(const Mat3& A);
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
  double field_aid_innovation_uT() const { return aid_innovation_uT_; }

  const MagFilterSettings& settings() const { return settings_; }
  double field_aid_magnitude_uT() const { return aid_B_uT_; }
  // A change of tuning mid-run (the GUI's live settings): x and P are kept, later steps use
  // the new Q, R, propagation form and aid settings. p0_range_uT only matters at reset().
  void set_settings(const MagFilterSettings& settings, double field_aid_magnitude_uT);

 private:
  MagFilterSettings settings_;
  double aid_B_uT_;
  StateVec x_;
  StateMat P_;
  Mat3 A_ = Mat3::Identity();
  GainMat K_ = GainMat::Zero();
  Vec3 innovation_uT_ = Vec3::Zero();
  Mat3 S_ = Mat3::Identity();
  double aid_innovation_uT_ = 0.0;
};

}  // namespace magcone
