// The stepping API that the CLI and the GUI drive (scenario -> simulation -> step ->
// snapshot). One step is one gyro sample at t_k = k / gyro.rate_hz, k = 0..N:
//   truth:   C_k = motion.at(t_k),  T_true = C_k^T T_nav,  G_true = C_k^T (0, 0, g);
//   sensors: SensorSimulator.sample(t_k, dt, C_{k-1}, C_k)  (k = 0: no gyro step, dt = 0);
//   filter:  Estimator.step(sample)  (both channels, the observability window, attitude;
//            the window is evaluated every eval_interval_s and at the last sample);
//   metrics: errors against truth, online RMS over the final window and convergence time;
//            consistency from metrics.consistency_from_s on: NEES = e^T P^-1 e of the six
//            states (chi-square with 6 dof when P is honest), NIS of the magnetometer
//            innovations (3 dof), and the share of samples whose heading error is outside
//            three times the filter's own heading sigma.
// No globals: everything lives in the Simulation, and reset() replays the same run
// (with the settings in force at that moment, live changes included).
#pragma once

#include <cstddef>
#include <string>

#include "magcone/cone.hpp"
#include "magcone/estimator.hpp"
#include "magcone/metrics.hpp"
#include "magcone/motion.hpp"
#include "magcone/observability.hpp"
#include "magcone/rng.hpp"
#include "magcone/sensors.hpp"
#include "magcone/settings.hpp"

namespace magcone {

struct Snapshot {
  std::size_t index = 0;
  double t_s = 0.0;
  int segment = 0;
  // Truth.
  Mat3 C_nav_body_true = Mat3::Identity();
  EulerZYX euler_true;
  Vec3 rate_body_true_rad_s = Vec3::Zero();
  Vec3 field_body_true_uT = Vec3::Zero();      // W_soft * C^T T_nav: what the filter's T can reach
  Vec3 hard_iron_body_true_uT = Vec3::Zero();
  Vec3 gravity_body_true_m_s2 = Vec3::Zero();
  // Sensors (this step's sample; mag_body_uT holds the latest reading).
  SensorSample sensors;
  Vec3 mag_body_uT = Vec3::Zero();
  // Estimate.
  EulerZYX euler_est;
  double heading_raw_rad = 0.0;
  double heading_fused_rad = 0.0;    // filter heading while trusted, else the raw one
  double heading_sigma_rad = 0.0;    // the filter heading's own 1-sigma
  bool fused_uses_filter = false;
  Vec3 field_body_est_uT = Vec3::Zero();
  Vec3 hard_iron_body_est_uT = Vec3::Zero();
  Vec3 field_3sigma_uT = Vec3::Zero();
  Vec3 hard_iron_3sigma_uT = Vec3::Zero();
  Vec3 gravity_body_est_m_s2 = Vec3::Zero();
  Vec3 innovation_uT = Vec3::Zero();
  double nis = 0.0;                  // of the latest magnetometer update
  bool mag_rejected = false;         // the latest reading failed the gate (filter.gate)
  bool hard_iron_changed = false;    // ... and the gate declared a hard-iron change with it
  double P_trace_uT2 = 0.0;
  // Errors.
  AttitudeErrors errors;
  double heading_fused_err_rad = 0.0;
  double hard_iron_err_uT = 0.0;
  double nees = 0.0;
  bool heading_outside_3sigma = false;  // |heading error| > 3 heading_sigma_rad
  bool observability_updated = false;
};

struct Summary {
  double final_window_s = 0.0;
  double heading_err_final_rms_deg = 0.0;
  double heading_err_raw_final_rms_deg = 0.0;
  double heading_err_fused_final_rms_deg = 0.0;
  double fused_filter_share = 0.0;   // fraction of the final window where the fused heading is the filter's
  double pitch_err_final_rms_deg = 0.0;
  double roll_err_final_rms_deg = 0.0;
  double tilt_err_final_rms_deg = 0.0;
  double nees_final_mean = 0.0;
  // Over [metrics.consistency_from_s, end]:
  double consistency_from_s = 0.0;
  double nees_mean = 0.0;                     // 6 dof
  double nis_mean = 0.0;                      // 3 dof
  double heading_outside_3sigma_share = 0.0;  // of the filter heading
  double heading_nees_mean = 0.0;             // (heading error / heading sigma)^2, 1 dof
  Vec3 hard_iron_true_uT = Vec3::Zero();
  Vec3 hard_iron_est_uT = Vec3::Zero();
  Vec3 hard_iron_3sigma_uT = Vec3::Zero();
  double hard_iron_err_uT = 0.0;
  bool converged = false;
  double convergence_time_s = 0.0;  // meaningful when converged
  double convergence_threshold_deg = 0.0;
  ObservabilityResult observability;
  std::size_t samples = 0;
};

// Which reading the uncertainty cone is built from: the raw magnetometer, or the reading
// with the estimated hard iron removed (m - dT_est).
enum class ConeReading { kRaw, kCompensated };

// The settings a running simulation can take on the fly (Simulation::apply_live): the
// sensors' error models (gyro bias, noise, bias walk, scale factor; accelerometer bias and
// noise; hard iron, soft iron, magnetometer noise) and the filter's tuning (propagation
// form, q, r, heading fallback, the whole |T| = B aid). Copies exactly those fields from
// src into dst. Everything else (motion, Earth field, rates, ranges, duration, seed, P0,
// the gravity channel, observability window, metrics) changes the run from t = 0: a
// front end compares copy_live_settings(running, edited) with edited to know which.
void copy_live_settings(Scenario& dst, const Scenario& src);

// The estimate part of a Snapshot (mag_body_uT, euler_est through P_trace_uT2) from an
// Estimator: the simulation and the lab's replay of a recording fill it the same way.
void copy_estimate(const Estimator& estimator, Snapshot& s);

class Simulation {
 public:
  // Throws std::invalid_argument naming every problem validate() finds.
  explicit Simulation(const Scenario& scenario);

