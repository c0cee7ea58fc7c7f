// Replay of a Recording (recording.hpp) through the same Estimator and ObservabilityMonitor
// as the simulator, beside the baselines a user would otherwise pick. Events are the union
// of the two streams in time order, restricted to [t_from, t_to]:
//   gyro/accel sample at t:  dt = t - t_prev, w = gyro_body_rad_s - b_gyro (b_gyro from a
//                            rest period, see GyroBiasSettings); a magnetometer sample at the
//                            same instant joins the same step;
//   magnetometer-only at t:  propagated from t_prev with the gyro sample that covers t (the
//                            next one: sample i is the rate over (t_{i-1}, t_i]), then the
//                            update: every new magnetometer sample updates. Readings are
//                            taken at their stamp minus the magnetometer's lag (below).
// With ground truth (C_true), errors are split as the BROAD benchmark does: the error
// rotation C_est C_true^T in nav axes = twist about the vertical (heading error) times the
// rest (inclination error, the angle of the swing). RMS over [t_from + settle, t_to], rows
// without a valid reference skipped. BROAD's own metric beside it (broad_*): the same errors,
// RMS over the rows the log marks movement == 1 in the whole replayed part (no settle).
// Baselines on the same data, window and gravity estimate:
//   uncompensated  the raw reading, tilt-compensated (attitude.hpp);
//   sphere_fit     m - c, c from fit_sphere over the window's readings;
//   ellipsoid_fit  W (m - c), from fit_ellipsoid over the window;
//   complementary  the invariant complementary filter (complementary_filter.hpp);
//   vqf            VQF (vqf.hpp) with its default parameters on the RAW gyro (it estimates
//                  its own bias: the rest-period bias is not removed for it), gyro and
//                  accelerometer at every IMU sample, the magnetometer whenever a new
//                  sample arrives, with VQF's fixed intervals: the median gyro interval and
//                  the mean interval of the recording's new magnetometer samples (so its
//                  heading gain and timers run at the rate the samples really come); its
//                  own tilt.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "magcone/calibration.hpp"
#include "magcone/complementary_filter.hpp"
#include "magcone/device_profile.hpp"
#include "magcone/estimator.hpp"
#include "magcone/metrics.hpp"
#include "magcone/observability.hpp"
#include "magcone/recording.hpp"
#include "magcone/settings.hpp"
#include "magcone/vqf.hpp"

