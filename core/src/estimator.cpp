// Per-sample pipeline: shared transition, two channels, observability, attitude (estimator.hpp).
#include "magcone/estimator.hpp"

#include <cmath>

namespace magcone {

double field_aid_weight(const MagFilterSettings& f, double r_uT) { return f.field_aid.enabled ? r_uT / f.field_aid.sigma_uT : 0.0; }

Estimator::Estimator(const MagFilterSettings& filter, const GravityFilterSettings& gravity,
                     const ObservabilitySettings& observability, const EstimatorSetup& setup)
    : mag_(filter, setup.field_aid_magnitude_uT),
      gravity_(gravity, filter),
      monitor_(observability, setup.gyro_dt_s, setup.mag_rate_hz, filter.r_uT, filter.gyro_model,
               field_aid_weight(filter, filter.r_uT)),
      setup_(setup) {
  reset();
}

void Estimator::reset() {
  mag_.reset();
  gravity_.reset();
  monitor_.reset();
  attitude_ = AttitudeEstimate{};
  observability_ = ObservabilityResult{};
  observability_updated_ = false;
  last_mag_body_uT_.setZero();
  fallback_F_uT_.setZero();
  fallback_dT_uT_.setZero();
  fallback_on_ = false;
  t_last_mag_s_ = 0.0;
  aid_applied_ = false;
  aid_started_ = false;
  hand_unresolved_directions();
}

void Estimator::set_filter_settings(const MagFilterSettings& filter, double field_aid_magnitude_uT) {
  mag_.set_settings(filter, field_aid_magnitude_uT);
  gravity_.set_filter_settings(filter);
  // The window's resolution is a matter of the magnetometer's noise, which averages down
  // over its instants; unmodelled soft iron (in the filter's R) does not.
  monitor_.set_noise(filter.r_uT, filter.gyro_model, field_aid_weight(filter, filter.r_uT));
  setup_.field_aid_magnitude_uT = field_aid_magnitude_uT;
  if (!filter.field_aid.enabled) aid_started_ = false;
}

// The directions the window's turn does not excite beyond the gyro's errors (however
// weakly the window resolves the others: the filter weighs weak information itself);
// once the |T| = B aid runs, what it leaves. Without a valid window nothing has turned: at
// rest only the sum T + dT is seen, so every [a; -a] stays alone.
void Estimator::hand_unresolved_directions() {
  if (observability_.valid) {
    mag_.set_unresolved_directions(aid_started_ ? observability_.unexcited_directions_aided
                                                : observability_.unexcited_directions);
    return;
  }
  std::vector<StateVec> rest;
  for (int k = 0; k < 3; ++k) {
    StateVec d = StateVec::Zero();
    d[state::kEarthField + k] = 1.0 / std::sqrt(2.0);
    d[state::kHardIron + k] = -1.0 / std::sqrt(2.0);
    rest.push_back(d);
  }
  mag_.set_unresolved_directions(rest);
}

void Estimator::step(const SensorSample& s, bool evaluate_now) {
  if (s.dt_s > 0.0) {
    const Mat3 A = body_vector_transition(s.gyro_body_rad_s, s.dt_s, mag_.settings().propagation);
    mag_.predict(A, s.gyro_body_rad_s, s.dt_s);
    gravity_.predict(A, s.gyro_body_rad_s, s.dt_s);
    if (fallback_on_) fallback_F_uT_ = (A * fallback_F_uT_).eval();
    monitor_.push_gyro(s.gyro_body_rad_s, s.dt_s);
  }
  if (s.has_accel) gravity_.update(s.accel_body_m_s2);
  if (s.has_mag) monitor_.push_measurement();
  observability_updated_ = false;
  if (monitor_.due(s.t_s) || evaluate_now) {
    observability_ = monitor_.evaluate(s.t_s, mag_.earth_field_body_uT());
    observability_updated_ = true;
    hand_unresolved_directions();
  }
  aid_applied_ = false;
  if (s.has_mag) {
    last_mag_body_uT_ = s.mag_body_uT;
    mag_.update(s.mag_body_uT);
    if (!aid_started_ && mag_.field_aid_ready()) {
      aid_started_ = mag_.align_with_field_map(gravity_.gravity_body_m_s2(), setup_.field_aid_inclination_rad);
      if (aid_started_) hand_unresolved_directions();
    }
    if (aid_started_) aid_applied_ = mag_.update_field_magnitude();
    const double tau = mag_.settings().fallback_smoothing_s;
    const Vec3 dT = mag_.hard_iron_body_uT();
    if (tau <= 0.0) {
      fallback_on_ = false;
    } else if (!fallback_on_) {
      fallback_F_uT_ = s.mag_body_uT - dT;
      fallback_on_ = true;
    } else {
      fallback_F_uT_ -= dT - fallback_dT_uT_;
      if (!mag_.rejected_last_update())
        fallback_F_uT_ += std::min(1.0, (s.t_s - t_last_mag_s_) / tau) * (s.mag_body_uT - dT - fallback_F_uT_);
    }
    fallback_dT_uT_ = dT;
    t_last_mag_s_ = s.t_s;
  }
  attitude_ = attitude_from_vectors(gravity_.gravity_body_m_s2(), gravity_.P(), mag_.earth_field_body_uT(),
                                    mag_.P().block<3, 3>(state::kEarthField, state::kEarthField), last_mag_body_uT_,
                                    setup_.declination_rad, rad(mag_.settings().heading_fallback_sigma_deg),
                                    rad(mag_.settings().declination_sigma_deg));
  if (gravity_.tilt_lowpass_on()) report_tilt(attitude_, gravity_.tilt_gravity_body_m_s2());
  if (fallback_on_) {
    attitude_.heading_fallback_rad =
        wrap_pi(magnetic_heading(fallback_F_uT_, attitude_.tilt) + setup_.declination_rad);
    if (!attitude_.fused_uses_filter) attitude_.heading_fused_rad = attitude_.heading_fallback_rad;
  }
}

}  // namespace magcone
