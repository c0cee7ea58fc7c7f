// The per-sample pipeline that every front end drives: one gyro step gives
//   A = body_vector_transition(gyro_body_rad_s, dt_s, propagation),
// which predicts both channels (the field filter [T; dT] and the gravity vector G) and
// moves the observability monitor (ObservabilityMonitor, evaluated every eval_interval_s;
// its eps = sqrt(soft_iron_sigma^2 + (field_variation_uT / B)^2), without the soft iron when
// the filter learns it); a new accelerometer
// sample corrects G; a new magnetometer sample joins the monitor and, with
// observable_update, the unresolved directions are handed to the field filter before it is
// corrected (and then the |T| = B aid when enabled: once its gate opens, T is first aligned
// with the map's magnitude and inclination using G, then |T| = B is applied at every
// magnetometer sample); a hard iron the gate declares changed (or a released claim) makes
// the monitor forget, so the split counts what the motion showed since. Then (when first
// read after the step) attitude_from_vectors(G, P_GG, T, P_TT) gives the Euler angles and the heading's 1-sigma,
// and the same formula on the raw reading gives the uncompensated heading. The fused heading
// is the filter's while its own 1-sigma (the P_TT part) is under heading_fallback_sigma_deg,
// else the uncompensated reading: never the reading minus an unresolved dT. With
// fallback_smoothing_s > 0 that reading is gyro-carried: F <- A F at every gyro step, F += a
// (m - F) with a = dt_mag / tau at every reading the gate accepts.
// A calibration claim (filter.hard_iron_prior_uT > 0: the hard iron left is small) is tested
// (filter.claim_test_sigmas > 0): with a known field (EstimatorSetup::field_known) the first
// reading's magnitude |m| against B and its dip below the horizontal of G against the
// inclination I, each within claim_test_sigmas of
//   sigma_B = sqrt(p^2 + v^2 + (s B)^2 + r^2),  sigma_I = sigma_B / B + sigma_tilt
// (p the claimed residual, v field_variation_uT, s soft_iron_sigma, r r_uT, sigma_tilt the
// tilt's 1-sigma from P_GG); without one, its first turns: readings that keep failing the
// gate (a change declared) while the body turns (recent_turned) before claim_confirm_s of turning
// have passed. A contradicted claim is released (MagFilter::release_hard_iron_claim) and the
// time and reason kept; a change at rest, or after the claim was confirmed, is a change.
#pragma once

#include <string>
#include <vector>

#include "magcone/attitude.hpp"
#include "magcone/gravity_filter.hpp"
#include "magcone/mag_filter.hpp"
#include "magcone/observability.hpp"
#include "magcone/sensors.hpp"

namespace magcone {

// What the pipeline needs besides the filter settings: the nominal sample rates (they size
// the observability window) and the map's field (magnitude and inclination: the |T| = B
// aid only; declination: true heading).
struct EstimatorSetup {
  double gyro_dt_s = 0.01;
  double mag_rate_hz = 100.0;
  double declination_rad = 0.0;
  double field_aid_magnitude_uT = 50.0;
  double field_aid_inclination_rad = 0.0;
  // The site's field (B and I above) is known, measured or from a model, not a default: a
  // calibration claim is tested against the first reading.
  bool field_known = false;
};

enum class ClaimState { kNone, kHeld, kConfirmed, kReleased };
const char* claim_state_name(ClaimState c);  // "none", "held", "confirmed", "released"

// What became of a calibration claim (filter.hard_iron_prior_uT > 0).
struct ClaimStatus {
  ClaimState state = ClaimState::kNone;
  double at_s = 0.0;   // when it was confirmed or released
  std::string reason;  // what confirmed or released it
};

enum class HeadingSource { kFilter, kUncompensated };
const char* heading_source_name(HeadingSource s);  // "filter", "uncompensated"

class Estimator {
 public:
  Estimator(const MagFilterSettings& filter, const GravityFilterSettings& gravity,
            const ObservabilitySettings& observability, const EstimatorSetup& setup);

  void reset();
  // One sample. evaluate_now forces an observability evaluation (e.g. at a run's end).
  void step(const SensorSample& sample, bool evaluate_now = false);
  // Live retuning (state kept). Switching the aid off forgets that it had started, so
  // switching it on again re-runs the gate and the alignment with the map.
  void set_filter_settings(const MagFilterSettings& filter, double field_aid_magnitude_uT);

  const MagFilter& mag() const { return mag_; }
  const GravityFilter& gravity() const { return gravity_; }
  // The attitude of the last step, computed when first read after it (a step nothing reads
  // costs no attitude): from the state the step left, which only step, reset and
  // set_filter_settings change.
  const AttitudeEstimate& attitude() const {
    if (attitude_stale_) compute_attitude();
    return attitude_;
  }
  const Mat3& last_transition() const { return mag_.A(); }
  const Vec3& last_mag_body_uT() const { return last_mag_body_uT_; }
  // Where the fused heading comes from now, and the claim's fate.
  HeadingSource heading_source() const {
    return attitude().fused_uses_filter ? HeadingSource::kFilter : HeadingSource::kUncompensated;
  }
  const ClaimStatus& claim() const { return claim_; }
  // What the fallback heading is computed from: F (fallback_smoothing_s > 0, once a reading
  // came) or the raw reading.
  const Vec3& fallback_field_body_uT() const { return fallback_on_ ? fallback_F_uT_ : last_mag_body_uT_; }
  bool field_aid_applied() const { return aid_applied_; }
  bool field_aid_started() const { return aid_started_; }
  double declination_rad() const { return setup_.declination_rad; }
  // The last evaluation; its verdict's decomposition (PendingVerdict) is completed when first
  // read, as the attitude is.
  const ObservabilityResult& observability() const {
    if (verdict_.pending) ObservabilityMonitor::complete(observability_, verdict_);
    return observability_;
  }
  const ObservabilityMonitor& monitor() const { return monitor_; }
  bool observability_updated() const { return observability_updated_; }

 private:
  void hand_unresolved_directions();
  double mag_model_error() const;
  Mat3 field_covariance_shown() const;
  void compute_attitude() const;
  void test_claim(const SensorSample& s, double t_s);
  void release_claim(double t_s, std::string reason);

  MagFilter mag_;
  GravityFilter gravity_;
  ObservabilityMonitor monitor_;
  EstimatorSetup setup_;
  mutable AttitudeEstimate attitude_;
  mutable bool attitude_stale_ = false;
  mutable ObservabilityResult observability_;
  mutable PendingVerdict verdict_;
  std::vector<StateVec> directions_;  // what hand_unresolved_directions hands over (its storage kept)
  bool observability_updated_ = false;
  Vec3 last_mag_body_uT_ = Vec3::Zero();
  Vec3 fallback_F_uT_ = Vec3::Zero();
  bool fallback_on_ = false;
  ClaimStatus claim_;
  double claim_turning_s_ = 0.0;  // time turning (recent_turned) while the claim is held
  double t_last_mag_s_ = 0.0;
  bool aid_applied_ = false;
  bool aid_started_ = false;
};

// sigma_M / sigma_B (sigma_M = r_uT): the weight of the aid's row in the observability
// Gramian (0 without it).
double field_aid_weight(const MagFilterSettings& filter, double r_uT);

}  // namespace magcone
