// The per-sample pipeline that every front end drives: one gyro step gives
//   A = body_vector_transition(gyro_body_rad_s, dt_s, propagation),
// which predicts both channels (the field filter [T; dT] and the gravity vector G);
// a new accelerometer sample corrects G, a new magnetometer sample corrects [T; dT] (and
// the |T| = B aid when enabled: once its gate opens, T is first aligned with the map's
// magnitude and inclination using G, then |T| = B is applied at every magnetometer
// sample); then attitude_from_vectors(G, T, P_TT) gives the Euler angles, the heading's
// 1-sigma, and the same formula on the raw reading gives the uncompensated heading, which
// the fused heading falls back to while the filter cannot vouch for its own.
#pragma once

#include "magcone/attitude.hpp"
#include "magcone/gravity_filter.hpp"
#include "magcone/mag_filter.hpp"
#include "magcone/sensors.hpp"

namespace magcone {

class Estimator {
 public:
  // The map's field (magnitude and inclination) is used only by the |T| = B aid.
  Estimator(const MagFilterSettings& filter, const GravityFilterSettings& gravity,
            double declination_rad, double field_aid_magnitude_uT, double field_aid_inclination_rad);

  void reset();
  void step(const SensorSample& sample);
  // Live retuning (state kept). Switching the aid off forgets that it had started, so
  // switching it on again re-runs the gate and the alignment with the map.
  void set_filter_settings(const MagFilterSettings& filter, double field_aid_magnitude_uT);

  const MagFilter& mag() const { return mag_; }
  const GravityFilter& gravity() const { return gravity_; }
  const AttitudeEstimate& attitude() const { return attitude_; }
  const Mat3& last_transition() const { return mag_.A(); }
  const Vec3& last_mag_body_uT() const { return last_mag_body_uT_; }
  bool field_aid_applied() const { return aid_applied_; }
  bool field_aid_started() const { return aid_started_; }
  double declination_rad() const { return declination_rad_; }

 private:
  MagFilter mag_;
  GravityFilter gravity_;
  double declination_rad_;
  AttitudeEstimate attitude_;
  Vec3 last_mag_body_uT_ = Vec3::Zero();
  double aid_inclination_rad_;
  bool aid_applied_ = false;
  bool aid_started_ = false;
};

}  // namespace magcone
