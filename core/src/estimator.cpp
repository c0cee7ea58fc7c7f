// Per-sample pipeline: shared transition, two channels, observability, attitude (estimator.hpp).
#include "magcone/estimator.hpp"

#include <algorithm>
#include <cmath>

#include "magcone/small_products.hpp"

namespace magcone {

double field_aid_weight(const MagFilterSettings& f, double r_uT) { return f.field_aid.enabled ? r_uT / f.field_aid.sigma_uT : 0.0; }

const char* claim_state_name(ClaimState c) {
  switch (c) {
    case ClaimState::kNone: return "none";
    case ClaimState::kHeld: return "held";
    case ClaimState::kConfirmed: return "confirmed";
    case ClaimState::kReleased: return "released";
  }
  return "?";
}

const char* heading_source_name(HeadingSource s) {
  return s == HeadingSource::kFilter ? "filter" : "uncompensated";
}

Estimator::Estimator(const MagFilterSettings& filter, const GravityFilterSettings& gravity,
                     const ObservabilitySettings& observability, const EstimatorSetup& setup)
    : mag_(filter, setup.field_aid_magnitude_uT),
      gravity_(gravity, filter),
      monitor_(observability, setup.gyro_dt_s, setup.mag_rate_hz, filter.r_uT, filter.gyro_model,
               field_aid_weight(filter, filter.r_uT)),
      setup_(setup) {
  monitor_.set_noise(filter.r_uT, filter.gyro_model, field_aid_weight(filter, filter.r_uT), mag_model_error(),
                     setup.field_aid_magnitude_uT);
  reset();
}

// eps: the soft iron left unmodelled and the place's own field, as a fraction of B. A learnt
// soft iron is in the model (its covariance carried with [T; dT]): none of it is left.
double Estimator::mag_model_error() const {
  const MagFilterSettings& f = mag_.settings();
  const double B = std::max(setup_.field_aid_magnitude_uT, 1e-9);
  const double s = mag_.estimates_soft_iron() ? 0.0 : f.soft_iron_sigma;
  return std::sqrt(s * s + std::pow(f.field_variation_uT / B, 2));
}

void Estimator::reset() {
  mag_.reset();
  gravity_.reset();
  monitor_.reset();
  attitude_ = AttitudeEstimate{};
  attitude_stale_ = false;
  observability_ = ObservabilityResult{};
  verdict_ = PendingVerdict{};
  observability_updated_ = false;
  last_mag_body_uT_.setZero();
  fallback_F_uT_.setZero();
  fallback_on_ = false;
  t_last_mag_s_ = 0.0;
  claim_ = ClaimStatus{};
  claim_.state = mag_.settings().hard_iron_prior_uT > 0.0 ? ClaimState::kHeld : ClaimState::kNone;
  claim_turning_s_ = 0.0;
  aid_applied_ = false;
  aid_started_ = false;
  hand_unresolved_directions();
}

void Estimator::set_filter_settings(const MagFilterSettings& filter, double field_aid_magnitude_uT) {
  attitude();  // the last step's, with the settings it ran with
  mag_.set_settings(filter, field_aid_magnitude_uT);
  gravity_.set_filter_settings(filter);
  // The window's resolution is a matter of the magnetometer's noise, which averages down
  // over its instants; unmodelled soft iron (in the filter's R) does not.
  setup_.field_aid_magnitude_uT = field_aid_magnitude_uT;
  monitor_.set_noise(filter.r_uT, filter.gyro_model, field_aid_weight(filter, filter.r_uT), mag_model_error(),
                     field_aid_magnitude_uT);
  if (!filter.field_aid.enabled) aid_started_ = false;
}

// The directions the attitudes visited do not excite beyond what the model's errors fake,
// or cannot pin to resolution_uT given the model's errors that do not average out (however
// weakly the instants resolve the others against the white noise: the filter weighs that
// itself); once the |T| = B aid runs, what it leaves. Without a valid verdict nothing has
// turned: at rest only the sum T + dT is seen, so every [a; -a] stays alone.
// A direction the model's errors keep from resolution_uT still learns while its split is
// known worse than those errors let the spread show it (eps B / s_i): a split the filter
// knows nothing of (no calibration, or a hard iron that just changed) is learnt from the
// first turns, to what they can show.
void Estimator::hand_unresolved_directions() {
  if (observability_.valid && aid_started_) {
    mag_.set_unresolved_directions(observability().unexcited_directions_aided);  // without an aid's row, the verdict's copy
    return;
  }
  if (observability_.valid) {
    const ObservabilityResult& r = observability_;
    std::vector<StateVec>& unresolved = directions_;
    unresolved.clear();
    for (std::size_t j = 0; j < 3; ++j) {
      const double s = r.recent_weak_sv[j];
      const StateVec& d = r.recent_weak_directions[j];
      if (!(s > r.recent_s_spread)) {
        unresolved.push_back(d);
      } else if (r.systematic_uT > 0.0 && !(s > r.systematic_uT / monitor_.settings().resolution_uT)) {
        const double shown = r.systematic_uT / s;
        if (!(mag_.split_variance(d) > shown * shown)) unresolved.push_back(d);
      }
    }
    mag_.set_unresolved_directions(unresolved);
    return;
  }
  std::vector<StateVec>& rest = directions_;
  rest.clear();
  for (int k = 0; k < 3; ++k) {
    StateVec d = StateVec::Zero();
    d[state::kEarthField + k] = 1.0 / std::sqrt(2.0);
    d[state::kHardIron + k] = -1.0 / std::sqrt(2.0);
    rest.push_back(d);
  }
  mag_.set_unresolved_directions(rest);
}

// P_TT as far as the readings can show it: the filter weighs its readings as white noise, and
// the model's errors that do not average out (eps B) keep the split along each weak
// direction n_j from being known better than (eps B / s_j)^2 (at most the prior's split):
// P + sum_j max(0, floor_j - c_j) n_j n_j^T, its T block. It sizes the heading's sigma, and so
// the trust in it; the filter's own P is left as it is.
Mat3 Estimator::field_covariance_shown() const {
  const Mat3 P_TT = mag_.P().block<3, 3>(state::kEarthField, state::kEarthField);
  if (!observability_.valid || aid_started_ || !(observability_.systematic_uT > 0.0)) return P_TT;
  const ObservabilityResult& r = observability();  // the weak directions: the verdict's
  Mat3 shown = P_TT;
  for (std::size_t j = 0; j < 3; ++j) {
    const StateVec& n = r.weak_directions[j];
    const double s = r.weak_sv[j];
    const double prior = mag_.prior_split_variance(n);
    const double floor = s > 0.0 ? std::min(prior, r.systematic_uT * r.systematic_uT / (s * s)) : prior;
    const double lost = floor - mag_.split_variance(n);
    if (lost > 0.0) shown += lost * (n.segment<3>(state::kEarthField) * n.segment<3>(state::kEarthField).transpose());
  }
  return shown;
}

void Estimator::release_claim(double t_s, std::string reason) {
  mag_.release_hard_iron_claim();
  monitor_.reset();
  observability_ = ObservabilityResult{};
  verdict_ = PendingVerdict{};
  hand_unresolved_directions();
  claim_.state = ClaimState::kReleased;
  claim_.at_s = t_s;
  claim_.reason = std::move(reason);
}

// The known field's test of the first reading (see the header), before it is used.
void Estimator::test_claim(const SensorSample& s, double t_s) {
  const MagFilterSettings& f = mag_.settings();
  if (claim_.state != ClaimState::kHeld || !(f.claim_test_sigmas > 0.0) || !setup_.field_known) return;
  const Vec3 G = gravity_.gravity_body_m_s2();
  const double g = G.norm(), m = s.mag_body_uT.norm();
  if (!(g > 0.0) || !(m > 0.0)) return;
  const double B = setup_.field_aid_magnitude_uT;
  const double sigma_B = std::sqrt(f.hard_iron_prior_uT * f.hard_iron_prior_uT + f.field_variation_uT * f.field_variation_uT +
                                   std::pow(f.soft_iron_sigma * B, 2) + f.r_uT * f.r_uT);
  const double sigma_tilt = std::sqrt(std::max(0.0, gravity_.P().trace())) / g;
  const double sigma_I = sigma_B / std::max(B, 1e-9) + sigma_tilt;
  const double dip = std::asin(std::max(-1.0, std::min(1.0, s.mag_body_uT.dot(G) / (m * g))));
  const double miss_B = std::abs(m - B) / sigma_B, miss_I = std::abs(dip - setup_.field_aid_inclination_rad) / sigma_I;
  char buf[240];
  if (miss_B > f.claim_test_sigmas || miss_I > f.claim_test_sigmas) {
    std::snprintf(buf, sizeof buf,
                  "the first reading's |m| = %.1f uT and dip %.1f deg against the known field's %.1f uT and %.1f deg "
                  "(%.1f and %.1f sigma)",
                  m, deg(dip), B, deg(setup_.field_aid_inclination_rad), miss_B, miss_I);
    release_claim(t_s, buf);
    return;
  }
  std::snprintf(buf, sizeof buf, "the first reading's |m| = %.1f uT and dip %.1f deg agree with the known field's (%.1f and %.1f sigma)",
                m, deg(dip), miss_B, miss_I);
  claim_.state = ClaimState::kConfirmed;
  claim_.at_s = t_s;
  claim_.reason = buf;
}

void Estimator::step(const SensorSample& s, bool evaluate_now) {
  if (s.dt_s > 0.0) {
    const Mat3 A = body_vector_transition(s.gyro_body_rad_s, s.dt_s, mag_.settings().propagation);
    mag_.predict(A, s.gyro_body_rad_s, s.dt_s);
    // A gap: the turn over it was not measured, so A is a guess and T in body axes unknown.
    if (mag_.settings().gap_s > 0.0 && s.dt_s > mag_.settings().gap_s) mag_.forget_field();
    gravity_.predict(A, s.gyro_body_rad_s, s.dt_s);
    if (fallback_on_) fallback_F_uT_ = mul3(A, fallback_F_uT_);
    // The exact transition is the monitor's rotation transposed (bit for bit: Rodrigues'
    // terms of -theta are those of theta, their signs flipped).
    if (mag_.settings().propagation == Propagation::kExact)
      monitor_.push_gyro(s.gyro_body_rad_s, s.dt_s, A.transpose());
    else
      monitor_.push_gyro(s.gyro_body_rad_s, s.dt_s);
  }
  if (s.has_accel) gravity_.update(s.accel_body_m_s2);
  if (s.has_mag) monitor_.push_measurement();
  observability_updated_ = false;
  if (monitor_.due(s.t_s) || evaluate_now) {
    observability_ = monitor_.evaluate(s.t_s, mag_.earth_field_body_uT(), verdict_);  // the verdict when read
    observability_updated_ = true;
    hand_unresolved_directions();
  }
  aid_applied_ = false;
  if (s.has_mag) {
    last_mag_body_uT_ = s.mag_body_uT;
    if (!mag_.first_update_done()) test_claim(s, s.t_s);
    mag_.update(s.mag_body_uT);
    if (mag_.hard_iron_change_last_update()) {
      const bool turning = observability_.valid && observability_.recent_turned >= 1;
      if (claim_.state == ClaimState::kHeld && turning && mag_.settings().claim_test_sigmas > 0.0) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "the readings of the first turns kept failing the gate (%.1f s of turning)",
                      claim_turning_s_);
        release_claim(s.t_s, buf);
        mag_.update(s.mag_body_uT);
      } else {
        // The split counts what the motion shows of the new hard iron. Where a change of the
        // sum the motion cannot split goes to the field, the new hard iron is the one the
        // change's reading gave (dT took its innovation) until motion after the change splits
        // it: the recent attitudes, from before, are forgotten too.
        if (mag_.settings().unresolved_change_to_field)
          monitor_.reset();
        else
          monitor_.forget_before_change();
      }
    }
    if (!aid_started_ && mag_.field_aid_ready()) {
      aid_started_ = mag_.align_with_field_map(gravity_.gravity_body_m_s2(), setup_.field_aid_inclination_rad);
      if (aid_started_) hand_unresolved_directions();
    }
    if (aid_started_) aid_applied_ = mag_.update_field_magnitude();
    const double tau = mag_.settings().fallback_smoothing_s;
    if (tau <= 0.0) {
      fallback_on_ = false;
    } else if (!fallback_on_) {
      fallback_F_uT_ = s.mag_body_uT;
      fallback_on_ = true;
    } else if (!mag_.rejected_last_update()) {
      fallback_F_uT_ += std::min(1.0, (s.t_s - t_last_mag_s_) / tau) * (s.mag_body_uT - fallback_F_uT_);
    }
    t_last_mag_s_ = s.t_s;
  }
  // Turning with the readings passing the gate confirms a held claim.
  if (claim_.state == ClaimState::kHeld && observability_.valid && observability_.recent_turned >= 1) {
    claim_turning_s_ += std::max(0.0, s.dt_s);
    if (claim_turning_s_ >= mag_.settings().claim_confirm_s) {
      claim_.state = ClaimState::kConfirmed;
      claim_.at_s = s.t_s;
      claim_.reason = "its first turns passed the gate";
    }
  }
  attitude_stale_ = true;
}

