// Gravity channel: the same recursion as the field's T block, applied to the gravity
// vector in body axes and corrected by the accelerometer:
//   predict:  G_{i+1} = A_i G_i,   P = A P A^T + Q_G        (A from the same gyro step)
//   update:   G_meas = -accel_body_m_s2 = G + v,  R = r^2 E,
//             K = P (P + R)^-1,  G += K (G_meas - G),  P = (E - K) P;
//             gyro_errors model: G is then scaled to |G| = g (only its direction is
//             estimated; the derived Q acts across G, so nothing else holds |G|).
// Q_G = q E (process_model constant, the paper's form) or the Q the gyro error model
// implies for G (gyro_errors, process_noise.hpp: perpendicular to G, so P is no longer a
// multiple of E and is kept as a full 3x3 matrix).
// Initial G_0 = 0, P_0 = p0_range^2 E, as for the field.
#pragma once

#include "magcone/conventions.hpp"
#include "magcone/settings.hpp"

namespace magcone {

class GravityFilter {
 public:
  GravityFilter(const GravityFilterSettings& settings, const MagFilterSettings& filter);

  void reset();
  void predict(const Mat3& A, const Vec3& gyro_body_rad_s, double dt_s);
  void update(const Vec3& accel_body_m_s2);
  // Live change of the filter's process model (state kept).
  void set_filter_settings(const MagFilterSettings& filter);

  const Vec3& gravity_body_m_s2() const { return G_; }
  const Mat3& P() const { return P_; }
  double variance_m2_s4() const { return P_.trace() / 3.0; }   // mean per axis
  const GravityFilterSettings& settings() const { return settings_; }

 private:
  GravityFilterSettings settings_;
  ProcessModel process_model_;
  GyroErrorModel gyro_model_;
  Vec3 G_ = Vec3::Zero();
  Mat3 P_ = Mat3::Zero();
  double elapsed_s_ = 0.0, since_update_s_ = 0.0, update_interval_s_ = 0.0;
};

}  // namespace magcone
