// Gravity channel: the same recursion as the field's T block, applied to the gravity
// vector in body axes and corrected by the accelerometer:
//   predict:  G_{i+1} = A_i G_i,   P = A P A^T + q E        (A from the same gyro step)
//   update:   G_meas = -accel_body_m_s2 = G + v,  R = r^2 E,
//             K = P (P + R)^-1,  G += K (G_meas - G),  P = (E - K) P.
// Initial G_0 = 0, P_0 = p0_range^2 E, as for the field.
// Because P_0, Q and R are multiples of E and A is a rotation, P stays p E exactly: the
// 3x3 filter is a scalar variance p with gain k = p / (p + r^2). For the first-order form
// A A^T = E + O(|w dt|^2), and p is propagated with tr(A A^T)/3, the isotropic part.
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
  double variance_m2_s4() const { return p_; }   // P = p E
  Mat3 P() const { return p_ * Mat3::Identity(); }
  const GravityFilterSettings& settings() const { return settings_; }

 private:
  GravityFilterSettings settings_;
  Vec3 G_ = Vec3::Zero();
  double p_ = 0.0;
};

}  // namespace magcone
