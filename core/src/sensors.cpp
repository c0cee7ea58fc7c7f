// Sensor models (sensors.hpp).
#include "magcone/sensors.hpp"

namespace magcone {

Vec3 mean_body_rate(const Mat3& C_prev, const Mat3& C_now, double dt_s) {
  if (dt_s <= 0.0) return Vec3::Zero();
  return rotvec_from_rotation(C_prev.transpose() * C_now) / dt_s;
}

SensorSimulator::SensorSimulator(const GyroSettings& gyro, const AccelerometerSettings& accel,
                                 const MagnetometerSettings& mag, const Vec3& field_nav_uT)
    : gyro_(gyro), accel_(accel), mag_(mag), field_nav_uT_(field_nav_uT) {
  reset();
}

void SensorSimulator::reset() {
  gyro_bias_rad_s_ = gyro_.bias_deg_s * kRadPerDeg;
  next_accel_s_ = 0.0;
  next_mag_s_ = 0.0;
}

void SensorSimulator::set_error_models(const GyroSettings& gyro, const AccelerometerSettings& accel,
                                       const MagnetometerSettings& mag) {
  gyro_bias_rad_s_ += (gyro.bias_deg_s - gyro_.bias_deg_s) * kRadPerDeg;
  gyro_.bias_deg_s = gyro.bias_deg_s;
  gyro_.noise_deg_s = gyro.noise_deg_s;
  gyro_.bias_walk_deg_s_sqrt_s = gyro.bias_walk_deg_s_sqrt_s;
  gyro_.scale_factor_error = gyro.scale_factor_error;
  gyro_.misalignment = gyro.misalignment;
  accel_.bias_m_s2 = accel.bias_m_s2;
  accel_.noise_m_s2 = accel.noise_m_s2;
  mag_.hard_iron_uT = mag.hard_iron_uT;
  mag_.soft_iron = mag.soft_iron;
  mag_.noise_uT = mag.noise_uT;
  mag_.hard_iron_step_at_s = mag.hard_iron_step_at_s;
  mag_.hard_iron_step_uT = mag.hard_iron_step_uT;
  mag_.disturbance_from_s = mag.disturbance_from_s;
  mag_.disturbance_duration_s = mag.disturbance_duration_s;
  mag_.disturbance_nav_uT = mag.disturbance_nav_uT;
}

SensorSample SensorSimulator::sample(double t_s, double dt_s, const Mat3& C_prev, const Mat3& C_now, Rng& rng) {
  SensorSample s;
  s.t_s = t_s;
  s.dt_s = dt_s;
  // Half a gyro period of slack so a slower sensor lands on the nearest gyro instant.
  const double slack = 0.5 / gyro_.rate_hz;

  if (dt_s > 0.0) {
    gyro_bias_rad_s_ += rng.normal3(rad(gyro_.bias_walk_deg_s_sqrt_s) * std::sqrt(dt_s));
    const Vec3 w = mean_body_rate(C_prev, C_now, dt_s);
    const Vec3 scaled = (Vec3::Ones() + gyro_.scale_factor_error).cwiseProduct(w) + gyro_.misalignment * w;
    s.gyro_body_rad_s = clip(scaled + gyro_bias_rad_s_ + rng.normal3(rad(gyro_.noise_deg_s)), rad(gyro_.range_deg_s));
  }

  if (t_s + slack >= next_accel_s_) {
    next_accel_s_ += 1.0 / accel_.rate_hz;
    const Vec3 G_body = C_now.transpose() * Vec3(0.0, 0.0, kStandardGravity_m_s2);
    s.accel_body_m_s2 = clip(-G_body + accel_.bias_m_s2 + rng.normal3(accel_.noise_m_s2), accel_.range_m_s2);
    s.has_accel = true;
  }
  if (t_s + slack >= next_mag_s_) {
    next_mag_s_ += 1.0 / mag_.rate_hz;
    const Vec3 T_body = C_now.transpose() * field_nav_uT_;
    const Vec3 disturbance_body = C_now.transpose() * disturbance_nav_at(mag_, t_s);
    s.mag_body_uT = clip(mag_.soft_iron * T_body + hard_iron_at(mag_, t_s) + disturbance_body + rng.normal3(mag_.noise_uT),
                         mag_.range_uT);
    s.has_mag = true;
  }
  return s;
}

}  // namespace magcone