namespace magcone {

enum class GyroBiasMode { kNone, kDetect, kWindow, kValue };

inline const Choices<GyroBiasMode>& gyro_bias_mode_choices() {
  static const Choices<GyroBiasMode> c{{{GyroBiasMode::kNone, "none"},
                                        {GyroBiasMode::kDetect, "detect"},
                                        {GyroBiasMode::kWindow, "window"},
                                        {GyroBiasMode::kValue, "value"}}};
  return c;
}

// The paper's filter has no gyro-bias state, so a biased gyro turns the field in the model
// while it stands still. The bias is removed before the replay: the mean gyro over a rest
// period, given (window) or detected (the first stretch of detect_window_s or more where the
// per-axis standard deviations of gyro, accelerometer and magnetometer stay under their
// limits: the magnetometer tells rest from a steady spin), or a value measured elsewhere.
struct GyroBiasSettings {
  GyroBiasMode mode = GyroBiasMode::kDetect;
  double window_from_s = 0.0;
  double window_to_s = 0.0;
  Vec3 value_deg_s = Vec3::Zero();
  double detect_window_s = 2.0;
  double detect_max_std_deg_s = 0.5;
  double detect_max_accel_std_m_s2 = 0.1;
  double detect_max_mag_std_uT = 2.0;
  // Re-estimation during the run (modes detect, window, value): whenever the trailing
  // detect_window_s is at rest by the same three limits, its mean gyro updates the bias by a
  // Kalman update (per axis; measurement variance std^2 / n of the window, the bias walking
  // by track_walk_deg_s_sqrt_s in between), one update per fresh window. Causal: a window
  // updates the bias of the samples after it, not its own.
  bool track_rest = false;
  double track_walk_deg_s_sqrt_s = 0.002;
  // When no rest period removes the bias, the filter's model of it (filter.gyro_model.
  // bias_deg_s) is at least this: the device's turn-on bias (DeviceProfile).
  double unremoved_sigma_deg_s = 0.0;
};

template <class V>
void describe(V& v, GyroBiasSettings& s) {
  v.choice("mode", s.mode, gyro_bias_mode_choices(), Meta{"", 0, 0, "none, detect (a rest period), window (a given rest period) or value"});
  v.field("window_from_s", s.window_from_s, Meta{"s", -1e9, 1e9, "rest period start (mode window)"});
  v.field("window_to_s", s.window_to_s, Meta{"s", -1e9, 1e9, "rest period end (mode window)"});
  v.field("value_deg_s", s.value_deg_s, Meta{"deg/s", -1000.0, 1000.0, "bias in the core's body axes (mode value)"});
  v.field("detect_window_s", s.detect_window_s, Meta{"s", 0.1, 1e6, "shortest rest period that counts (mode detect)"});
  v.field("detect_max_std_deg_s", s.detect_max_std_deg_s, Meta{"deg/s", 0.0, 100.0, "largest per-axis gyro standard deviation at rest"});
  v.field("detect_max_accel_std_m_s2", s.detect_max_accel_std_m_s2, Meta{"m/s^2", 0.0, 100.0, "largest per-axis accelerometer standard deviation at rest"});
  v.field("detect_max_mag_std_uT", s.detect_max_mag_std_uT, Meta{"uT", 0.0, 1000.0, "largest per-axis magnetometer standard deviation at rest (a steady spin turns the reading)"});
  v.field("track_rest", s.track_rest, Meta{"", 0, 0, "re-estimate the bias at every rest period during the run (the detect limits over the trailing detect_window_s): a small Kalman update per fresh rest window"});
  v.field("track_walk_deg_s_sqrt_s", s.track_walk_deg_s_sqrt_s, Meta{"deg/s/sqrt(s)", 0.0, 10.0, "how fast the bias may wander between rest periods (track_rest): the variance the tracked bias gains per second"});
  v.field("unremoved_sigma_deg_s", s.unremoved_sigma_deg_s, Meta{"deg/s", 0.0, 1000.0, "when no rest period removes the bias, filter.gyro_model.bias_deg_s is at least this (the device's turn-on bias)"});
}

// A magnetometer's reading lags the gyro's (its own low-pass filter, the bus): a reading
// stamped t is the field at t - delay, and an unmodelled lag turns every fast rotation into
// a field error of |w| delay |T| (200 deg/s, 14 ms: 2 uT), which the filter absorbs into T
// and dT. estimate: the delay that best fits the recording's own kinematics, dm/dt = -w x
// (m - dT) with a constant dT (least squares in dT for each trial delay, searched over
// [-max_s, max_s] in steps of step_s and refined by a parabola through the best three);
// otherwise value_s. Readings are then taken at t - delay.
struct MagDelaySettings {
  bool estimate = false;
  double value_s = 0.0;
  double max_s = 0.1;
  double step_s = 0.001;
};

template <class V>
void describe(V& v, MagDelaySettings& s) {
  v.field("estimate", s.estimate, Meta{"", 0, 0, "estimate the magnetometer's lag behind the gyro from the recording (else value_s)"});
  v.field("value_s", s.value_s, Meta{"s", -1.0, 1.0, "the lag when not estimated: a reading stamped t is the field at t - value_s"});
  v.field("max_s", s.max_s, Meta{"s", 0.0, 1.0, "largest lag searched (either sign)"});
  v.field("step_s", s.step_s, Meta{"s", 1e-5, 0.1, "search step (then refined by a parabola)"});
}

struct MagDelayEstimate {
  bool found = false;
  double delay_s = 0.0;
  std::size_t samples = 0;          // magnetometer derivatives used (|w| large enough)
  double rms_at_delay_uT_s = 0.0;   // fit residual RMS of dm/dt at the delay, and at 0
  double rms_at_zero_uT_s = 0.0;
  std::string note;
};

// The first rest period by the detect limits of g (gyro_bias mode detect's, extended while it
// holds) as the times of its first and last gyro samples; nothing when there is none. Mode
// window over those two times uses the same samples.
std::optional<std::pair<double, double>> find_rest_period(const Recording& recording, const GyroBiasSettings& g);

// The lag search of MagDelaySettings over the whole recording (gyro bias removed first).
MagDelayEstimate estimate_magnetometer_delay(const Recording& recording, const Vec3& gyro_bias_rad_s,
                                             const MagDelaySettings& settings);

struct ReplaySettings {
  double t_from_s = -1e9;  // replay window (clipped to the recording)
  double t_to_s = 1e9;
  double settle_s = 0.0;   // errors count from t_from + settle
  // The device profile the filter's model of the sensors came from (device_profile.hpp);
  // a name for the report, set by apply_device_profile.
  std::string device = "unknown";
  // The field the aid and the heading need: B and inclination for |T| = B, declination for
  // true heading (0 when the reference is aligned with magnetic north, as BROAD's is).
  EarthFieldSettings earth_field;
  // earth_field is the site's (measured, or WMM at the place), not a default: a calibration
  // claim is tested against the first reading (the |T| = B aid is filter.field_aid's).
  bool earth_field_known = false;
  // R from the rest period by the three-sigma rule, and the gyro noise there for the
  // observability threshold, instead of filter.r_uT and observability's floor defaults.
  bool noise_from_rest = true;
  // The nominal intervals the filter's setup takes (they size the observability's gyro-noise
  // floor; VQF runs at fixed intervals): 0 takes the recording's own, the median gyro and
  // magnetometer intervals (VQF: the mean magnetometer interval). A live run fixes them from
  // its first seconds, so that its recording replayed with its settings is the run it was.
  double nominal_gyro_dt_s = 0.0;
  double nominal_mag_dt_s = 0.0;
  GyroBiasSettings gyro_bias;
  MagDelaySettings magnetometer_delay;
  MagFilterSettings filter;
  GravityFilterSettings gravity_filter;
  ObservabilitySettings observability;
  ComplementaryFilterSettings complementary;
  VqfSettings vqf;
};

template <class V>
void describe(V& v, ReplaySettings& s) {
  v.field("t_from_s", s.t_from_s, Meta{"s", -1e9, 1e9, "start of the replay window"});
  v.field("t_to_s", s.t_to_s, Meta{"s", -1e9, 1e9, "end of the replay window"});
  v.field("settle_s", s.settle_s, Meta{"s", 0.0, 1e9, "errors count from t_from_s + settle_s"});
  v.field("device", s.device, Meta{"", 0, 0, "the device profile the sensor model came from (--device; magcone-cli devices)"});
  v.object("earth_field", s.earth_field, Meta{"", 0, 0, "field at the recording site (aid and declination)"});
  v.field("earth_field_known", s.earth_field_known, Meta{"", 0, 0, "earth_field is the site's (measured, or WMM at the place), not a default: a calibration claim is tested against the first reading"});
  v.field("noise_from_rest", s.noise_from_rest, Meta{"", 0, 0, "take R (three-sigma rule) and the gyro noise from the rest period"});
  v.field("nominal_gyro_dt_s", s.nominal_gyro_dt_s, Meta{"s", 0.0, 10.0, "the gyro interval the filter's setup takes (0: the recording's median; a live run fixes it)"});
  v.field("nominal_mag_dt_s", s.nominal_mag_dt_s, Meta{"s", 0.0, 10.0, "the magnetometer interval the filter's setup and VQF take (0: the recording's median, VQF's the mean; a live run fixes it)"});
  v.object("gyro_bias", s.gyro_bias, Meta{"", 0, 0, "gyro bias removal"});
  v.object("magnetometer_delay", s.magnetometer_delay, Meta{"", 0, 0, "the magnetometer's lag behind the gyro"});
  v.object("filter", s.filter, Meta{"", 0, 0, "magnetometer Kalman filter [T; dT]"});
  v.object("gravity_filter", s.gravity_filter, Meta{"", 0, 0, "gravity channel"});
  v.object("observability", s.observability, Meta{"", 0, 0, "windowed observability analysis"});
  v.object("complementary", s.complementary, Meta{"", 0, 0, "complementary-filter baseline"});
  v.object("vqf", s.vqf, Meta{"", 0, 0, "VQF baseline (Laidig and Seel 2023), VQF's default parameters"});
}

// The defaults for a real recording: one set of filter logic for every recording, whatever
// its layout, and the device's facts from its profile (apply_device_profile). For every
// recording: the field's direction indoors known to 3 deg (filter.declination_sigma_deg:
// BROAD's lab field varies 40-46 uT in magnitude, so its direction varies by degrees too),
// and the field's variation over a room 1 uT (filter.field_variation_uT: the observability
// floor); the gyro's white noise measured over the rest period (noise_from_rest), the bias
// again at every later rest (gyro_bias.track_rest); the gravity channel low-passing the
// accelerometer in the nav frame over 1 s (gravity_filter.accel_lowpass_s: a held or carried
// device's own acceleration averages out there) with r = 0.2 m/s^2 (the accelerometer's noise,
// BROAD's at rest 0.07 to 0.11 m/s^2 rms in | |a| - g |, and what the low-pass leaves of a
// hand's acceleration), the tilt reported from a 2.5 s second-order low-pass; beyond the
// paper (issue 11): the magnetometer's lag estimated from the recording (magnetometer_delay),
// the innovation gate with hard-iron change detection (filter.gate), a gyro-carried fallback
// heading (filter.fallback_smoothing_s = 5 s), and a change of the sum along a direction the
// motion has not resolved taken as a change of the field (filter.unresolved_change_to_field).
// How each value was chosen: the README's "Real sensors".
ReplaySettings replay_defaults(const DeviceProfile& device = DeviceProfile{});
// The filter's model of a device from its profile (device_profile.hpp): gyro_model, R, the
// soft iron, the turn-on bias for recordings without a rest, the calibration claim.
void apply_device_profile(const DeviceProfile& device, ReplaySettings& settings);

// Heading and inclination errors of one estimate against the reference.
struct HeadingInclination {
  double heading_rad = 0.0;
  double inclination_rad = 0.0;
};
HeadingInclination split_error(const Mat3& C_est, const Mat3& C_true);
// The two parts alone: the heading needs E's top-left block, the inclination only the
// estimated and true down directions in body axes (so estimates that share a gravity
// estimate share it).
double heading_error_part(const Mat3& C_est, const Mat3& C_true);
double inclination_error_part(const Vec3& down_body_est, const Vec3& down_body_true);

// What was done about the gyro bias.
struct GyroBiasReport {
  GyroBiasMode mode = GyroBiasMode::kNone;
  bool found = false;               // a rest period was used (detect/window)
  double from_s = 0.0, to_s = 0.0;  // that period
  Vec3 bias_rad_s = Vec3::Zero();   // subtracted from every gyro reading (until a rest update)
  Vec3 rest_gyro_std_rad_s = Vec3::Zero();
  double rest_r_uT = 0.0;           // three-sigma magnetometer sigma over the rest period (0: none)
  // track_rest: rest windows used during the run, the bias subtracted now (the end, after
  // a run; bias_rad_s without track_rest) and its 1-sigma.
  int rest_updates = 0;
  Vec3 bias_end_rad_s = Vec3::Zero();
  double bias_sigma_end_rad_s = 0.0;
  double last_rest_to_s = 0.0;      // end of the last rest window used (rest_updates > 0)
  std::string note;                 // why nothing was found, etc.
};

struct BaselineResult {
  std::string name;
  bool available = false;
  std::string note;                 // why not available, or what was fitted
  double heading_rmse_deg = 0.0;    // NaN without a reference
  double inclination_rmse_deg = 0.0;
  double broad_heading_rmse_deg = 0.0;      // NaN without a movement column
  double broad_inclination_rmse_deg = 0.0;
  Vec3 offset_uT = Vec3::Zero();    // fits: the hard-iron estimate
  double radius_uT = 0.0;           // fits: field magnitude as seen
  Mat3 soft_iron = Mat3::Identity();  // ellipsoid fit: W
};

struct ReplaySnapshot {
  double t_s = 0.0;
  bool has_mag = false;
  Vec3 mag_body_uT = Vec3::Zero();  // latest reading
  EulerZYX euler_est;
  double heading_raw_rad = 0.0;
  double heading_sigma_rad = 0.0;   // the filter heading's own 1-sigma
  double nis = 0.0;                 // of the latest magnetometer update
  Vec3 field_body_est_uT = Vec3::Zero();
  Vec3 hard_iron_body_est_uT = Vec3::Zero();
  Vec3 field_3sigma_uT = Vec3::Zero();
  Vec3 hard_iron_3sigma_uT = Vec3::Zero();
  Vec3 gravity_body_est_m_s2 = Vec3::Zero();
  bool has_truth = false;
  Mat3 C_nav_body_true = Mat3::Identity();
  HeadingInclination error;         // filter
  HeadingInclination error_raw;     // uncompensated
  HeadingInclination error_fused;   // filter while trusted, else uncompensated
  bool fused_uses_filter = false;
};

// Where the fused heading came from, from t_s on.
struct HeadingSourceChange {
  double t_s = 0.0;
  HeadingSource source = HeadingSource::kUncompensated;
};

struct ReplaySummary {
  std::string source, format;
  double t_from_s = 0.0, t_to_s = 0.0, settle_s = 0.0;
  std::size_t samples = 0;          // events processed (gyro steps and magnetometer-only updates)
  std::size_t imu_samples = 0, mag_samples = 0, truth_samples_scored = 0;
  bool has_truth = false;
  // heading_rmse_deg: the estimator's output heading (fused: the filter's while its own
  // 1-sigma is under filter.heading_fallback_sigma_deg, else the uncompensated one);
  // heading_rmse_filter_deg: the filter's heading alone, as the paper defines it.
  double heading_rmse_deg = 0.0, inclination_rmse_deg = 0.0, heading_rmse_raw_deg = 0.0;
  double heading_rmse_filter_deg = 0.0, filter_heading_share = 0.0;
  // BROAD's metric (fused heading, its inclination; the filter alone): NaN, with a note,
  // when the log has no movement column.
  double broad_heading_rmse_deg = 0.0, broad_inclination_rmse_deg = 0.0, broad_heading_rmse_filter_deg = 0.0;
  std::size_t broad_samples_scored = 0;
  std::string broad_note;
  // The trust signal, over every replayed sample with a reference: the share of those where
  // the fused heading used the filter whose error exceeded 3 times its own 1-sigma + 2 deg
  // (NaN when the filter was never used), and how many samples used it.
  double trusted_outside_3sigma_share = 0.0;
  std::size_t trusted_samples = 0;
  std::string device_profile;
  ClaimStatus calibration_claim;
  double claim_uT = 0.0;  // the hard iron the claim stated (1 sigma per axis; 0: no claim)
  // The fused heading's source over the run: the first samples' and every change (at most
  // kMaxSourceChanges kept, heading_source_changes counts them all); the filter's share of
  // the replayed samples.
  std::vector<HeadingSourceChange> heading_sources;
  std::size_t heading_source_changes = 0;
  double heading_filter_share_all = 0.0;
  Vec3 hard_iron_est_uT = Vec3::Zero();
  Vec3 hard_iron_3sigma_uT = Vec3::Zero();
  // The soft iron learnt (filter.soft_iron_estimate): whether S was being learnt at the end,
  // and W = E + S in body axes (the reading's field T_m = W T; E when not estimated).
  bool soft_iron_learnt = false;
  Mat3 soft_iron_W = Mat3::Identity();
  double field_magnitude_est_uT = 0.0;     // |T| at the end
  double field_inclination_est_deg = 0.0;  // dip of T below the estimated horizontal at the end
  double r_uT_used = 0.0;
  double nis_mean = 0.0;                   // magnetometer NIS (3 dof) from t_from + settle on
  bool field_aid = false;
  ObservabilityResult observability;        // over the last window
  int observability_rank_min = 6, observability_rank_max = 0;  // over the run
  // Share of the run's windows (evaluations) in each case, and the commonest case: what a
  // recording "is" (a hand-held turn wobbles out of single-axis now and then).
  std::array<double, 3> case_share{};        // no_rotation, single_axis, changing_axis
  ObservabilityCase dominant_case = ObservabilityCase::kNoRotation;
  std::array<double, 3> case_share_aided{};  // the same with the |T| = B aid
  ObservabilityCase dominant_case_aided = ObservabilityCase::kNoRotation;
  GyroBiasReport gyro_bias;
  MagDelayEstimate magnetometer_delay;      // the lag used (estimated or given)
  std::size_t mag_rejected = 0, hard_iron_changes = 0;  // the filter's gate
  std::vector<BaselineResult> baselines;
};

class Replay {
 public:
  static constexpr std::size_t kMaxSourceChanges = 200;
  // Throws std::invalid_argument when the window holds no gyro or magnetometer samples.
  Replay(const Recording& recording, const ReplaySettings& settings);

