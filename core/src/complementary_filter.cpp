// Invariant complementary attitude filter (complementary_filter.hpp).
#include "magcone/complementary_filter.hpp"

#include <cmath>

#include "magcone/cone.hpp"
#include "magcone/fast_atan2.hpp"

namespace magcone {

namespace {

// Fraction of the error removed over one sensor interval: exact for de/dt = -k e. Kept for
// the last interval: a steady rate computes it once.
template <class Fraction>
double gain_fraction(double k_1_s, double dt_s, Fraction& last) {
  if (!(dt_s == last.dt_s)) {
    last.dt_s = dt_s;
    last.value = -std::expm1(-k_1_s * dt_s);
  }
  return last.value;
}

}  // namespace

ComplementaryFilter::ComplementaryFilter(const ComplementaryFilterSettings& settings, double declination_rad)
    : settings_(settings),
      declination_rad_(declination_rad),
      cos_declination_(std::cos(declination_rad)),
      sin_declination_(std::sin(declination_rad)) {
  reset();
}

void ComplementaryFilter::reset() {
  q_ = Eigen::Quaterniond::Identity();
  bias_rad_s_.setZero();
  initialised_ = false;
  have_down_ = have_mag_ = false;
  pending_down_body_.setZero();
  pending_mag_body_uT_.setZero();
  since_accel_s_ = since_mag_s_ = 0.0;
}

void ComplementaryFilter::reset(const Mat3& C_nav_body, const Vec3& gyro_bias_rad_s) {
  reset();
  q_ = Eigen::Quaterniond(C_nav_body).normalized();
  bias_rad_s_ = gyro_bias_rad_s;
  initialised_ = true;
}

void ComplementaryFilter::initialise(const Vec3& down_body, const Vec3& mag_body_uT) {
  // TRIAD: gravity exact, the reading's horizontal part towards magnetic north.
  const Vec3 north_nav(std::cos(declination_rad_), std::sin(declination_rad_), 0.0);
  q_ = Eigen::Quaterniond(attitude_with_gravity(mag_body_uT, down_body, north_nav)).normalized();
  initialised_ = true;
  since_accel_s_ = since_mag_s_ = 0.0;
}

Vec3 ComplementaryFilter::correct_tilt(const Vec3& accel_body_m_s2, double dt_sensor_s) {
  const double norm = accel_body_m_s2.norm();
  if (!(norm > 0.0) || std::abs(norm - kStandardGravity_m_s2) > settings_.accel_gate_m_s2) return Vec3::Zero();
  const Vec3 g = -accel_body_m_s2 / norm;
  // C^T e_z, C's third row, from the quaternion's entries.
  const double w = q_.w(), x = q_.x(), y = q_.y(), z = q_.z();
  const Vec3 g_hat(2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y));
  const Vec3 cross = g.cross(g_hat);
  const double s = cross.norm();
  const double angle = fast_atan2(s, g.dot(g_hat));
  if (angle == 0.0) return Vec3::Zero();
  const Vec3 axis = s > 0.0 ? Vec3(cross / s) : g.unitOrthogonal();  // upside down: any horizontal axis
  // C exp([e x]) turns g_hat = C^T e_z by -angle about g x g_hat, i.e. onto g.
  const Vec3 delta = gain_fraction(settings_.k_acc_1_s, dt_sensor_s, acc_fraction_) * angle * axis;
  q_ = q_ * quaternion_from_rotvec(delta);  // unit times unit: normalised once a step, in predict
  return delta;
}

Vec3 ComplementaryFilter::correct_heading(const Vec3& mag_body_uT, double dt_sensor_s) {
  const Vec3 m_nav = q_ * mag_body_uT;
  const double hx = m_nav.x(), hy = m_nav.y();
  // A field (nearly) along the vertical holds no heading.
  if (!(hx * hx + hy * hy > 1e-12 * m_nav.squaredNorm())) return Vec3::Zero();
  const double cD = cos_declination_, sD = sin_declination_;
  const double error = fast_atan2(hx * sD - hy * cD, hx * cD + hy * sD);  // from h to north, about e_z
  const double angle = gain_fraction(settings_.k_mag_1_s, dt_sensor_s, mag_fraction_) * error;
  // Left factor: about nav down only, so C^T e_z (the tilt) is untouched.
  q_ = quaternion_from_rotvec(Vec3(0.0, 0.0, angle)) * q_;
  if (!(settings_.k_bias_1_s > 0.0)) return Vec3::Zero();  // only the bias integrator uses it
  return angle * (q_.conjugate() * Vec3::UnitZ());  // the same rotation in body axes
}

void ComplementaryFilter::step(const SensorSample& sample) {
  if (sample.dt_s > 0.0) {
    const Vec3 rotvec = (sample.gyro_body_rad_s - bias_rad_s_) * sample.dt_s;
    if (initialised_) {
      q_ = (q_ * quaternion_from_rotvec(rotvec)).normalized();
    } else {
      // Nav-fixed vectors turn against the body: v <- exp(-[w dt x]) v.
      const Mat3 A = rotation_from_rotvec(-rotvec);
      pending_down_body_ = (A * pending_down_body_).eval();
      pending_mag_body_uT_ = (A * pending_mag_body_uT_).eval();
    }
    since_accel_s_ += sample.dt_s;
    since_mag_s_ += sample.dt_s;
  }

  if (!initialised_) {
    if (sample.has_accel && sample.accel_body_m_s2.norm() > 0.0) {
      pending_down_body_ = -sample.accel_body_m_s2.normalized();
      have_down_ = true;
    }
    if (sample.has_mag && sample.mag_body_uT.norm() > 0.0) {
      pending_mag_body_uT_ = sample.mag_body_uT;
      have_mag_ = true;
    }
    // TRIAD needs the field off the vertical.
    if (have_down_ && have_mag_ &&
        pending_down_body_.cross(pending_mag_body_uT_).norm() > 1e-6 * pending_mag_body_uT_.norm())
      initialise(pending_down_body_, pending_mag_body_uT_);
    return;
  }

  Vec3 delta = Vec3::Zero();
  if (sample.has_accel) {
    delta += correct_tilt(sample.accel_body_m_s2, since_accel_s_);
    since_accel_s_ = 0.0;
  }
  if (sample.has_mag) {
    delta += correct_heading(sample.mag_body_uT, since_mag_s_);
    since_mag_s_ = 0.0;
  }
  // db/dt = -k_bias w_corr, and delta = w_corr * (sensor interval).
  if (settings_.k_bias_1_s > 0.0) bias_rad_s_ -= settings_.k_bias_1_s * delta;
}

}  // namespace magcone
