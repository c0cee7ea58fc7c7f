// Gravity channel with a full 3x3 covariance (gravity_filter.hpp).
#include "magcone/gravity_filter.hpp"

#include "magcone/process_noise.hpp"

namespace magcone {

GravityFilter::GravityFilter(const GravityFilterSettings& settings, const MagFilterSettings& filter)
    : settings_(settings), process_model_(filter.process_model), gyro_model_(filter.gyro_model) {
  reset();
}

void GravityFilter::set_filter_settings(const MagFilterSettings& filter) {
  process_model_ = filter.process_model;
  gyro_model_ = filter.gyro_model;
}

void GravityFilter::reset() {
  G_.setZero();
  P_ = Mat3::Identity() * (settings_.p0_range_m_s2 * settings_.p0_range_m_s2);
  elapsed_s_ = since_update_s_ = update_interval_s_ = 0.0;
}

void GravityFilter::predict(const Mat3& A, const Vec3& gyro_body_rad_s, double dt_s) {
  elapsed_s_ += dt_s;
  since_update_s_ += dt_s;
  Mat3 Q;
  if (process_model_ == ProcessModel::kConstant) {
    Q = settings_.q_m_s2_sq * Mat3::Identity();
  } else {
    const GyroErrorRates rates = gyro_error_rates(gyro_model_, gyro_body_rad_s, elapsed_s_);
    const double dt_meas = update_interval_s_ > 0.0 ? update_interval_s_ : dt_s;
    const double tau = correlation_horizon_s(G_, rates.correlated_rad2_s2, settings_.r_m_s2, dt_meas, dt_s);
    Q = vector_process_noise(G_, P_, rotation_error_variance(rates, dt_s, tau));
  }
  G_ = (A * G_).eval();
  const Mat3 P = A * P_ * A.transpose();
  P_ = 0.5 * (P + P.transpose()) + Q;
}

void GravityFilter::update(const Vec3& accel_body_m_s2) {
  if (since_update_s_ > 0.0)
    update_interval_s_ = update_interval_s_ > 0.0 ? 0.9 * update_interval_s_ + 0.1 * since_update_s_ : since_update_s_;
  since_update_s_ = 0.0;
  Mat3 S = P_;
  S.diagonal().array() += settings_.r_m_s2 * settings_.r_m_s2;
  const Mat3 K = P_ * symmetric_inverse3(S);
  G_ += K * (-accel_body_m_s2 - G_);
  const Mat3 P = P_ - K * P_;
  P_ = 0.5 * (P + P.transpose());
  // Gravity's magnitude is known; only its direction is estimated (the derived Q acts
  // across G, so nothing else would hold |G| when the accelerometer carries more than g).
  const double n = G_.norm();
  if (process_model_ == ProcessModel::kGyroErrors && n > 0.0) G_ *= kStandardGravity_m_s2 / n;
}

}  // namespace magcone
