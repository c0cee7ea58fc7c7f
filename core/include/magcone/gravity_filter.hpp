// Gravity channel: the same recursion as the field's T block, applied to the gravity
// vector in body axes and corrected by the accelerometer:
//   predict:  G_{i+1} = A_i G_i,   P = A P A^T + q E        (A from the same gyro step)
//   update:   G_meas = -accel_body_m_s2 = G + v,  R = r^2 E,
//             K = P (P + R)^-1,  G += K (G_meas - G),  P = (E-K) P (E-K)^T + K R K^T.
// Initial G_0 = 0, P_0 = p0_range^2 E, as for the field.
#pragma once

#include "magcone/conventions.hpp"
#include "magcone/settings.hpp"

namespace magcone {

class GravityFilter {
 public:
  explicit GravityFilter(const GravityFilterSettings& settings);

  void reset();
  void predict(const Mat3& A);
  void update(const Vec3& accel_body_m_s2);

  const Vec3& gravity_body_m_s2() const { return G_; }
  const Mat3& P() const { return P_; }
  const GravityFilterSettings& settings() const { return settings_; }

 private:
  GravityFilterSettings settings_;
  Vec3 G_ = Vec3::Zero();
  Mat3 P_ = Mat3::Identity();
};

}  // namespace magcone
