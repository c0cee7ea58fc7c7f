// Settings of every component, with documented defaults, and one describe() per struct that
// lists its fields (name, unit, range, meaning) for any visitor: the JSON reader and writer
// (core/io), the README settings table and the GUI all walk the same list, so the scenario
// JSON mirrors these structs exactly.
//
// A visitor V provides:
//   v.field(name, T& value, const Meta&)            T = double, int, std::uint64_t, bool,
//                                                   std::string, Vec3, Mat3
//   v.choice(name, E& value, const Choices<E>&, const Meta&)   enumerations, as strings
//   v.object(name, S& sub, const Meta&)             nested struct (calls describe(v, sub))
//   v.list(name, std::vector<S>& items, const Meta&)
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "magcone/conventions.hpp"

namespace magcone {

// What a visitor learns about one field. min/max bound every component of vectors and
// matrices; for text and flags they are unused.
struct Meta {
  const char* unit;
  double min;
  double max;
  const char* doc;
};

template <class E>
struct Choices {
  std::vector<std::pair<E, const char*>> items;
  const char* name_of(E e) const {
    for (const auto& [value, name] : items)
      if (value == e) return name;
    return "?";
  }
};

constexpr double kBig = 1e9;

// ---------------------------------------------------------------------------------------
// Earth's magnetic field at the vehicle: given by its three numbers (source manual), or
// from the WMM2025 geomagnetic model at a place and date (source wmm, wmm.hpp), in which
// case magnitude, inclination and declination are computed and the |T| = B aid takes B
// from the model. T_nav = field_nav_from_angles(magnitude, inclination, declination).
enum class FieldSource { kManual, kWmm };

inline const Choices<FieldSource>& field_source_choices() {
  static const Choices<FieldSource> c{{{FieldSource::kManual, "manual"}, {FieldSource::kWmm, "wmm"}}};
  return c;
}

struct EarthFieldSettings {
  FieldSource source = FieldSource::kManual;
  double magnitude_uT = 50.0;     // total intensity B
  double inclination_deg = 66.0;  // dip below the horizontal, positive down (north hemisphere)
  double declination_deg = 0.0;   // magnetic north east of true north
  double latitude_deg = 50.45;    // geodetic (source wmm); default Kyiv
  double longitude_deg = 30.52;
  double altitude_m = 180.0;      // above the WGS-84 ellipsoid
  double decimal_year = 2026.5;
};

template <class V>
void describe(V& v, EarthFieldSettings& s) {
  v.choice("source", s.source, field_source_choices(), Meta{"", 0, 0, "manual (the three numbers below) or wmm (WMM2025 at the place and date below)"});
  v.field("magnitude_uT", s.magnitude_uT, Meta{"uT", 1.0, 1000.0, "total intensity B of the Earth's field (manual)"});
  v.field("inclination_deg", s.inclination_deg, Meta{"deg", -90.0, 90.0, "dip angle, positive when the field points down (manual)"});
  v.field("declination_deg", s.declination_deg, Meta{"deg", -180.0, 180.0, "magnetic north east of true north (manual)"});
  v.field("latitude_deg", s.latitude_deg, Meta{"deg", -90.0, 90.0, "geodetic latitude (wmm)"});
  v.field("longitude_deg", s.longitude_deg, Meta{"deg", -180.0, 360.0, "longitude, east positive (wmm)"});
  v.field("altitude_m", s.altitude_m, Meta{"m", -1000.0, 850000.0, "altitude above the WGS-84 ellipsoid (wmm)"});
  v.field("decimal_year", s.decimal_year, Meta{"yr", 2025.0, 2030.0, "date as a decimal year, within WMM2025's validity (wmm)"});
}

// The field's three numbers: as given, or evaluated from WMM2025 (settings.cpp).
EarthFieldSettings resolve_earth_field(const EarthFieldSettings& field);

// ---------------------------------------------------------------------------------------
// Motion: the true attitude C_nav_body(t) and body rate w_body(t) come from a sequence of
// segments started at the initial attitude; each segment continues from where the previous
// one ended, and the last one runs on to the end of the scenario.
enum class SegmentType { kStatic, kSpin, kTumble, kHarmonic };

inline const Choices<SegmentType>& segment_type_choices() {
  static const Choices<SegmentType> c{{{SegmentType::kStatic, "static"},
                                       {SegmentType::kSpin, "spin"},
                                       {SegmentType::kTumble, "tumble"},
                                       {SegmentType::kHarmonic, "harmonic"}}};
  return c;
}

// One Euler angle of a harmonic segment: angle(tau) = start + rate*tau + amplitude*(sin(2 pi f tau + phase) - sin(phase)).
struct HarmonicAngle {
  double amplitude_deg = 0.0;
  double frequency_hz = 0.0;
  double phase_deg = 0.0;
  double rate_deg_s = 0.0;
};

template <class V>
void describe(V& v, HarmonicAngle& s) {
  v.field("amplitude_deg", s.amplitude_deg, Meta{"deg", -180.0, 180.0, "amplitude of the sine"});
  v.field("frequency_hz", s.frequency_hz, Meta{"Hz", 0.0, 50.0, "frequency of the sine"});
  v.field("phase_deg", s.phase_deg, Meta{"deg", -360.0, 360.0, "phase of the sine at the segment start"});
  v.field("rate_deg_s", s.rate_deg_s, Meta{"deg/s", -3600.0, 3600.0, "steady rate added to the angle"});
}

struct MotionSegment {
  SegmentType type = SegmentType::kSpin;
  double duration_s = 60.0;
  // spin: w_body = rate * axis (fixed body axis). tumble: the body spins about axis_body at
  // rate_deg_s while that spin is itself carried round axis2_body at rate2_deg_s, so the
  // rotation axis keeps changing: C(tau) = C0 * exp([a1 x] w1 tau) * exp([a2 x] w2 tau).
  Vec3 axis_body = Vec3::UnitX();
  double rate_deg_s = 30.0;
  Vec3 axis2_body = Vec3::UnitZ();
  double rate2_deg_s = 20.0;
  HarmonicAngle yaw, pitch, roll;  // harmonic: Euler angles (ZYX) as functions of time
};

template <class V>
void describe(V& v, MotionSegment& s) {
  v.choice("type", s.type, segment_type_choices(), Meta{"", 0, 0, "static, spin (one fixed body axis), tumble (axis keeps changing) or harmonic (Euler-angle sines)"});
  v.field("duration_s", s.duration_s, Meta{"s", 0.0, 1e7, "length of the segment; the last segment runs on to the end"});
  switch (s.type) {
    case SegmentType::kStatic:
      break;
    case SegmentType::kSpin:
      v.field("axis_body", s.axis_body, Meta{"", -1e3, 1e3, "spin axis in body axes (normalised)"});
      v.field("rate_deg_s", s.rate_deg_s, Meta{"deg/s", -3600.0, 3600.0, "spin rate about the axis"});
      break;
    case SegmentType::kTumble:
      v.field("axis_body", s.axis_body, Meta{"", -1e3, 1e3, "primary spin axis in body axes (normalised)"});
      v.field("rate_deg_s", s.rate_deg_s, Meta{"deg/s", -3600.0, 3600.0, "primary spin rate"});
      v.field("axis2_body", s.axis2_body, Meta{"", -1e3, 1e3, "secondary axis in body axes that carries the primary spin round (normalised)"});
      v.field("rate2_deg_s", s.rate2_deg_s, Meta{"deg/s", -3600.0, 3600.0, "secondary rate"});
      break;
    case SegmentType::kHarmonic:
      v.object("yaw", s.yaw, Meta{"", 0, 0, "yaw (heading) angle law"});
      v.object("pitch", s.pitch, Meta{"", 0, 0, "pitch angle law"});
      v.object("roll", s.roll, Meta{"", 0, 0, "roll angle law"});
      break;
  }
}

struct MotionSettings {
  Vec3 initial_euler_deg = Vec3(30.0, 10.0, -5.0);  // yaw, pitch, roll (ZYX) at t = 0
  std::vector<MotionSegment> segments{MotionSegment{}};
};

template <class V>
void describe(V& v, MotionSettings& s) {
  v.field("initial_euler_deg", s.initial_euler_deg, Meta{"deg", -360.0, 360.0, "[yaw, pitch, roll] at t = 0 (ZYX)"});
  v.list("segments", s.segments, Meta{"", 0, 0, "motion segments, in order"});
}

// ---------------------------------------------------------------------------------------
// Sensors. Each reading is taken at the gyro's sample instants; slower sensors take the
// samples nearest their own rate.
// gyro_body_rad_s = (E + diag(scale_factor_error) + misalignment) * w_mean + bias(t) + n,
// n ~ N(0, noise^2), with w_mean the exact mean rate over the sample interval; bias(t)
// random-walks; misalignment holds the cross-axis coupling (off-diagonal, small angles).
struct GyroSettings {
  double rate_hz = 100.0;
  Vec3 bias_deg_s = Vec3::Zero();
  double noise_deg_s = 0.05;             // white noise, standard deviation per sample
  double bias_walk_deg_s_sqrt_s = 0.0;   // bias random walk: sigma growth per sqrt(second)
  Vec3 scale_factor_error = Vec3::Zero();  // fraction: 0.01 reads 1 % high
  Mat3 misalignment = Mat3::Zero();      // cross-axis coupling M (rad), zero diagonal
  double range_deg_s = 2000.0;           // output clipped to +-range per axis
};

template <class V>
void describe(V& v, GyroSettings& s) {
  v.field("rate_hz", s.rate_hz, Meta{"Hz", 1.0, 10000.0, "sample rate; sets the filter step dt_s = 1/rate_hz"});
  v.field("bias_deg_s", s.bias_deg_s, Meta{"deg/s", -100.0, 100.0, "constant bias per axis"});
  v.field("noise_deg_s", s.noise_deg_s, Meta{"deg/s", 0.0, 100.0, "white noise, standard deviation per sample"});
  v.field("bias_walk_deg_s_sqrt_s", s.bias_walk_deg_s_sqrt_s, Meta{"deg/s/sqrt(s)", 0.0, 10.0, "bias random walk intensity"});
  v.field("scale_factor_error", s.scale_factor_error, Meta{"1", -0.5, 0.5, "scale-factor error per axis (0.01 = 1 % high)"});
  v.field("misalignment", s.misalignment, Meta{"rad", -0.5, 0.5, "cross-axis coupling M (rows; off-diagonal, the diagonal must be 0): w_meas += M w"});
  v.field("range_deg_s", s.range_deg_s, Meta{"deg/s", 1.0, 1e5, "measurement range; readings clip at +-range"});
}

// accel_body_m_s2 = -G_body + bias + n  (specific force of a vehicle that only rotates).
struct AccelerometerSettings {
  double rate_hz = 100.0;
  Vec3 bias_m_s2 = Vec3::Zero();
  double noise_m_s2 = 0.02;
  double range_m_s2 = 16.0 * kStandardGravity_m_s2;
};

template <class V>
void describe(V& v, AccelerometerSettings& s) {
  v.field("rate_hz", s.rate_hz, Meta{"Hz", 0.01, 10000.0, "sample rate (at most the gyro's)"});
  v.field("bias_m_s2", s.bias_m_s2, Meta{"m/s^2", -50.0, 50.0, "constant bias per axis"});
  v.field("noise_m_s2", s.noise_m_s2, Meta{"m/s^2", 0.0, 50.0, "white noise, standard deviation per sample"});
  v.field("range_m_s2", s.range_m_s2, Meta{"m/s^2", 1.0, 2000.0, "measurement range; readings clip at +-range"});
}

// mag_body_uT = clip(W_soft * T_body + hard_iron_body_uT + n),  n ~ N(0, noise^2 E).
struct MagnetometerSettings {
  double rate_hz = 100.0;
  Vec3 hard_iron_uT = Vec3(15.0, -10.0, 25.0);
  Mat3 soft_iron = Mat3::Identity();
  double noise_uT = 0.3;
  double range_uT = 800.0;
  // Beyond a constant hard iron (issue 11): from hard_iron_step_at_s on (negative: never)
  // the vehicle's own field is hard_iron_uT + hard_iron_step_uT (a magnet attached, a part
  // magnetised); a magnet in the room adds disturbance_nav_uT, fixed in nav axes, from
  // disturbance_from_s for disturbance_duration_s (the vehicle passing it).
  double hard_iron_step_at_s = -1.0;
  Vec3 hard_iron_step_uT = Vec3::Zero();
  double disturbance_from_s = -1.0;
  double disturbance_duration_s = 0.0;
  Vec3 disturbance_nav_uT = Vec3::Zero();
};

// The hard iron and the room's disturbance at time t (MagnetometerSettings).
inline Vec3 hard_iron_at(const MagnetometerSettings& m, double t_s) {
  return m.hard_iron_step_at_s >= 0.0 && t_s >= m.hard_iron_step_at_s ? Vec3(m.hard_iron_uT + m.hard_iron_step_uT)
                                                                       : m.hard_iron_uT;
}
inline Vec3 disturbance_nav_at(const MagnetometerSettings& m, double t_s) {
  const bool on = m.disturbance_from_s >= 0.0 && t_s >= m.disturbance_from_s &&
                  t_s < m.disturbance_from_s + m.disturbance_duration_s;
  return on ? m.disturbance_nav_uT : Vec3::Zero();
}

template <class V>
void describe(V& v, MagnetometerSettings& s) {
  v.field("rate_hz", s.rate_hz, Meta{"Hz", 0.01, 10000.0, "sample rate (at most the gyro's)"});
  v.field("hard_iron_uT", s.hard_iron_uT, Meta{"uT", -1000.0, 1000.0, "vehicle's own constant field dT in body axes"});
  v.field("soft_iron", s.soft_iron, Meta{"1", -10.0, 10.0, "soft-iron matrix W_soft (rows), identity = none"});
  v.field("noise_uT", s.noise_uT, Meta{"uT", 0.0, 100.0, "white noise sigma per axis"});
  v.field("range_uT", s.range_uT, Meta{"uT", 1.0, 1e5, "measurement range; readings clip at +-range"});
  v.field("hard_iron_step_at_s", s.hard_iron_step_at_s, Meta{"s", -1.0, 1e7, "the hard iron changes by hard_iron_step_uT at this time (negative: never)"});
  v.field("hard_iron_step_uT", s.hard_iron_step_uT, Meta{"uT", -1000.0, 1000.0, "change of the hard iron (a magnet attached)"});
  v.field("disturbance_from_s", s.disturbance_from_s, Meta{"s", -1.0, 1e7, "a magnet in the room adds its field from this time (negative: never)"});
  v.field("disturbance_duration_s", s.disturbance_duration_s, Meta{"s", 0.0, 1e7, "for this long"});
  v.field("disturbance_nav_uT", s.disturbance_nav_uT, Meta{"uT", -1000.0, 1000.0, "its field, fixed in nav axes (NED)"});
}

// ---------------------------------------------------------------------------------------
// The paper's magnetometer filter, x = [T; dT] (see state_layout.hpp and mag_filter.hpp).
enum class Propagation { kExact, kFirstOrder };

inline const Choices<Propagation>& propagation_choices() {
  static const Choices<Propagation> c{{{Propagation::kExact, "exact"}, {Propagation::kFirstOrder, "first_order"}}};
  return c;
}

// The "magnetic map" aid: the pseudo-measurement |T| = B with B the field magnitude at the
// vehicle's location (from the scenario's Earth field here, from a model later).
struct FieldAidSettings {
  bool enabled = false;
  double sigma_uT = 0.5;       // trust in the map's B, per magnetometer sample
  double map_error_uT = 0.0;   // the map's B minus the true B (to show what a wrong map does)
  double gate_uT = 1.0;        // start once T is known to this (1 sigma) in all but one direction
};

template <class V>
void describe(V& v, FieldAidSettings& s) {
  v.field("enabled", s.enabled, Meta{"", 0, 0, "use |T| = B as an extra measurement"});
  v.field("sigma_uT", s.sigma_uT, Meta{"uT", 1e-3, 100.0, "standard deviation given to the |T| = B measurement"});
  v.field("map_error_uT", s.map_error_uT, Meta{"uT", -100.0, 100.0, "error of the map's B (map minus truth)"});
  v.field("gate_uT", s.gate_uT, Meta{"uT", 1e-3, 1e4, "the aid starts once T is known to this 1-sigma in all but its weakest direction"});
}

// Beyond the paper, for real magnetometers (issue 11): an innovation test on each reading,
// and a hard iron that may change. A reading whose NIS exceeds nis_gate (chi-square, 3 dof)
// is not used: T and dT are only propagated, the gyro carries the heading. When readings
// keep failing the test for change_after_s (net of twice the time they pass), a constant dT cannot explain them: the hard
// iron has changed (a magnet switched on or off, a field that moved with the vehicle), so
// dT's covariance is re-inflated by the innovation's size (plus change_sigma_uT^2) and that
// reading is taken in full, the observability projection set aside for it: T, known from
// before, keeps its value and the step goes into dT.
struct MagGateSettings {
  bool enabled = false;
  double nis_gate = 16.27;      // chi-square 3 dof, 99.9 %
  // A magnet passing by fails the test for a second or two; one attached to the vehicle
  // stays. The run counts rejected time less twice the accepted, so readings that pass now
  // and then do not end a lasting change.
  double change_after_s = 3.0;
  double change_sigma_uT = 2.0; // added to the re-inflated dT 1-sigma
};

template <class V>
void describe(V& v, MagGateSettings& s) {
  v.field("enabled", s.enabled, Meta{"", 0, 0, "innovation (chi-square) test on every reading; a lasting failure re-inflates dT"});
  v.field("nis_gate", s.nis_gate, Meta{"1", 1.0, 1e6, "readings with NIS above this are not used (chi-square, 3 dof: 16.27 is 99.9 %)"});
  v.field("change_after_s", s.change_after_s, Meta{"s", 0.0, 1e6, "rejected this long (less twice the time accepted): the hard iron has changed and is relearnt"});
  v.field("change_sigma_uT", s.change_sigma_uT, Meta{"uT", 0.0, 1e4, "added to the innovation's size in the re-inflated dT 1-sigma"});
}

// What the filter assumes about its gyro (1-sigma sizes; none of them is estimated):
//   w_meas = (E + S + M) w + b(t) + n,  S = diag(scale factor), M = misalignment,
//   b(t) = b_0 + a random walk, n white. process_noise.hpp turns this into the Q of every
// body-frame vector the gyro propagates (T, G), and the observability floor uses it to
// decide which turns gyro errors could have faked.
struct GyroErrorModel {
  double noise_deg_s = 0.05;             // white noise per sample
  double bias_deg_s = 0.0;               // constant bias left after calibration, per axis
  double bias_walk_deg_s_sqrt_s = 0.0;   // bias random walk (instability)
  double scale_factor = 0.0;             // scale-factor error per axis, fraction
  double misalignment_rad = 0.0;         // cross-axis coupling per off-diagonal entry
};

template <class V>
void describe(V& v, GyroErrorModel& s) {
  v.field("noise_deg_s", s.noise_deg_s, Meta{"deg/s", 0.0, 100.0, "white noise, standard deviation per sample"});
  v.field("bias_deg_s", s.bias_deg_s, Meta{"deg/s", 0.0, 100.0, "1-sigma per axis of the bias left uncorrected"});
  v.field("bias_walk_deg_s_sqrt_s", s.bias_walk_deg_s_sqrt_s, Meta{"deg/s/sqrt(s)", 0.0, 10.0, "bias random walk intensity"});
  v.field("scale_factor", s.scale_factor, Meta{"1", 0.0, 0.5, "1-sigma scale-factor error per axis (0.01 = 1 %)"});
  v.field("misalignment_rad", s.misalignment_rad, Meta{"rad", 0.0, 0.5, "1-sigma cross-axis coupling per off-diagonal entry"});
}

// Process noise of the body-frame vectors: the paper's constant Q = q E on the T block (and
// q E on G), or Q derived from the gyro error model (process_noise.hpp).
enum class ProcessModel { kConstant, kGyroErrors };

inline const Choices<ProcessModel>& process_model_choices() {
  static const Choices<ProcessModel> c{{{ProcessModel::kConstant, "constant"}, {ProcessModel::kGyroErrors, "gyro_errors"}}};
  return c;
}

struct MagFilterSettings {
  Propagation propagation = Propagation::kExact;  // T_{i+1} = exp(-[w x] dt) T_i, or (E - [w x] dt) T_i
  ProcessModel process_model = ProcessModel::kGyroErrors;
  double q_uT2 = 1.27e-7;     // constant model: D_pred, magcone-cli tune-q on the default gyro and field
  GyroErrorModel gyro_model;  // gyro_errors model; also the observability floor
  double hard_iron_walk_uT_sqrt_s = 0.001;  // dT random walk (0: the paper's constant hard iron)
  // The field is not the same everywhere indoors (steel, wiring: BROAD's lab varies 40-46
  // uT): moving through it, T wanders in nav axes. A random walk of T (0: a uniform field).
  double field_walk_uT_sqrt_s = 0.0;
  // Updates change nothing along directions the motion has not resolved (observability.hpp),
  // so gyro noise cannot pose as the information that separates T from dT.
  bool observable_update = true;
  // How such an update shares a change of the sum T + dT along an unresolved direction:
  // false, half to each (the orthogonal projection); true, all of it to T: the field changes
  // (a place's own field, the errors of the gyro that carries T) while the hard iron is fixed
  // to the body and its steps are the gate's to find. The split the first reading made (the
  // prior's) is then kept until the motion resolves it.
  bool unresolved_change_to_field = false;
  // P0_TT = field_bound^2 / 3 E (no Earth field exceeds it), instead of p0_range^2 E.
  bool bounded_prior = true;
  double field_bound_uT = 70.0;
  double r_uT = 0.3;          // sigma_M: magnetometer noise, R = r^2 E
  // Soft iron the filter does not estimate (S = W_soft^-1 - E, each entry of 1-sigma sigma):
  // the reading is y = T + dT + S T + v, an error of about sigma B on each axis, B the
  // site's field magnitude: R = (r^2 + (sigma B)^2) E.
  double soft_iron_sigma = 0.0;
  // That S is one constant matrix, the same in every reading: true, the filter carries the
  // correlation of [T; dT] with its nine entries (a Schmidt "consider" filter, mag_filter.hpp),
  // so readings that share it do not average it out; false, S is white noise on each reading
  // (R alone), which lets P shrink below the error S leaves in dT (over-confident: test
  // Consistency.AnUnknownSoftIronIsOwnedUpToWhenConsidered). Off by default while it costs
  // accuracy on real recordings (docs/soft-iron.md: BROAD's heading 1.88 -> 2.44 deg).
  bool soft_iron_consider = false;
  // Learn S (mag_filter.hpp, "soft iron learnt"): the reading is y = T_m + dT with T_m = W T,
  // W = E + S, carried by the gyro as W A W^-1; S starts at 0 with P_ss = sigma^2 E_9 and
  // R is r^2 alone. Until every axis of T and dT is known within soft_iron_learn_after_uT
  // (3 sigma), S is only considered: a T still tens of uT off would linearise S's effect
  // wrongly and teach the filter a soft iron it has not seen. Overrides soft_iron_consider.
  bool soft_iron_estimate = false;
  double soft_iron_learn_after_uT = 5.0;
  // The field differs between the places the device moves through (indoors: steel, wiring),
  // 1 sigma. With the soft iron it is the magnetometer's model error, a fraction eps =
  // sqrt(soft_iron_sigma^2 + (field_variation / B)^2) of the field, which bends the reading
  // as a turn of eps radians would: the observability floor counts it (observability.hpp).
  double field_variation_uT = 0.0;
  double p0_range_uT = 800.0; // P0 = range^2 on every state (x0 = 0)
  // A calibrated magnetometer's residual hard iron is known to be small: P0_dd = sigma^2 E
  // (0: p0_range_uT, the paper's "we know nothing").
  double hard_iron_prior_uT = 0.0;
  // That claim is tested (estimator.hpp): released when the first reading's magnitude or dip
  // differs from a known field's by more than this many sigma, or when the readings keep
  // failing the gate while the body turns before claim_confirm_s of turning confirmed it
  // (0: never tested).
  double claim_test_sigmas = 3.0;
  double claim_confirm_s = 6.0;
  MagGateSettings gate;
  FieldAidSettings field_aid;
  double heading_fallback_sigma_deg = 2.0;  // fused heading: filter's only while its 1-sigma is below
  // The field's direction at the site is known to this (a local anomaly, steel indoors, a
  // map's error): it adds to the sigma of every magnetic heading alike, so it is left out of
  // the fallback test, which compares two magnetic headings.
  double declination_sigma_deg = 0.0;
  // While the filter cannot vouch for its heading, the fused heading is that of the raw
  // reading (never minus an unresolved dT), low-passed in the nav frame over this time
  // constant (the body vector F propagated by the gyro's A, F += dt/tau (m - F), not
  // corrected by readings the gate rejects): a gyro-carried magnetometer heading. 0: the
  // raw reading itself, the paper's fallback.
  double fallback_smoothing_s = 0.0;
  // A gyro step longer than this (a device that stopped sending while it moved on, a
  // recording's dropout) turned the body by an unmeasured rotation: what the filter knew of
  // T in body axes is gone (its covariance back to the prior, uncorrelated with dT), while
  // dT, fixed to the body, is kept. 0: never (the step's one rate is taken over all of it).
  double gap_s = 0.5;
};

template <class V>
void describe(V& v, MagFilterSettings& s) {
  v.choice("propagation", s.propagation, propagation_choices(), Meta{"", 0, 0, "exact (Rodrigues) or first_order (E - [w x] dt, the paper's form)"});
  v.choice("process_model", s.process_model, process_model_choices(), Meta{"", 0, 0, "constant (the paper: Q = q E on T, q_m_s2_sq E on G) or gyro_errors (Q of T and G derived from gyro_model)"});
  v.field("q_uT2", s.q_uT2, Meta{"uT^2", 0.0, 1e4, "constant model: Q = q E on the T block, the variance of the one-step prediction error (tune-q)"});
  v.object("gyro_model", s.gyro_model, Meta{"", 0, 0, "the gyro errors the filter assumes (gyro_errors model and observability floor)"});
  v.field("hard_iron_walk_uT_sqrt_s", s.hard_iron_walk_uT_sqrt_s, Meta{"uT/sqrt(s)", 0.0, 1e3, "random walk of dT, so a changed hard iron is relearnt (0: the paper's constant dT)"});
  v.field("field_walk_uT_sqrt_s", s.field_walk_uT_sqrt_s, Meta{"uT/sqrt(s)", 0.0, 1e3, "random walk of T: a field that is not uniform where the vehicle moves (0: uniform)"});
  v.field("observable_update", s.observable_update, Meta{"", 0, 0, "no update along directions the motion has not resolved (after the first reading)"});
  v.field("unresolved_change_to_field", s.unresolved_change_to_field, Meta{"", 0, 0, "an update along a direction the motion has not resolved puts the change of T + dT into T, the field, and none into dT (false: half each, the orthogonal projection)"});
  v.field("bounded_prior", s.bounded_prior, Meta{"", 0, 0, "P0 of T from field_bound_uT instead of p0_range_uT"});
  v.field("field_bound_uT", s.field_bound_uT, Meta{"uT", 1.0, 1e4, "no Earth field exceeds this: P0_TT = bound^2 / 3 E (bounded_prior)"});
  v.field("r_uT", s.r_uT, Meta{"uT", 1e-4, 1e3, "R = r^2 E: magnetometer noise sigma (tune-r)"});
  v.field("soft_iron_sigma", s.soft_iron_sigma, Meta{"1", 0.0, 1.0, "1-sigma of the unmodelled soft iron per matrix entry: R grows by (sigma B)^2, B the site's field"});
  v.field("soft_iron_consider", s.soft_iron_consider, Meta{"", 0, 0, "the unmodelled soft iron is one constant matrix: carry the correlation of [T; dT] with its entries (Schmidt consider filter), so it does not average out (false: white noise on each reading)"});
  v.field("soft_iron_estimate", s.soft_iron_estimate, Meta{"", 0, 0, "learn the soft iron S with T and dT (W = E + S carries the field: T_m = W T), from S = 0 with 1-sigma soft_iron_sigma per entry; overrides soft_iron_consider"});
  v.field("soft_iron_learn_after_uT", s.soft_iron_learn_after_uT, Meta{"uT", 0.0, 1e4, "S is learnt once every axis of T and dT is within this 3-sigma (before, only considered)"});
  v.field("field_variation_uT", s.field_variation_uT, Meta{"uT", 0.0, 1e3, "1-sigma of the field's variation over the places the device moves through (indoors): with the soft iron, the magnetometer's model error that the observability floor counts as a turn it could fake"});
  v.field("p0_range_uT", s.p0_range_uT, Meta{"uT", 1e-3, 1e5, "P0 = range^2 E (x0 = 0): we know almost nothing (dT always, T without bounded_prior)"});
  v.field("hard_iron_prior_uT", s.hard_iron_prior_uT, Meta{"uT", 0.0, 1e5, "1-sigma of dT at the start for a calibrated magnetometer (0: p0_range_uT)"});
  v.field("claim_test_sigmas", s.claim_test_sigmas, Meta{"1", 0.0, 100.0, "a calibration claim (hard_iron_prior_uT) is released when the first reading's magnitude or dip differs from a known field's by more than this many sigma, or the readings keep failing the gate in its first turns (0: never tested)"});
  v.field("claim_confirm_s", s.claim_confirm_s, Meta{"s", 0.0, 1e6, "turning this long with the readings passing the gate confirms the claim; a change declared later is a change, not a contradiction"});
  v.object("gate", s.gate, Meta{"", 0, 0, "innovation test and hard-iron change detection"});
  v.object("field_aid", s.field_aid, Meta{"", 0, 0, "|T| = B magnetic-map aid"});
  v.field("heading_fallback_sigma_deg", s.heading_fallback_sigma_deg, Meta{"deg", 0.0, 180.0, "the fused heading is the filter's while the filter's own heading 1-sigma is below this, else the uncompensated magnetometer's (the paper's invariant fallback)"});
  v.field("declination_sigma_deg", s.declination_sigma_deg, Meta{"deg", 0.0, 90.0, "1-sigma of the field's direction at the site (local anomaly, indoors): added to the heading sigma, not to the fallback test"});
  v.field("fallback_smoothing_s", s.fallback_smoothing_s, Meta{"s", 0.0, 1e4, "fallback heading: the raw reading, gyro-propagated and low-passed over this (0: the raw reading itself)"});
  v.field("gap_s", s.gap_s, Meta{"s", 0.0, 3600.0, "a gyro step longer than this (a dropout) is an unmeasured turn: T forgotten (back to its prior), dT kept (0: never)"});
}

// Gravity channel: G_body propagated by the same transition as T and corrected by the
// accelerometer (G_meas = -accel).
// Linear acceleration (gravity_filter.hpp): the reading is -G + a + n with a the body's own
// acceleration. accel_lowpass_s averages it out in the nav frame before the update (a hand's
// velocity stays bounded, so its acceleration has no lasting mean there); accel_adaptive
// instead sizes it from what the reading shows (| |a| - g | and the innovation across G) and
// weighs the reading down by it.
struct GravityFilterSettings {
  double q_m_s2_sq = 1e-6;     // constant model: variance of the one-step prediction error of G
  double r_m_s2 = 0.5;         // accelerometer sigma as the filter sees it (noise + small manoeuvres)
  double p0_range_m_s2 = 16.0 * kStandardGravity_m_s2;
  double accel_lowpass_s = 0.0;       // the reading low-passed in the nav frame first (0: off)
  bool accel_adaptive = false;        // R grows with the linear acceleration the reading shows
  double accel_correlation_s = 0.0;   // its samples count as one per this time (0: each alone)
  double accel_release_s = 0.3;       // the acceleration's size is remembered this long (decay)
  double tilt_lowpass_s = 0.0;        // the reported tilt: the reading low-passed (2nd order) in the gyro frame (0: G's)
};

template <class V>
void describe(V& v, GravityFilterSettings& s) {
  v.field("q_m_s2_sq", s.q_m_s2_sq, Meta{"(m/s^2)^2", 0.0, 1e4, "constant model (filter.process_model): Q = q E, the variance of the one-step prediction error of G"});
  v.field("r_m_s2", s.r_m_s2, Meta{"m/s^2", 1e-4, 1e3, "R = r^2 E: accelerometer sigma including small manoeuvre accelerations"});
  v.field("p0_range_m_s2", s.p0_range_m_s2, Meta{"m/s^2", 1e-3, 1e5, "P0 = range^2 E (x0 = 0)"});
  v.field("accel_lowpass_s", s.accel_lowpass_s, Meta{"s", 0.0, 100.0, "time constant of a low-pass of the accelerometer in the gyro-propagated (nearly inertial) frame before the update (0: off): gravity passes, the body's own acceleration, whose integral (the velocity) stays bounded, averages out"});
  v.field("accel_adaptive", s.accel_adaptive, Meta{"", 0, 0, "R grows by the linear acceleration the reading shows beyond 3 r (| |a| - g | and the innovation across G beyond its sigma; held, decaying), weighted for its correlation over accel_correlation_s: accelerations, taps and vibration are not taken for gravity"});
  v.field("accel_correlation_s", s.accel_correlation_s, Meta{"s", 0.0, 100.0, "correlation time of manoeuvre accelerations (accel_adaptive): per sample their variance counts max(1, 2 tau / dt) times, so a sustained push is not averaged away as if each sample were new (0: every sample counts alone; on BROAD larger values lose more to gyro drift than they gain)"});
  v.field("accel_release_s", s.accel_release_s, Meta{"s", 1e-3, 1e3, "time constant over which the held acceleration size decays once | |a| - g | is small again (accel_adaptive)"});
  v.field("tilt_lowpass_s", s.tilt_lowpass_s, Meta{"s", 0.0, 100.0, "the reported tilt (pitch, roll, inclination) is that of the accelerometer low-passed by a second-order Butterworth of this time constant in the gyro-propagated frame, as VQF's (0: G's tilt). G still levels the field for the heading, and the attitude is tilted onto it by the least rotation, about a horizontal axis, so the heading is kept"});
}

// The simulated vehicle only rotates about its accelerometer, which then measures gravity
// and its noise (accelerometer.noise_m_s2 = 0.02) alone: the lab's filter knows that.
inline GravityFilterSettings simulated_gravity_filter() {
  GravityFilterSettings g;
  g.r_m_s2 = 0.02;
  return g;
}

// ---------------------------------------------------------------------------------------
// Observability over a sliding window of the gyro-driven transitions (observability.hpp).
struct ObservabilitySettings {
  // What the filter learns from: an attitude visited counts with the weight exp(-age /
  // window_s); the verdict (rank, case) counts every attitude since the hard iron last
  // changed, fading with memory_s (0: not at all).
  double window_s = 5.0;
  double memory_s = 0.0;
  double resolution_uT = 2.0;       // observable = one window pins the direction to this
  double min_spread_deg = 0.5;      // and the body turned at least this much about it
  double noise_factor = 3.0;        // spread floor >= noise_factor * (gyro-faked rotation)
  double eval_interval_s = 0.1;
};

template <class V>
void describe(V& v, ObservabilitySettings& s) {
  v.field("window_s", s.window_s, Meta{"s", 0.05, 3600.0, "the filter learns the split from the recent attitudes: each counts with the weight exp(-age / window_s)"});
  v.field("memory_s", s.memory_s, Meta{"s", 0.0, 1e7, "the verdict (rank, case) counts every attitude since the hard iron last changed, fading with this time constant (0: not at all)"});
  v.field("resolution_uT", s.resolution_uT, Meta{"uT", 1e-3, 1e4, "a direction is observable when the instants counted would pin it to this 1-sigma, given the magnetometer noise"});
  v.field("min_spread_deg", s.min_spread_deg, Meta{"deg", 0.0, 90.0, "and when the attitudes visited spread at least this much about it"});
  v.field("noise_factor", s.noise_factor, Meta{"1", 0.0, 100.0, "that spread must also exceed this many times what the model's errors fake (filter.gyro_model, the soft iron and the field's variation)"});
  v.field("eval_interval_s", s.eval_interval_s, Meta{"s", 0.0, 60.0, "how often the window is analysed (0: every sample)"});
}

struct MetricsSettings {
  double convergence_threshold_deg = 1.0;
  double final_window_s = 10.0;
  double consistency_from_s = 10.0;
};

template <class V>
void describe(V& v, MetricsSettings& s) {
  v.field("convergence_threshold_deg", s.convergence_threshold_deg, Meta{"deg", 1e-3, 180.0, "heading error that counts as converged (stays below from then on)"});
  v.field("final_window_s", s.final_window_s, Meta{"s", 0.01, 1e7, "final RMS figures are taken over the last this many seconds"});
  v.field("consistency_from_s", s.consistency_from_s, Meta{"s", 0.0, 1e7, "NEES, NIS and the heading-outside-3-sigma share are averaged from this time on"});
}

// Q by the paper's Fig. 3 procedure (tuning.hpp): random harmonic Euler trajectories, ideal
// gyro = the mean body rate over each step, gyro errors added, one-step prediction error of T.
struct QTuningSettings {
  int trajectories = 40;
  double duration_s = 20.0;
  Vec3 max_amplitude_deg = Vec3(180.0, 45.0, 60.0);  // yaw, pitch, roll amplitude bounds
  double max_frequency_hz = 0.3;
  std::uint64_t seed = 7;
};

template <class V>
void describe(V& v, QTuningSettings& s) {
  v.field("trajectories", s.trajectories, Meta{"", 1, 100000, "number of random trajectories"});
  v.field("duration_s", s.duration_s, Meta{"s", 0.1, 1e5, "length of each trajectory"});
  v.field("max_amplitude_deg", s.max_amplitude_deg, Meta{"deg", 0.0, 180.0, "[yaw, pitch, roll] amplitude bounds (uniform draws)"});
  v.field("max_frequency_hz", s.max_frequency_hz, Meta{"Hz", 0.0, 50.0, "frequency bound of the Euler-angle sines (uniform draws)"});
  v.field("seed", s.seed, Meta{"", 0, 9007199254740992.0, "random seed of the Monte Carlo"});
}

// ---------------------------------------------------------------------------------------
struct Scenario {
  std::string name = "custom";
  std::string description;
  std::string lesson;
  double duration_s = 60.0;
  std::uint64_t seed = 1;
  EarthFieldSettings earth_field;
  MotionSettings motion;
  GyroSettings gyro;
  AccelerometerSettings accelerometer;
  MagnetometerSettings magnetometer;
  MagFilterSettings filter;
  GravityFilterSettings gravity_filter = simulated_gravity_filter();
  ObservabilitySettings observability;
  MetricsSettings metrics;
  QTuningSettings tuning;
};

template <class V>
void describe(V& v, Scenario& s) {
  v.field("name", s.name, Meta{"", 0, 0, "short name"});
  v.field("description", s.description, Meta{"", 0, 0, "one-line description"});
  v.field("lesson", s.lesson, Meta{"", 0, 0, "what to do and what to watch"});
  v.field("duration_s", s.duration_s, Meta{"s", 0.0, 1e7, "length of the run"});
  v.field("seed", s.seed, Meta{"", 0, 9007199254740992.0, "random seed of the sensor noise"});
  v.object("earth_field", s.earth_field, Meta{"", 0, 0, "Earth's field at the vehicle"});
  v.object("motion", s.motion, Meta{"", 0, 0, "true motion"});
  v.object("gyro", s.gyro, Meta{"", 0, 0, "gyro model"});
  v.object("accelerometer", s.accelerometer, Meta{"", 0, 0, "accelerometer model"});
  v.object("magnetometer", s.magnetometer, Meta{"", 0, 0, "magnetometer model"});
  v.object("filter", s.filter, Meta{"", 0, 0, "magnetometer Kalman filter [T; dT]"});
  v.object("gravity_filter", s.gravity_filter, Meta{"", 0, 0, "gravity channel"});
  v.object("observability", s.observability, Meta{"", 0, 0, "windowed observability analysis"});
  v.object("metrics", s.metrics, Meta{"", 0, 0, "error metrics"});
  v.object("tuning", s.tuning, Meta{"", 0, 0, "Q Monte Carlo (tune-q)"});
}

// Every numeric field finite and within its Meta range, then the cross-field checks that
// a per-field range cannot express. Returns one message per problem, each naming the key
// path; empty when the scenario is usable.
std::vector<std::string> validate(const Scenario& s);

}  // namespace magcone