void Estimator::compute_attitude() const {
  attitude_stale_ = false;
  // A learnt soft iron bends the field the filter carries (T_m = W T): the heading is T's.
  attitude_ = attitude_from_vectors(gravity_.gravity_body_m_s2(), gravity_.P(), mag_.field_without_soft_iron_uT(),
                                    mag_.without_soft_iron(field_covariance_shown()), last_mag_body_uT_, setup_.declination_rad,
                                    rad(mag_.settings().heading_fallback_sigma_deg),
                                    rad(mag_.settings().declination_sigma_deg));
  // The raw reading is not the better heading when it differs from the filter's by more than
  // twice the filter's own sigma: the filter knows a hard iron that moves the raw heading
  // further than the filter can err (its sigma under 60 deg: it knows the field at all).
  if (!attitude_.fused_uses_filter && attitude_.heading_field_sigma_rad < kPi / 3.0 &&
      std::abs(wrap_pi(attitude_.heading_raw_rad - attitude_.euler.yaw_rad)) > 2.0 * attitude_.heading_field_sigma_rad) {
    attitude_.fused_uses_filter = true;
    attitude_.heading_fused_rad = attitude_.euler.yaw_rad;
  }
  if (gravity_.tilt_lowpass_on()) report_tilt(attitude_, gravity_.tilt_gravity_body_m_s2());
  if (fallback_on_) {
    attitude_.heading_fallback_rad =
        wrap_pi(magnetic_heading(fallback_F_uT_, attitude_.tilt) + setup_.declination_rad);
    if (!attitude_.fused_uses_filter) attitude_.heading_fused_rad = attitude_.heading_fallback_rad;
  }
}

}  // namespace magcone
