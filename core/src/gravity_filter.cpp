// Gravity channel (gravity_filter.hpp).
#include "magcone/gravity_filter.hpp"

namespace magcone {

GravityFilter::GravityFilter(const GravityFilterSettings& settings) : settings_(settings) { reset(); }

void GravityFilter::reset() {
  G_.setZero();
  P_ = Mat3::Identity() * (settings_.p0_range_m_s2 * settings_.p0_range_m_s2);
}

void GravityFilter::predict(const Mat3& A) {
  G_ = (A * G_).eval();
  const Mat3 P = A * P_ * A.transpose();
  P_ = 0.5 * (P + P.transpose());
  P_.diagonal().array() += settings_.q_m_s2_sq;
}

void GravityFilter::update(const Vec3& accel_body_m_s2) {
  const double r2 = settings_.r_m_s2 * settings_.r_m_s2;
  Mat3 S = P_;
  S.diagonal().array() += r2;
  const Mat3 K = P_ * S.inverse();
  G_ += K * (-accel_body_m_s2 - G_);
  const Mat3 I_K = Mat3::Identity() - K;
  const Mat3 P = I_K * P_ * I_K.transpose() + r2 * K * K.transpose();
  P_ = 0.5 * (P + P.transpose());
}

}  // namespace magcone
