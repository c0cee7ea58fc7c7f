// Per-sample pipeline: shared transition, two channels, attitude (estimator.hpp).
#include "magcone/estimator.hpp"

namespace magcone {

Estimator::Estimator(const MagFilterSettings& filter, const GravityFilterSettings& gravity,
                     double declination_rad, double field_aid_magnitude_uT, double field_aid_inclination_rad)
    : mag_(filter, field_aid_magnitude_uT),
      gravity_(gravity),
      declination_rad_(declination_rad),
      aid_inclination_rad_(field_aid_inclination_rad) {}

void Estimator::reset() {
  mag_.reset();
  gravity_.reset();
  attitude_ = AttitudeEstimate{};
  last_mag_body_uT_.setZero();
  aid_applied_ = false;
  aid_started_ = false;
}

void Estimator::set_filter_settings(const MagFilterSettings& filter, double field_aid_magnitude_uT) {
  mag_.set_settings(filter, field_aid_magnitude_uT);
  if (!filter.field_aid.enabled) aid_started_ = false;
}

void Estimator::step(const SensorSample& s) {
  if (s.dt_s > 0.0) {
    const Mat3 A = body_vector_transition(s.gyro_body_rad_s, s.dt_s, mag_.settings().propagation);
    mag_.predict(A);
    gravity_.predict(A);
  }
  if (s.has_accel) gravity_.update(s.accel_body_m_s2);
  aid_applied_ = false;
  if (s.has_mag) {
    last_mag_body_uT_ = s.mag_body_uT;
    mag_.update(s.mag_body_uT);
    if (!aid_started_ && mag_.field_aid_ready())
      aid_started_ = mag_.align_with_field_map(gravity_.gravity_body_m_s2(), aid_inclination_rad_);
    if (aid_started_) aid_applied_ = mag_.update_field_magnitude();
  }
  attitude_ = attitude_from_vectors(gravity_.gravity_body_m_s2(), mag_.earth_field_body_uT(),
                                    mag_.P().block<3, 3>(state::kEarthField, state::kEarthField), last_mag_body_uT_,
                                    declination_rad_, rad(mag_.settings().heading_fallback_sigma_deg));
}

}  // namespace magcone
