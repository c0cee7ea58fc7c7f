// Sensor models, seeded (one Rng per simulation, so runs are reproducible):
//   gyro_body_rad_s  = clip((E + diag(s) + M) w_mean + b(t) + n_g),  b(t+dt) = b(t) + sigma_bw sqrt(dt) n
//   accel_body_m_s2  = clip(-G_body + b_a + n_a),                  G_body = C_nav_body^T (0, 0, g)
//   mag_body_uT      = clip(W_soft T_body + hard_iron_body_uT + n_m), T_body = C_nav_body^T T_nav
// w_mean is the exact mean rate over the sample interval, log(C_prev^T C_now) / dt, so an
// ideal gyro and the exact propagation reproduce the true T_body to round-off.
#pragma once

#include "magcone/conventions.hpp"
#include "magcone/rng.hpp"
#include "magcone/settings.hpp"

namespace magcone {

// One time step's sensor output. A slower sensor sets its has_ flag only on the steps
// where it delivers a new sample.
struct SensorSample {
  double t_s = 0.0;
  double dt_s = 0.0;                 // time since the previous sample (0 on the first)
  Vec3 gyro_body_rad_s = Vec3::Zero();
  bool has_accel = false;
  Vec3 accel_body_m_s2 = Vec3::Zero();
  bool has_mag = false;
  Vec3 mag_body_uT = Vec3::Zero();
};

// Mean body rate that takes C_prev to C_now over dt_s: C_now = C_prev exp([w x] dt).
Vec3 mean_body_rate(const Mat3& C_prev, const Mat3& C_now, double dt_s);

class SensorSimulator {
 public:
  SensorSimulator(const GyroSettings& gyro, const AccelerometerSettings& accel,
                  const MagnetometerSettings& mag, const Vec3& field_nav_uT);

  // Sample at time t_s for true attitudes C_prev (at t_s - dt_s) and C_now (at t_s).
  SensorSample sample(double t_s, double dt_s, const Mat3& C_prev, const Mat3& C_now, Rng& rng);

  void reset();
  // Live change of the error models (rates and ranges stay; the walked part of the gyro
  // bias is kept and the constant part replaced).
  void set_error_models(const GyroSettings& gyro, const AccelerometerSettings& accel, const MagnetometerSettings& mag);
  const Vec3& gyro_bias_rad_s() const { return gyro_bias_rad_s_; }
  const Vec3& field_nav_uT() const { return field_nav_uT_; }

  static Vec3 clip(const Vec3& v, double range) { return v.cwiseMax(-range).cwiseMin(range); }

 private:
  GyroSettings gyro_;
  AccelerometerSettings accel_;
  MagnetometerSettings mag_;
  Vec3 field_nav_uT_;
  Vec3 gyro_bias_rad_s_ = Vec3::Zero();
  double next_accel_s_ = 0.0;
  double next_mag_s_ = 0.0;
};

}  // namespace magcone
