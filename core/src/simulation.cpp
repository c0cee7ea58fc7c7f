// Scenario -> simulation -> step -> snapshot (simulation.hpp).
#include "magcone/simulation.hpp"

#include <stdexcept>

namespace magcone {

namespace {

// Validated, with the Earth field's numbers resolved (from WMM2025 when source is wmm).
Scenario checked(const Scenario& s) {
  const auto problems = validate(s);
  if (!problems.empty()) {
    std::string msg = "invalid scenario:";
    for (const auto& p : problems) msg += "\n  " + p;
    throw std::invalid_argument(msg);
  }
  Scenario out = s;
  out.earth_field = resolve_earth_field(s.earth_field);
  return out;
}

Vec3 field_nav(const EarthFieldSettings& f) {
  return field_nav_from_angles(f.magnitude_uT, rad(f.inclination_deg), rad(f.declination_deg));
}

EstimatorSetup estimator_setup(const Scenario& s) {
  EstimatorSetup e;
  e.gyro_dt_s = 1.0 / s.gyro.rate_hz;
  e.mag_rate_hz = s.magnetometer.rate_hz;
  e.declination_rad = rad(s.earth_field.declination_deg);
  e.field_aid_magnitude_uT = s.earth_field.magnitude_uT + s.filter.field_aid.map_error_uT;
  e.field_aid_inclination_rad = rad(s.earth_field.inclination_deg);
  return e;
}

}  // namespace

void copy_live_settings(Scenario& dst, const Scenario& src) {
  dst.gyro.bias_deg_s = src.gyro.bias_deg_s;
  dst.gyro.noise_deg_s = src.gyro.noise_deg_s;
  dst.gyro.bias_walk_deg_s_sqrt_s = src.gyro.bias_walk_deg_s_sqrt_s;
  dst.gyro.scale_factor_error = src.gyro.scale_factor_error;
  dst.gyro.misalignment = src.gyro.misalignment;
  dst.accelerometer.bias_m_s2 = src.accelerometer.bias_m_s2;
  dst.accelerometer.noise_m_s2 = src.accelerometer.noise_m_s2;
  dst.magnetometer.hard_iron_uT = src.magnetometer.hard_iron_uT;
  dst.magnetometer.soft_iron = src.magnetometer.soft_iron;
  dst.magnetometer.noise_uT = src.magnetometer.noise_uT;
  dst.magnetometer.hard_iron_step_at_s = src.magnetometer.hard_iron_step_at_s;
  dst.magnetometer.hard_iron_step_uT = src.magnetometer.hard_iron_step_uT;
  dst.magnetometer.disturbance_from_s = src.magnetometer.disturbance_from_s;
  dst.magnetometer.disturbance_duration_s = src.magnetometer.disturbance_duration_s;
  dst.magnetometer.disturbance_nav_uT = src.magnetometer.disturbance_nav_uT;
  const double p0 = dst.filter.p0_range_uT;
  dst.filter = src.filter;
  dst.filter.p0_range_uT = p0;
  dst.name = src.name;
  dst.description = src.description;
  dst.lesson = src.lesson;
}

void Simulation::apply_live(const Scenario& edited) {
  Scenario next = scenario_;
  copy_live_settings(next, edited);
  next = checked(next);
  scenario_ = next;
  sensors_.set_error_models(scenario_.gyro, scenario_.accelerometer, scenario_.magnetometer);
  estimator_.set_filter_settings(scenario_.filter,
                                 scenario_.earth_field.magnitude_uT + scenario_.filter.field_aid.map_error_uT);
}

Simulation::Simulation(const Scenario& scenario)
    : scenario_(checked(scenario)),
      dt_s_(1.0 / scenario_.gyro.rate_hz),
      total_samples_(static_cast<std::size_t>(std::floor(scenario_.duration_s * scenario_.gyro.rate_hz + 1e-9)) + 1),
      field_nav_uT_(field_nav(scenario_.earth_field)),
      motion_(scenario_.motion),
      sensors_(scenario_.gyro, scenario_.accelerometer, scenario_.magnetometer, field_nav_uT_),
      estimator_(scenario_.filter, scenario_.gravity_filter, scenario_.observability, estimator_setup(scenario_)),
      convergence_(rad(scenario_.metrics.convergence_threshold_deg)) {
  reset();
}

void Simulation::reset() {
  rng_.reseed(scenario_.seed);
  sensors_.reset();
  estimator_.reset();
  samples_ = 0;
  C_prev_ = motion_.at(0.0).C_nav_body;
  snapshot_ = Snapshot{};
  final_from_s_ = scenario_.duration_s - scenario_.metrics.final_window_s;
  heading_rms_ = heading_raw_rms_ = heading_fused_rms_ = pitch_rms_ = roll_rms_ = tilt_rms_ = RunningRms{};
  nees_mean_ = fused_share_ = consistency_nees_ = consistency_nis_ = consistency_outside_ =
      consistency_heading_nees_ = RunningMean{};
  convergence_ = ConvergenceTracker(rad(scenario_.metrics.convergence_threshold_deg));
}

bool Simulation::step() {
  if (done()) return false;
  const std::size_t k = samples_;
  const double t = static_cast<double>(k) * dt_s_;
  const double dt = k == 0 ? 0.0 : dt_s_;
  const MotionState truth = motion_.at(t);
  const SensorSample sample = sensors_.sample(t, dt, C_prev_, truth.C_nav_body, rng_);
  const bool last = k + 1 == total_samples_;
  estimator_.step(sample, last);

  const MagFilter& mag = estimator_.mag();
  Snapshot& s = snapshot_;
  s.observability_updated = estimator_.observability_updated();

  s.index = k;
  s.t_s = t;
  s.segment = motion_.segment_index(t);
  s.C_nav_body_true = truth.C_nav_body;
  s.euler_true = euler_from_C_nav_body(truth.C_nav_body);
  s.rate_body_true_rad_s = truth.rate_body_rad_s;
  s.field_body_true_uT = scenario_.magnetometer.soft_iron * (truth.C_nav_body.transpose() * field_nav_uT_);
  s.hard_iron_body_true_uT = hard_iron_at(scenario_.magnetometer, t);
  s.gravity_body_true_m_s2 = truth.C_nav_body.transpose() * Vec3(0.0, 0.0, kStandardGravity_m_s2);
  s.sensors = sample;
  copy_estimate(estimator_, s);
  s.errors = attitude_errors(s.euler_est, s.heading_raw_rad, s.gravity_body_est_m_s2, truth.C_nav_body);
  // The fallback is the raw heading unless filter.fallback_smoothing_s smooths it.
  const double fallback_rad = estimator_.attitude().heading_fallback_rad;
  s.heading_fused_err_rad =
      s.fused_uses_filter              ? s.errors.heading_rad
      : fallback_rad == s.heading_raw_rad ? s.errors.heading_raw_rad
                                        : heading_error({fallback_rad, s.euler_est.pitch_rad, s.euler_est.roll_rad}, truth.C_nav_body);
  s.hard_iron_err_uT = (s.hard_iron_body_est_uT - s.hard_iron_body_true_uT).norm();
  StateVec x_true;
  x_true << s.field_body_true_uT, s.hard_iron_body_true_uT;
  s.nees = nees(mag.x() - x_true, mag.P());
  s.heading_outside_3sigma = std::abs(s.errors.heading_rad) > 3.0 * s.heading_sigma_rad;
  if (t + 1e-9 >= scenario_.metrics.consistency_from_s) {
    consistency_nees_.add(s.nees);
    if (sample.has_mag) consistency_nis_.add(s.nis);
    consistency_outside_.add(s.heading_outside_3sigma ? 1.0 : 0.0);
    if (s.heading_sigma_rad > 0.0) consistency_heading_nees_.add(std::pow(s.errors.heading_rad / s.heading_sigma_rad, 2));
  }

  convergence_.add(t, std::abs(s.errors.heading_rad));
  if (t + 1e-9 >= final_from_s_) {
    heading_rms_.add(s.errors.heading_rad);
    heading_raw_rms_.add(s.errors.heading_raw_rad);
    heading_fused_rms_.add(s.heading_fused_err_rad);
    fused_share_.add(s.fused_uses_filter ? 1.0 : 0.0);
    pitch_rms_.add(s.errors.pitch_rad);
    roll_rms_.add(s.errors.roll_rad);
    tilt_rms_.add(s.errors.tilt_rad);
    nees_mean_.add(s.nees);
  }

  C_prev_ = truth.C_nav_body;
  ++samples_;
  return true;
}

void Simulation::run() {
  while (step()) {
  }
}

Summary Simulation::summary() const {
  Summary m;
  m.final_window_s = scenario_.metrics.final_window_s;
  m.heading_err_final_rms_deg = deg(heading_rms_.rms());
  m.heading_err_raw_final_rms_deg = deg(heading_raw_rms_.rms());
  m.heading_err_fused_final_rms_deg = deg(heading_fused_rms_.rms());
  m.fused_filter_share = fused_share_.mean();
  m.pitch_err_final_rms_deg = deg(pitch_rms_.rms());
  m.roll_err_final_rms_deg = deg(roll_rms_.rms());
  m.tilt_err_final_rms_deg = deg(tilt_rms_.rms());
  m.nees_final_mean = nees_mean_.mean();
  m.consistency_from_s = scenario_.metrics.consistency_from_s;
  m.nees_mean = consistency_nees_.mean();
  m.nis_mean = consistency_nis_.mean();
  m.heading_outside_3sigma_share = consistency_outside_.mean();
  m.heading_nees_mean = consistency_heading_nees_.mean();
  m.hard_iron_true_uT = hard_iron_at(scenario_.magnetometer, snapshot_.t_s);
  m.hard_iron_est_uT = estimator_.mag().hard_iron_body_uT();
  m.hard_iron_3sigma_uT = estimator_.mag().hard_iron_3sigma_uT();
  m.hard_iron_err_uT = (m.hard_iron_est_uT - m.hard_iron_true_uT).norm();
  m.converged = convergence_.converged();
  m.convergence_time_s = convergence_.time_s();
  m.convergence_threshold_deg = scenario_.metrics.convergence_threshold_deg;
  m.observability = estimator_.observability();
  m.samples = samples_;
  return m;
}

void copy_estimate(const Estimator& estimator, Snapshot& s) {
  const MagFilter& mag = estimator.mag();
  s.mag_body_uT = estimator.last_mag_body_uT();
  s.euler_est = estimator.attitude().euler;
  s.heading_raw_rad = estimator.attitude().heading_raw_rad;
  s.heading_fused_rad = estimator.attitude().heading_fused_rad;
  s.heading_sigma_rad = estimator.attitude().heading_sigma_rad;
  s.fused_uses_filter = estimator.attitude().fused_uses_filter;
  s.field_body_est_uT = mag.earth_field_body_uT();
  s.hard_iron_body_est_uT = mag.hard_iron_body_uT();
  s.field_3sigma_uT = mag.earth_field_3sigma_uT();
  s.hard_iron_3sigma_uT = mag.hard_iron_3sigma_uT();
  s.gravity_body_est_m_s2 = estimator.gravity().gravity_body_m_s2();
  s.innovation_uT = mag.innovation_uT();
  s.nis = mag.nis();
  s.mag_rejected = mag.rejected_last_update();
  s.hard_iron_changed = mag.hard_iron_change_last_update();
  s.P_trace_uT2 = mag.P().trace();
}

ConeAnalysis Simulation::cone(ConeReading reading, int samples) const {
  const Vec3 m = reading == ConeReading::kRaw ? snapshot_.mag_body_uT
                                              : Vec3(snapshot_.mag_body_uT - snapshot_.hard_iron_body_est_uT);
  return analyse_cone(m, snapshot_.gravity_body_est_m_s2, field_nav_uT_, samples);
}

}  // namespace magcone