  bool step();   // one event; false once the window is done
  void run();
  bool done() const { return next_imu_ >= imu_end_ && next_mag_ >= mag_end_; }

  // A recording that grows at its end while it is replayed (a live run appends the samples
  // as they arrive; the Recording must outlive the Replay, as always): extend() takes in what
  // was appended within the window. ready(): the next event is decided, and stepped, as it
  // would be with every later sample present (each stream holds a sample after it, and both
  // reach past it by the magnetometer's lag), so stepping only while ready() and, once the
  // recording is complete, to the end gives the replay of the final recording, event for
  // event. What was set up from the recording at construction (the rest period, the lag
  // estimate, the nominal intervals, the fits) comes from the part there was then: a live run
  // gives it in the settings (mode window, the lag's value, nominal_*_dt_s) and refits.
  void extend();
  bool ready() const;
  // The sphere and ellipsoid baselines fitted again over the window's readings now (the
  // replay of the final recording fits them once, at the start). The filter is not touched.
  void refit_baselines();

  const ReplaySnapshot& snapshot() const { return snapshot_; }
  const Estimator& estimator() const { return estimator_; }
  const ObservabilityResult& observability() const { return estimator_.observability(); }
  const ReplaySettings& settings() const { return settings_; }
  const GyroBiasReport& gyro_bias() const { return bias_; }
  const MagDelayEstimate& magnetometer_delay() const { return delay_; }
  ReplaySummary summary() const;

