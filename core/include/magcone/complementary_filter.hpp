// Invariant complementary attitude filter on SO(3) (Mahony, Hamel, Pflimlin 2008, explicit
// complementary filter): the scheme the paper contrasts with. The gyro only propagates the
// attitude; the accelerometer and magnetometer are compared with it from outside, and there
// is NO hard-iron state, so hard iron shows up as a heading error. With C = C_nav_body:
//   predict:  C <- C exp([(gyro_body_rad_s - b) dt_s x])                     (exact)
//   tilt:     g = -accel / |accel| (measured down, body),  g_hat = C^T e_z (predicted),
//             e_acc = angle(g, g_hat) * unit(g x g_hat),   C <- C exp([a_acc e_acc x]);
//   heading:  h = horizontal part of C mag_body_uT (the reading levelled by the estimated
//             tilt),  r = (cos D, sin D, 0) (magnetic north, D = declination),
//             e_mag = angle from h to r about e_z,          C <- Rz(a_mag e_mag) C;
//   bias:     b <- b - k_bias (a_acc e_acc + a_mag C^T e_z e_mag)        (optional, k_bias = 0)
// with a = 1 - exp(-k dt_sensor): over one sensor interval the error decays exactly as
// exp(-k t), whatever the sensor's rate, so k (1/s) is the inverse time constant. The heading
// correction is a rotation about nav down only (left factor Rz), which leaves C^T e_z alone:
// hard iron and the field's dip cannot tilt the attitude (with k_bias = 0 the tilt does not
// depend on the magnetometer at all). Errors are taken as angles, not their sines, so the
// correction does not fade for large errors. Initialised by TRIAD from the first accelerometer
// and magnetometer readings (each carried forward by the gyro until the other arrives).
#pragma once

#include <limits>

#include <Eigen/Geometry>

#include "magcone/conventions.hpp"
#include "magcone/sensors.hpp"
#include "magcone/settings.hpp"

namespace magcone {

struct ComplementaryFilterSettings {
  double k_acc_1_s = 1.0;         // tilt error decays as exp(-k_acc t)
  double k_mag_1_s = 0.5;         // heading error decays as exp(-k_mag t)
  double k_bias_1_s = 0.0;        // integral gain: db/dt = -k_bias * correction rate; 0 = none
  double accel_gate_m_s2 = 2.0;   // skip tilt corrections while ||accel| - g| exceeds this
};

template <class V>
void describe(V& v, ComplementaryFilterSettings& s) {
  v.field("k_acc_1_s", s.k_acc_1_s, Meta{"1/s", 0.0, 100.0, "tilt correction gain: the tilt error decays as exp(-k t)"});
  v.field("k_mag_1_s", s.k_mag_1_s, Meta{"1/s", 0.0, 100.0, "heading correction gain (horizontal field only): the heading error decays as exp(-k t)"});
  v.field("k_bias_1_s", s.k_bias_1_s, Meta{"1/s", 0.0, 100.0, "gyro-bias integral gain: the bias moves at -k times the correction rate (0: no bias estimate; at most k_acc/4 and k_mag/4 avoids overshoot)"});
  v.field("accel_gate_m_s2", s.accel_gate_m_s2, Meta{"m/s^2", 1e-3, 1e3, "tilt corrections pause while the accelerometer magnitude is further than this from g (manoeuvres)"});
}

class ComplementaryFilter {
 public:
  // declination_rad: magnetic north east of true north, so that yaw is the true heading.
  ComplementaryFilter(const ComplementaryFilterSettings& settings, double declination_rad);

  // Forget everything; the next accelerometer and magnetometer readings initialise (TRIAD).
  void reset();
  // Start from a given attitude and gyro bias instead of TRIAD (e.g. to watch convergence).
  void reset(const Mat3& C_nav_body, const Vec3& gyro_bias_rad_s = Vec3::Zero());
  void step(const SensorSample& sample);

  bool initialised() const { return initialised_; }
  Mat3 C_nav_body() const { return q_.toRotationMatrix(); }
  EulerZYX euler() const { return euler_from_C_nav_body(C_nav_body()); }
  // Estimated gravity in body axes, C^T (0, 0, g).
  Vec3 gravity_body_m_s2() const { return kStandardGravity_m_s2 * (q_.conjugate() * Vec3::UnitZ()); }
  const Vec3& gyro_bias_rad_s() const { return bias_rad_s_; }
  double declination_rad() const { return declination_rad_; }
  const ComplementaryFilterSettings& settings() const { return settings_; }

 private:
  void initialise(const Vec3& down_body, const Vec3& mag_body_uT);
  Vec3 correct_tilt(const Vec3& accel_body_m_s2, double dt_sensor_s);
  Vec3 correct_heading(const Vec3& mag_body_uT, double dt_sensor_s);

  ComplementaryFilterSettings settings_;
  double declination_rad_;
  double cos_declination_, sin_declination_;  // once: every reading needs them
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();  // C_nav_body
  Vec3 bias_rad_s_ = Vec3::Zero();
  bool initialised_ = false;
  // Before initialisation: the latest readings, carried forward in body axes by the gyro.
  bool have_down_ = false, have_mag_ = false;
  Vec3 pending_down_body_ = Vec3::Zero();
  Vec3 pending_mag_body_uT_ = Vec3::Zero();
  // Time since each sensor's previous correction: the interval its gain acts over.
  double since_accel_s_ = 0.0;
  double since_mag_s_ = 0.0;
  // The gains' fractions 1 - exp(-k dt) for the interval each was last computed for (a
  // steady rate: once), NaN before the first.
  struct Fraction {
    double dt_s = std::numeric_limits<double>::quiet_NaN(), value = 0.0;
  };
  Fraction acc_fraction_, mag_fraction_;
};

}  // namespace magcone
