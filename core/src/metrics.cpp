// Error metrics (metrics.hpp).
#include "magcone/metrics.hpp"

#include <Eigen/Cholesky>

namespace magcone {

double heading_error(const EulerZYX& est, const Mat3& C_true) {
  return twist_about_nav_down(C_nav_body_from_euler(est) * C_true.transpose());
}

AttitudeErrors attitude_errors(const EulerZYX& est, double heading_raw_rad, const Vec3& gravity_est_body,
                               const Mat3& C_true) {
  const EulerZYX truth = euler_from_C_nav_body(C_true);
  AttitudeErrors e;
  e.heading_rad = heading_error(est, C_true);
  e.heading_raw_rad = heading_error({heading_raw_rad, est.pitch_rad, est.roll_rad}, C_true);
  e.pitch_rad = wrap_pi(est.pitch_rad - truth.pitch_rad);
  e.roll_rad = wrap_pi(est.roll_rad - truth.roll_rad);
  e.tilt_rad = angle_between(gravity_est_body, C_true.transpose() * Vec3::UnitZ());
  return e;
}

double nees(const StateVec& error, const StateMat& P) {
  const Eigen::LLT<StateMat> llt(P);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  return error.dot(llt.solve(error));
}

}  // namespace magcone
