// Gravity channel with its exactly isotropic covariance P = p E (gravity_filter.hpp).
#include "magcone/gravity_filter.hpp"

namespace magcone {

GravityFilter::GravityFilter(const GravityFilterSettings& settings) : settings_(settings) { reset(); }

void GravityFilter::reset() {
  G_.setZero();
  p_ = settings_.p0_range_m_s2 * settings_.p0_range_m_s2;
}

void GravityFilter::predict(const Mat3& A) {
  G_ = (A * G_).eval();
  p_ = p_ * A.squaredNorm() / 3.0 + settings_.q_m_s2_sq;  // tr(A A^T) = |A|_F^2 = 3 for a rotation
}

void GravityFilter::update(const Vec3& accel_body_m_s2) {
  const double k = p_ / (p_ + settings_.r_m_s2 * settings_.r_m_s2);
  G_ += k * (-accel_body_m_s2 - G_);
  p_ *= 1.0 - k;
}

}  // namespace magcone