  void reset();
  // Takes the live fields of `edited` (copy_live_settings) from the next step on; the
  // truth, filter state and history so far are kept. Throws std::invalid_argument when the
  // result does not validate (the simulation is then unchanged).
  void apply_live(const Scenario& edited);
  bool step();       // one sample; false (and nothing done) once the run is complete
  void run();        // step to the end
  bool done() const { return samples_ >= total_samples_; }

  double time_s() const { return snapshot_.t_s; }
  double dt_s() const { return dt_s_; }
  std::size_t samples() const { return samples_; }
  std::size_t total_samples() const { return total_samples_; }

  const Scenario& scenario() const { return scenario_; }
  const Snapshot& snapshot() const { return snapshot_; }
  const Estimator& estimator() const { return estimator_; }
  const ObservabilityResult& observability() const { return estimator_.observability(); }
  const MotionProfile& motion() const { return motion_; }
  const Vec3& field_nav_uT() const { return field_nav_uT_; }
  Summary summary() const;
  // The cone of the latest reading against the scenario's nav field, cut by the estimated
  // pitch and closed by the estimated gravity (cone.hpp).
  ConeAnalysis cone(ConeReading reading, int samples = 72) const;

 private:
  Scenario scenario_;
  double dt_s_;
  std::size_t total_samples_;
  Vec3 field_nav_uT_;
  MotionProfile motion_;
  SensorSimulator sensors_;
  Estimator estimator_;
  Rng rng_;
  std::size_t samples_ = 0;
  Mat3 C_prev_ = Mat3::Identity();
  Snapshot snapshot_;
  // Online metrics.
  double final_from_s_ = 0.0;
  RunningRms heading_rms_, heading_raw_rms_, heading_fused_rms_, pitch_rms_, roll_rms_, tilt_rms_;
  RunningMean nees_mean_, fused_share_, consistency_nees_, consistency_nis_, consistency_outside_,
      consistency_heading_nees_;
  ConvergenceTracker convergence_;
};

}  // namespace magcone
