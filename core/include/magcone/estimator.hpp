// The per-sample pipeline that every front end drives: one gyro step gives
//   A = body_vector_transition(gyro_body_rad_s, dt_s, propagation),
// which predicts both channels (the field filter [T; dT] and the gravity vector G) and
// moves the observability window (ObservabilityMonitor, evaluated every eval_interval_s);
// a new accelerometer sample corrects G; a new magnetometer sample joins the window and,
// with observable_update, the window's unresolved directions are handed to the field
// filter before it is corrected (and then the |T| = B aid when enabled: once its gate
// opens, T is first aligned with the map's magnitude and inclination using G, then
// |T| = B is applied at every magnetometer sample); then attitude_from_vectors(G, P_GG, T,
// P_TT) gives the Euler angles, the heading's 1-sigma, and the same formula on the raw
// reading gives the uncompensated heading, which the fused heading falls back to while
// the filter cannot vouch for its own (with filter.fallback_smoothing_s > 0 the fallback is
// instead F, an estimate of the reading minus dT: F <- A F at every gyro step, F += a (m -
// dT - F) with a = dt_mag / tau at every reading the gate accepts, and F moves with every
// change of dT, so it stays a reading compensated by the current hard iron).
#pragma once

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
};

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
  const AttitudeEstimate& attitude() const { return attitude_; }
  const Mat3& last_transition() const { return mag_.A(); }
  const Vec3& last_mag_body_uT() const { return last_mag_body_uT_; }
  // What the fallback heading is computed from: F (fallback_smoothing_s > 0, once a reading
  // came) or the raw reading.
  const Vec3& fallback_field_body_uT() const { return fallback_on_ ? fallback_F_uT_ : last_mag_body_uT_; }
  bool field_aid_applied() const { return aid_applied_; }
  bool field_aid_started() const { return aid_started_; }
  double declination_rad() const { return setup_.declination_rad; }
  const ObservabilityResult& observability() const { return observability_; }
  const ObservabilityMonitor& monitor() const { return monitor_; }
  bool observability_updated() const { return observability_updated_; }

 private:
  void hand_unresolved_directions();

  MagFilter mag_;
  GravityFilter gravity_;
  ObservabilityMonitor monitor_;
  EstimatorSetup setup_;
  AttitudeEstimate attitude_;
  ObservabilityResult observability_;
  bool observability_updated_ = false;
  Vec3 last_mag_body_uT_ = Vec3::Zero();
  Vec3 fallback_F_uT_ = Vec3::Zero();
  Vec3 fallback_dT_uT_ = Vec3::Zero();  // dT when F was last moved
  bool fallback_on_ = false;
  double t_last_mag_s_ = 0.0;
  bool aid_applied_ = false;
  bool aid_started_ = false;
};

// sigma_M / sigma_B (sigma_M = r_uT): the weight of the aid's row in the observability
// Gramian (0 without it).
double field_aid_weight(const MagFilterSettings& filter, double r_uT);

}  // namespace magcone