 private:
  struct Prepared;  // effective settings, bias report and nominal rates (replay.cpp)
  Replay(const Recording& recording, const Prepared& prepared);
  static Prepared prepare(const Recording& recording, const ReplaySettings& settings);

  struct Scored {
    std::string name;
    RunningRms heading, inclination;
    RunningRms broad_heading, broad_inclination;
  };
  void score(const Mat3& C_true, bool movement);
  void track_bias(std::size_t imu_index);
  void fit_baselines();

  // Trailing window of raw readings for track_rest (per-axis sums and sums of squares).
  struct Moments {
    Vec3 s1 = Vec3::Zero(), s2 = Vec3::Zero();
    void add(const Vec3& v, double sign) {
      s1 += sign * v;
      s2 += sign * v.cwiseAbs2();
    }
  };
  std::size_t track_imu_from_ = 0, track_mag_from_ = 0, track_mag_to_ = 0;
  Moments track_gyro_, track_accel_, track_mag_;
  double track_var_rad2_s2_ = 0.0;  // variance of the tracked bias, per axis
  double track_next_from_s_ = 0.0;  // a fresh window starts at or after this
  double track_t_prev_ = 0.0;

  const Recording& rec_;
  ReplaySettings settings_;
  GyroBiasReport bias_;
  MagDelayEstimate delay_;
  double mag_t(std::size_t k) const { return rec_.mag[k].t_s - delay_.delay_s; }
  std::size_t imu_begin_ = 0, imu_end_ = 0, mag_begin_ = 0, mag_end_ = 0;
  std::size_t next_imu_ = 0, next_mag_ = 0, next_truth_ = 0;
  std::size_t next_mag_vqf_ = 0, mag_end_vqf_ = 0;  // VQF's readings, at their own time stamps
  double cos_declination_ = 1.0, sin_declination_ = 0.0;  // the site's, for the scoring: once, not per sample
  Estimator estimator_;
  ComplementaryFilter complementary_;
  Vqf vqf_;
  std::optional<SphereFit> sphere_;
  std::optional<EllipsoidFit> ellipsoid_;
  std::string sphere_note_, ellipsoid_note_;
  bool started_ = false;
  double t_prev_ = 0.0;
  Vec3 gyro_prev_ = Vec3::Zero();
  std::size_t events_ = 0, imu_done_ = 0, mag_done_ = 0;
  ReplaySnapshot snapshot_;
  RunningMean nis_;
  int rank_min_ = 6, rank_max_ = 0;
  std::array<std::size_t, 3> case_count_{}, case_count_aided_{};
  // Fused, filter, uncompensated, sphere, ellipsoid, complementary, vqf.
  std::vector<Scored> scored_;
  std::size_t truth_scored_ = 0, fused_from_filter_ = 0, broad_scored_ = 0;
  std::size_t trusted_ = 0, trusted_outside_ = 0, filter_steps_ = 0;
  std::vector<HeadingSourceChange> sources_;
  std::size_t source_changes_ = 0;
};

}  // namespace magcone
