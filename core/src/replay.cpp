// Replay of recordings with baselines and BROAD-style errors (replay.hpp).
#include "magcone/replay.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "magcone/attitude.hpp"
#include "magcone/fast_atan2.hpp"
#include "magcone/tuning.hpp"

namespace magcone {

void apply_device_profile(const DeviceProfile& d, ReplaySettings& s) {
  s.device = d.name;
  GyroErrorModel& g = s.filter.gyro_model;
  g.noise_deg_s = d.gyro.noise_deg_s;
  g.bias_deg_s = d.gyro.bias_stability_deg_s;
  g.bias_walk_deg_s_sqrt_s = d.gyro.bias_walk_deg_s_sqrt_s;
  g.scale_factor = d.gyro.scale_factor;
  g.misalignment_rad = d.gyro.misalignment_rad;
  s.gyro_bias.unremoved_sigma_deg_s = d.gyro.turn_on_bias_deg_s;
  s.filter.r_uT = d.magnetometer.noise_uT;
  s.filter.soft_iron_sigma = d.magnetometer.soft_iron;
  s.filter.soft_iron_estimate = !d.magnetometer.soft_iron_calibrated;
  s.filter.hard_iron_prior_uT = d.calibration.hard_iron_calibrated ? d.calibration.hard_iron_residual_uT : 0.0;
}

ReplaySettings replay_defaults(const DeviceProfile& device) {
  ReplaySettings s;
  MagFilterSettings& f = s.filter;
  f.declination_sigma_deg = 3.0;
  f.field_variation_uT = 1.0;
  // Real magnetometers (issue 11): their lag behind the gyro estimated from the recording;
  // the innovation test with hard-iron change detection; the fallback heading gyro-aided
  // (5 s); a change of the sum the motion cannot split goes to the field (issue 19).
  s.magnetometer_delay.estimate = true;
  f.gate.enabled = true;
  f.fallback_smoothing_s = 5.0;
  f.unresolved_change_to_field = true;
  f.heading_fallback_sigma_deg = 20.0;
  s.observability.resolution_uT = 3.0;
  s.gyro_bias.track_rest = true;
  // A hand-held or carried device: the accelerometer carries the body's own acceleration,
  // averaged out in the nav frame over 1 s; R is the noise (0.1 m/s^2) and what the
  // low-pass leaves of a hand's acceleration (its velocity change over 1 s, a tenth of a
  // m/s: 0.15 m/s^2), r = 0.2 m/s^2 in all.
  s.gravity_filter.accel_lowpass_s = 1.0;
  s.gravity_filter.r_m_s2 = 0.2;
  // The tilt reported from the accelerometer low-passed over 2.5 s (second order), G still
  // levelling the field: on BROAD's 15 trials the mean inclination error is 0.698 deg at
  // 2.5 s, 0.705 at 2.25, 0.701 at 2.75 and 0.708 at VQF's 3 s (scripts/benchmark-broad).
  s.gravity_filter.tilt_lowpass_s = 2.5;
  apply_device_profile(device, s);
  return s;
}

// E = C_est C_true^T = Rz(heading) * swing. The twist angle is atan2(E10 - E01, E00 + E11)
// (= 2 atan2(q_z, q_w)); the swing's angle is the angle between the true and estimated
// vertical, E22 = (C_est^T e_z) . (C_true^T e_z). Only the entries needed are formed.
double heading_error_part(const Mat3& C_est, const Mat3& C_true) {
  auto e = [&](int r, int c) { return C_est.row(r).dot(C_true.row(c)); };
  return fast_atan2(e(1, 0) - e(0, 1), e(0, 0) + e(1, 1));
}

double inclination_error_part(const Vec3& down_est, const Vec3& down_true) {
  return fast_atan2(down_est.cross(down_true).norm(), down_est.dot(down_true));
}

HeadingInclination split_error(const Mat3& C_est, const Mat3& C_true) {
  return {heading_error_part(C_est, C_true), inclination_error_part(C_est.row(2).transpose(), C_true.row(2).transpose())};
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Heading errors of estimates that share one tilt and differ in their body-frame field.
// C_est = Rz(psi) C_tilt with psi = magnetic heading (of the field levelled by tilt t) +
// declination and C_tilt the attitude's C_tilt_out (t's own, or tilted apart), so E = C_est C_true^T
// = Rz(psi) B with B = C_tilt C_true^T, and E's twist atan2(E10 - E01, E00 + E11) is the
// angle of (cos psi + i sin psi)(a + i b), a = B00 + B11, b = B10 - B01: B's four entries
// once per sample, then per estimate its levelled field and one atan2.
class SharedTiltHeadingError {
 public:
  SharedTiltHeadingError(const Tilt& t, const Mat3& C_tilt, const Mat3& C_true, double cos_d, double sin_d)
      : t_(t), cd_(cos_d), sd_(sin_d) {
    auto B = [&](int r, int c) { return C_tilt.row(r).dot(C_true.row(c)); };
    a_ = B(0, 0) + B(1, 1);
    b_ = B(1, 0) - B(0, 1);
  }
  double operator()(const Vec3& T) const {
    const double X_h = T.x() * t_.cos_pitch + T.y() * t_.sin_roll * t_.sin_pitch + T.z() * t_.cos_roll * t_.sin_pitch;
    const double Y_h = T.y() * t_.cos_roll - T.z() * t_.sin_roll;
    // (cm, sm): the magnetic heading's direction at the horizontal field's length (atan2
    // needs no unit vector: no square root or division per estimate). A field in uT: no
    // overflow to guard.
    const bool level = X_h * X_h + Y_h * Y_h > 0.0;
    const double cm = level ? X_h : 1.0, sm = level ? -Y_h : 0.0;
    const double c = cm * cd_ - sm * sd_, s = sm * cd_ + cm * sd_;
    return fast_atan2(s * a_ + c * b_, c * a_ - s * b_);
  }

 private:
  Tilt t_;
  double cd_, sd_, a_ = 0.0, b_ = 0.0;
};

// First record at or after t, and first record after t, in a time-ordered stream.
template <class Record>
std::size_t lower_index(const std::vector<Record>& v, double t) {
  return static_cast<std::size_t>(
      std::lower_bound(v.begin(), v.end(), t, [](const Record& r, double x) { return r.t_s < x; }) - v.begin());
}
template <class Record>
std::size_t upper_index(const std::vector<Record>& v, double t) {
  return static_cast<std::size_t>(
      std::upper_bound(v.begin(), v.end(), t, [](double x, const Record& r) { return x < r.t_s; }) - v.begin());
}

struct RestStats {
  Vec3 mean = Vec3::Zero(), std = Vec3::Zero();
};

RestStats gyro_stats(const std::vector<ImuRecord>& imu, std::size_t a, std::size_t b) {
  RestStats s;
  const double n = static_cast<double>(b - a);
  for (std::size_t i = a; i < b; ++i) s.mean += imu[i].gyro_body_rad_s;
  s.mean /= n;
  for (std::size_t i = a; i < b; ++i) s.std += (imu[i].gyro_body_rad_s - s.mean).cwiseAbs2();
  s.std = (s.std / n).cwiseSqrt();
  return s;
}

// Per-axis running sums of a stream, so that the mean and variance over any index range
// cost O(1).
struct MomentSums {
  std::vector<Vec3> s1, s2;
  template <class Get>
  MomentSums(std::size_t n, Get get) : s1(n + 1, Vec3::Zero()), s2(n + 1, Vec3::Zero()) {
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 v = get(i);
      s1[i + 1] = s1[i] + v;
      s2[i + 1] = s2[i] + v.cwiseAbs2();
    }
  }
  double max_variance(std::size_t i, std::size_t j) const {
    const double m = static_cast<double>(j - i);
    const Vec3 mean = (s1[j] - s1[i]) / m;
    return ((s2[j] - s2[i]) / m - mean.cwiseAbs2()).maxCoeff();
  }
};

// First rest period of at least window_s: gyro, accelerometer and magnetometer all steady
// per axis. The magnetometer is what tells rest from a steady spin about the vertical,
// where gyro and accelerometer are both constant but the reading turns. A found window is
// extended while it holds.
bool detect_rest(const Recording& rec, const GyroBiasSettings& g, std::size_t& from, std::size_t& to) {
  const auto& imu = rec.imu;
  const std::size_t n = imu.size();
  const MomentSums gyro(n, [&](std::size_t i) { return imu[i].gyro_body_rad_s; });
  const MomentSums accel(n, [&](std::size_t i) { return imu[i].accel_body_m_s2; });
  const MomentSums mag(rec.mag.size(), [&](std::size_t i) { return rec.mag[i].mag_body_uT; });
  const double max_gyro_var = std::pow(rad(g.detect_max_std_deg_s), 2);
  const double max_accel_var = g.detect_max_accel_std_m_s2 * g.detect_max_accel_std_m_s2;
  const double max_mag_var = g.detect_max_mag_std_uT * g.detect_max_mag_std_uT;
  auto quiet = [&](std::size_t i, std::size_t j) {
    if (gyro.max_variance(i, j) > max_gyro_var || accel.max_variance(i, j) > max_accel_var) return false;
    const std::size_t a = lower_index(rec.mag, imu[i].t_s), b = upper_index(rec.mag, imu[j - 1].t_s);
    return b >= a + 2 && mag.max_variance(a, b) <= max_mag_var;
  };
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    j = std::max(j, i + 1);
    while (j < n && imu[j].t_s < imu[i].t_s + g.detect_window_s) ++j;
    if (j >= n) break;
    if (j - i >= 10 && quiet(i, j + 1)) {
      // Extend while the whole stretch and its trailing window stay quiet: over a long
      // stretch a step (a magnet attached at the end of the rest) barely moves the
      // variance, but it dominates the window it falls in.
      std::size_t end = j + 1, tail = i;
      while (end < n) {
        while (imu[tail].t_s < imu[end].t_s - g.detect_window_s) ++tail;
        if (!quiet(i, end + 1) || !quiet(tail, end + 1)) break;
        ++end;
      }
      from = i;
      to = end;
      return true;
    }
  }
  return false;
}

double median_dt(const std::vector<double>& t) {
  std::vector<double> d;
  d.reserve(t.size());
  for (std::size_t i = 1; i < t.size(); ++i) d.push_back(t[i] - t[i - 1]);
  if (d.empty()) return 0.01;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

}  // namespace

std::optional<std::pair<double, double>> find_rest_period(const Recording& rec, const GyroBiasSettings& g) {
  std::size_t from = 0, to = 0;
  if (rec.imu.size() < 2 || !detect_rest(rec, g, from, to)) return std::nullopt;
  return std::make_pair(rec.imu[from].t_s, rec.imu[to - 1].t_s);
}

MagDelayEstimate estimate_magnetometer_delay(const Recording& rec, const Vec3& bias, const MagDelaySettings& set) {
  MagDelayEstimate e;
  // a_k = dm/dt + w x m = w x dT at each interior reading (central difference over its
  // neighbours), w interpolated at the reading's time minus the trial delay.
  const std::size_t n = rec.mag.size();
  if (n < 3 || rec.imu.size() < 3) {
    e.note = "too few samples to estimate the magnetometer delay";
    return e;
  }
  std::vector<double> gaps;
  gaps.reserve(n);
  for (std::size_t k = 1; k < n; ++k) gaps.push_back(rec.mag[k].t_s - rec.mag[k - 1].t_s);
  std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
  const double median_gap = gaps[gaps.size() / 2];
  struct Point {
    double t;
    Vec3 m, dm;
  };
  std::vector<Point> pts;
  pts.reserve(n);
  // The replay takes gyro sample i as the rate over (t_{i-1}, t_i] (it propagates to t_i
  // with it), so the rate is interpolated between those intervals' midpoints: a recording
  // whose magnetometer is on time then gives a delay of 0.
  const auto& imu = rec.imu;
  auto mid = [&](std::size_t i) { return i == 0 ? imu[0].t_s : 0.5 * (imu[i - 1].t_s + imu[i].t_s); };
  auto gyro_at = [&](double t, std::size_t& hint) {
    while (hint + 1 < imu.size() && mid(hint + 1) <= t) ++hint;
    while (hint > 0 && mid(hint) > t) --hint;
    if (t <= mid(0)) return Vec3(imu.front().gyro_body_rad_s - bias);
    if (hint + 1 >= imu.size()) return Vec3(imu.back().gyro_body_rad_s - bias);
    const double a = (t - mid(hint)) / (mid(hint + 1) - mid(hint));
    return Vec3((1.0 - a) * imu[hint].gyro_body_rad_s + a * imu[hint + 1].gyro_body_rad_s - bias);
  };
  std::size_t hint = 0;
  constexpr double kMinRate_rad_s = 0.5;  // slow turns say nothing about a lag of milliseconds
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double span = rec.mag[k + 1].t_s - rec.mag[k - 1].t_s;
    if (!(span > 0.0) || span > 4.0 * median_gap) continue;
    const double t = rec.mag[k].t_s;
    if (gyro_at(t, hint).norm() < kMinRate_rad_s) continue;
    pts.push_back({t, rec.mag[k].mag_body_uT, (rec.mag[k + 1].mag_body_uT - rec.mag[k - 1].mag_body_uT) / span});
  }
  // A long recording is thinned to at most kMaxPoints evenly spread derivatives: the search
  // evaluates the fit up to 2001 times (BROAD trials have about 20 000).
  constexpr std::size_t kMaxPoints = 50000;
  if (pts.size() > kMaxPoints) {
    const std::size_t keep = kMaxPoints;
    std::vector<Point> thin;
    thin.reserve(keep);
    for (std::size_t i = 0; i < keep; ++i) thin.push_back(pts[i * pts.size() / keep]);
    pts.swap(thin);
  }
  e.samples = pts.size();
  if (pts.size() < 200) {
    e.note = "too little rotation (fewer than 200 readings above 0.5 rad/s) to estimate the magnetometer delay";
    return e;
  }
  auto residual = [&](double delay) {
    Mat3 WtW = Mat3::Zero();
    Vec3 Wta = Vec3::Zero();
    double aa = 0.0;
    std::size_t h = 0;
    for (const Point& p : pts) {
      const Vec3 w = gyro_at(p.t - delay, h);
      const Vec3 a = p.dm + w.cross(p.m);
      const Mat3 W = skew(w);
      WtW += W.transpose() * W;
      Wta += W.transpose() * a;
      aa += a.squaredNorm();
    }
    const Vec3 dT = WtW.ldlt().solve(Wta);
    return std::sqrt(std::max(0.0, (aa - dT.dot(Wta)) / static_cast<double>(pts.size())));
  };
  const double step = std::max(set.step_s, 1e-5);
  const int half = static_cast<int>(std::min(1000.0, std::floor(set.max_s / step)));
  std::vector<double> r(static_cast<std::size_t>(2 * half + 1));
  for (int i = -half; i <= half; ++i) r[static_cast<std::size_t>(i + half)] = residual(i * step);
  const std::size_t best = static_cast<std::size_t>(std::min_element(r.begin(), r.end()) - r.begin());
  double delay = (static_cast<double>(best) - half) * step;
  if (best > 0 && best + 1 < r.size()) {
    const double y0 = r[best - 1], y1 = r[best], y2 = r[best + 1];
    const double den = y0 - 2.0 * y1 + y2;
    if (den > 0.0) delay += 0.5 * step * (y0 - y2) / den;
  }
  e.rms_at_delay_uT_s = residual(delay);
  e.rms_at_zero_uT_s = r[static_cast<std::size_t>(half)];
  // Taken only where it stands out of the noise: the fit's gain over no lag, N (rms0^2 -
  // rms^2) / rms^2, is chi-square with 1 dof when there is no lag (about 10 at most over the
  // search's trials); 30 leaves room for neighbouring differences sharing a reading.
  const double N = static_cast<double>(pts.size());
  const double rms2 = e.rms_at_delay_uT_s * e.rms_at_delay_uT_s;
  const double gain = rms2 > 0.0 ? N * (e.rms_at_zero_uT_s * e.rms_at_zero_uT_s - rms2) / rms2 : 0.0;
  if (!(gain > 30.0)) {
    e.note = "no lag stands out of the noise (fit gain " + std::to_string(gain) + " < 30): none applied";
    return e;
  }
  e.found = true;
  e.delay_s = delay;
  e.note = best == 0 || best + 1 == r.size() ? "estimated from the recording, at the edge of the search range"
                                              : "estimated from the recording's rotation";
  return e;
}

struct Replay::Prepared {
  ReplaySettings settings;
  GyroBiasReport bias;
  MagDelayEstimate delay;
  double gyro_dt_s = 0.01, mag_rate_hz = 100.0;
  double mag_mean_dt_s = 0.01;  // VQF's fixed magnetometer interval
};

Replay::Prepared Replay::prepare(const Recording& rec, const ReplaySettings& in) {
  if (rec.imu.size() < 2) throw std::invalid_argument(rec.source + ": fewer than 2 gyro samples");
  if (rec.mag.size() < 2) throw std::invalid_argument(rec.source + ": fewer than 2 magnetometer samples");
  if (!(in.t_to_s > in.t_from_s)) throw std::invalid_argument("replay window: t_to_s must be after t_from_s");
  Replay::Prepared p;
  p.settings = in;
  p.settings.earth_field = resolve_earth_field(in.earth_field);
  GyroBiasReport& b = p.bias;
  b.mode = in.gyro_bias.mode;
  std::size_t from = 0, to = 0;
  switch (in.gyro_bias.mode) {
    case GyroBiasMode::kNone:
      b.note = "no gyro bias removed";
      break;
    case GyroBiasMode::kValue:
      b.bias_rad_s = in.gyro_bias.value_deg_s * kRadPerDeg;
      b.note = "given value";
      break;
    case GyroBiasMode::kWindow:
      from = lower_index(rec.imu, in.gyro_bias.window_from_s);
      to = upper_index(rec.imu, in.gyro_bias.window_to_s);
      if (to < from + 10)
        throw std::invalid_argument("gyro_bias window [" + std::to_string(in.gyro_bias.window_from_s) + ", " +
                                    std::to_string(in.gyro_bias.window_to_s) + "] s holds fewer than 10 gyro samples");
      b.found = true;
      break;
    case GyroBiasMode::kDetect:
      b.found = detect_rest(rec, in.gyro_bias, from, to);
      if (!b.found) b.note = "no rest period found: gyro bias not removed (give gyro_bias.mode value or window)";
      break;
  }
  if (b.found) {
    const RestStats s = gyro_stats(rec.imu, from, to);
    b.from_s = rec.imu[from].t_s;
    b.to_s = rec.imu[to - 1].t_s;
    b.bias_rad_s = s.mean;
    b.rest_gyro_std_rad_s = s.std;
    std::vector<Vec3> m;
    for (std::size_t k = lower_index(rec.mag, b.from_s); k < upper_index(rec.mag, b.to_s); ++k) m.push_back(rec.mag[k].mag_body_uT);
    if (m.size() >= 10) b.rest_r_uT = tune_r_three_sigma(m).r_uT;
    if (b.note.empty()) b.note = "mean gyro over the rest period";
  }
  if (in.noise_from_rest && b.rest_r_uT > 0.0) p.settings.filter.r_uT = std::max(b.rest_r_uT, 0.01);
  if (in.noise_from_rest && b.found) p.settings.filter.gyro_model.noise_deg_s = deg(b.rest_gyro_std_rad_s.maxCoeff());
  // Without a rest period (or a value measured elsewhere) the bias was not removed: the
  // filter's model of it is the device's turn-on bias.
  if (!b.found && b.mode != GyroBiasMode::kValue)
    p.settings.filter.gyro_model.bias_deg_s = std::max(p.settings.filter.gyro_model.bias_deg_s, in.gyro_bias.unremoved_sigma_deg_s);

  if (in.magnetometer_delay.estimate) {
    p.delay = estimate_magnetometer_delay(rec, b.bias_rad_s, in.magnetometer_delay);
  } else {
    p.delay.delay_s = in.magnetometer_delay.value_s;
    p.delay.note = in.magnetometer_delay.value_s != 0.0 ? "given value" : "none";
  }
  std::vector<double> ti, tm;
  for (const auto& r : rec.imu) ti.push_back(r.t_s);
  for (const auto& r : rec.mag) tm.push_back(r.t_s);
  p.gyro_dt_s = median_dt(ti);
  p.mag_rate_hz = 1.0 / median_dt(tm);
  p.mag_mean_dt_s = (tm.back() - tm.front()) / static_cast<double>(tm.size() - 1);
  if (in.nominal_gyro_dt_s > 0.0) p.gyro_dt_s = in.nominal_gyro_dt_s;
  if (in.nominal_mag_dt_s > 0.0) {
    p.mag_rate_hz = 1.0 / in.nominal_mag_dt_s;
    p.mag_mean_dt_s = in.nominal_mag_dt_s;
  }
  // No sensor samples faster than 100 kHz: such time stamps are in another unit or broken,
  // and the window's buffers would be sized from them.
  for (const auto& [what, dt] : {std::pair<const char*, double>{"gyro", p.gyro_dt_s}, {"magnetometer", 1.0 / p.mag_rate_hz}}) {
    if (!(dt >= 1e-5)) {
      char buf[200];
      std::snprintf(buf, sizeof buf, ": %s samples are %.3g s apart (median): faster than 100 kHz, not a sensor's rate "
                    "(time stamps must be in seconds)", what, dt);
      throw std::invalid_argument(rec.source + buf);
    }
  }
  return p;
}

namespace {

EstimatorSetup estimator_setup(const ReplaySettings& s, double gyro_dt_s, double mag_rate_hz) {
  EstimatorSetup e;
  e.gyro_dt_s = gyro_dt_s;
  e.mag_rate_hz = mag_rate_hz;
  e.declination_rad = rad(s.earth_field.declination_deg);
  e.field_aid_magnitude_uT = s.earth_field.magnitude_uT + s.filter.field_aid.map_error_uT;
  e.field_aid_inclination_rad = rad(s.earth_field.inclination_deg);
  e.field_known = s.earth_field_known;
  return e;
}

}  // namespace

Replay::Replay(const Recording& recording, const ReplaySettings& settings)
    : Replay(recording, prepare(recording, settings)) {}

Replay::Replay(const Recording& recording, const Prepared& prepared)
    : rec_(recording),
      settings_(prepared.settings),
      bias_(prepared.bias),
      delay_(prepared.delay),
      estimator_(settings_.filter, settings_.gravity_filter, settings_.observability,
                 estimator_setup(settings_, prepared.gyro_dt_s, prepared.mag_rate_hz)),
      complementary_(settings_.complementary, rad(settings_.earth_field.declination_deg)),
      vqf_(settings_.vqf, prepared.gyro_dt_s, prepared.gyro_dt_s, prepared.mag_mean_dt_s,
           rad(settings_.earth_field.declination_deg)) {
  imu_begin_ = lower_index(rec_.imu, settings_.t_from_s);
  imu_end_ = upper_index(rec_.imu, settings_.t_to_s);
  if (imu_end_ < imu_begin_ + 2) throw std::invalid_argument(rec_.source + ": fewer than 2 gyro samples in the replay window");
  // Magnetometer samples before the first gyro sample have nothing to propagate from.
  mag_begin_ = lower_index(rec_.mag, rec_.imu[imu_begin_].t_s + delay_.delay_s);
  mag_end_ = upper_index(rec_.mag, settings_.t_to_s + delay_.delay_s);
  if (mag_end_ < mag_begin_ + 2) throw std::invalid_argument(rec_.source + ": fewer than 2 magnetometer samples in the replay window");

  fit_baselines();
  for (const char* n : {"fused", "filter", "uncompensated", "sphere_fit", "ellipsoid_fit", "complementary", "vqf"})
    scored_.push_back({n, {}, {}, {}, {}});
  // Rest tracking starts from the removed bias with the variance of its estimate: the
  // rest period's white noise over its samples; a given value is taken as known to
  // 0.1 deg/s, nothing to 1 deg/s. Windows reaching into that rest period are not used again.
  bias_.bias_end_rad_s = bias_.bias_rad_s;
  if (bias_.found) {
    const double n = static_cast<double>(std::max<std::size_t>(1, upper_index(rec_.imu, bias_.to_s) - lower_index(rec_.imu, bias_.from_s)));
    track_var_rad2_s2_ = bias_.rest_gyro_std_rad_s.cwiseAbs2().maxCoeff() / n;
    track_next_from_s_ = bias_.to_s;
  } else {
    track_var_rad2_s2_ = std::pow(rad(bias_.mode == GyroBiasMode::kValue ? 0.1 : 1.0), 2);
    track_next_from_s_ = -std::numeric_limits<double>::infinity();
  }
  bias_.bias_sigma_end_rad_s = std::sqrt(track_var_rad2_s2_);
  track_imu_from_ = imu_begin_;
  track_mag_from_ = track_mag_to_ = mag_begin_;
  track_t_prev_ = rec_.imu[imu_begin_].t_s;
  next_imu_ = imu_begin_;
  next_mag_ = mag_begin_;
  next_mag_vqf_ = lower_index(rec_.mag, rec_.imu[imu_begin_].t_s);
  mag_end_vqf_ = upper_index(rec_.mag, settings_.t_to_s);
  next_truth_ = 0;
  cos_declination_ = std::cos(rad(settings_.earth_field.declination_deg));
  sin_declination_ = std::sin(rad(settings_.earth_field.declination_deg));
}

void Replay::fit_baselines() {
  sphere_.reset();
  ellipsoid_.reset();
  sphere_note_.clear();
  ellipsoid_note_.clear();
  std::vector<Vec3> window;
  window.reserve(mag_end_ - mag_begin_);
  for (std::size_t k = mag_begin_; k < mag_end_; ++k) window.push_back(rec_.mag[k].mag_body_uT);
  try {
    sphere_ = fit_sphere(window);
    // A sphere through readings that cover too few directions (a rest period is a noise
    // blob) fits the noise: its radius is no Earth field.
    const double B = settings_.earth_field.magnitude_uT;
    if (sphere_->radius_uT < 0.5 * B || sphere_->radius_uT > 1.5 * B) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "fitted radius %.3g uT is not the Earth field (earth_field.magnitude_uT = %.4g uT): the readings do "
                    "not cover enough directions",
                    sphere_->radius_uT, B);
      sphere_note_ = buf;
      sphere_.reset();
    }
  } catch (const std::invalid_argument& e) {
    sphere_note_ = e.what();
  }
  try {
    FitOptions o;
    o.target_radius_uT = sphere_ ? sphere_->radius_uT : 0.0;
    ellipsoid_ = fit_ellipsoid(window, o);
    const double B = settings_.earth_field.magnitude_uT;
    if (!sphere_ || ellipsoid_->radius_uT < 0.5 * B || ellipsoid_->radius_uT > 1.5 * B) {
      ellipsoid_note_ = sphere_ ? "fitted radius is not the Earth field: the readings do not cover enough directions"
                                : "no sphere fit to scale it: " + sphere_note_;
      ellipsoid_.reset();
    }
  } catch (const std::invalid_argument& e) {
    ellipsoid_note_ = e.what();
  }
}

void Replay::refit_baselines() { fit_baselines(); }

void Replay::extend() {
  imu_end_ = upper_index(rec_.imu, settings_.t_to_s);
  mag_end_ = upper_index(rec_.mag, settings_.t_to_s + delay_.delay_s);
  mag_end_vqf_ = upper_index(rec_.mag, settings_.t_to_s);
}

// Every choice step() makes looks at the next sample of each stream and at the samples up to
// the event's time (the rest tracking's magnetometer window, VQF's readings): with one more
// sample in each stream and both reaching past the event by the lag, later samples change none.
bool Replay::ready() const {
  if (next_imu_ + 1 >= imu_end_ || next_mag_ + 1 >= mag_end_) return false;
  const double reach = std::min(rec_.imu[next_imu_].t_s, mag_t(next_mag_)) + std::abs(delay_.delay_s);
  return rec_.imu[imu_end_ - 1].t_s > reach && rec_.mag[mag_end_ - 1].t_s > reach;
}

bool Replay::step() {
  if (done()) return false;
  SensorSample s;
  const ImuRecord* imu = nullptr;
  // A reading within a nanosecond of a gyro sample joins it (t - delay is rounded).
  constexpr double kSameInstant_s = 1e-9;
  const bool imu_next =
      next_imu_ < imu_end_ && (next_mag_ >= mag_end_ || rec_.imu[next_imu_].t_s <= mag_t(next_mag_) + kSameInstant_s);
  if (imu_next) {
    const ImuRecord& r = rec_.imu[next_imu_++];
    imu = &r;
    if (settings_.gyro_bias.track_rest && settings_.gyro_bias.mode != GyroBiasMode::kNone) track_bias(next_imu_ - 1);
    s.t_s = r.t_s;
    s.gyro_body_rad_s = r.gyro_body_rad_s - bias_.bias_end_rad_s;
    s.has_accel = true;
    s.accel_body_m_s2 = r.accel_body_m_s2;
    gyro_prev_ = s.gyro_body_rad_s;
    ++imu_done_;
    if (next_mag_ < mag_end_ && std::abs(mag_t(next_mag_) - r.t_s) <= kSameInstant_s) {
      s.has_mag = true;
      s.mag_body_uT = rec_.mag[next_mag_++].mag_body_uT;
    }
  } else {
    const MagRecord& m = rec_.mag[next_mag_];
    s.t_s = mag_t(next_mag_++);
    // Gyro sample i is the rate over (t_{i-1}, t_i]: a reading between two gyro samples
    // is reached with the next one's rate (the latest one's after the last).
    s.gyro_body_rad_s = next_imu_ < imu_end_ ? Vec3(rec_.imu[next_imu_].gyro_body_rad_s - bias_.bias_end_rad_s) : gyro_prev_;
    s.has_mag = true;
    s.mag_body_uT = m.mag_body_uT;
  }
  s.dt_s = started_ ? s.t_s - t_prev_ : 0.0;
  started_ = true;
  t_prev_ = s.t_s;
  if (s.has_mag) ++mag_done_;
  ++events_;

  estimator_.step(s, done());
  const HeadingSource source = estimator_.heading_source();
  if (sources_.empty() || sources_.back().source != source) {
    if (!sources_.empty()) ++source_changes_;
    if (sources_.size() < kMaxSourceChanges) sources_.push_back({s.t_s, source});
  }
  if (source == HeadingSource::kFilter) ++filter_steps_;
  complementary_.step(s);
  if (imu) {
    vqf_.update_gyro(imu->gyro_body_rad_s);
    vqf_.update_accel(imu->accel_body_m_s2);
  }
  // VQF takes each reading at its own time stamp, as a user runs it (no lag removed).
  while (next_mag_vqf_ < mag_end_vqf_ && rec_.mag[next_mag_vqf_].t_s <= s.t_s)
    vqf_.update_mag(rec_.mag[next_mag_vqf_++].mag_body_uT);
  const MagFilter& mag = estimator_.mag();
  if (s.has_mag && s.t_s + 1e-9 >= rec_.imu[imu_begin_].t_s + settings_.settle_s) nis_.add(mag.nis());
  if (estimator_.observability_updated()) {
    const ObservabilityResult& observability_ = estimator_.observability();
    if (observability_.valid) {
      rank_min_ = std::min(rank_min_, observability_.rank);
      rank_max_ = std::max(rank_max_, observability_.rank);
      ++case_count_[static_cast<std::size_t>(observability_.observability_case)];
      ++case_count_aided_[static_cast<std::size_t>(case_from_rank(observability_.rank_aided))];
    }
  }

  ReplaySnapshot& snap = snapshot_;
  snap.t_s = s.t_s;
  snap.has_mag = s.has_mag;
  snap.mag_body_uT = estimator_.last_mag_body_uT();
  snap.euler_est = estimator_.attitude().euler;
  snap.heading_raw_rad = estimator_.attitude().heading_raw_rad;
  snap.heading_sigma_rad = estimator_.attitude().heading_sigma_rad;
  snap.nis = mag.nis();
  snap.field_body_est_uT = mag.earth_field_body_uT();
  snap.hard_iron_body_est_uT = mag.hard_iron_body_uT();
  snap.field_3sigma_uT = mag.earth_field_3sigma_uT();
  snap.hard_iron_3sigma_uT = mag.hard_iron_3sigma_uT();
  snap.gravity_body_est_m_s2 = estimator_.gravity().gravity_body_m_s2();
  snap.has_truth = false;
  if (imu_next && !rec_.truth.empty()) {
    while (next_truth_ < rec_.truth.size() && rec_.truth[next_truth_].t_s < s.t_s) ++next_truth_;
    if (next_truth_ < rec_.truth.size() && rec_.truth[next_truth_].t_s == s.t_s && rec_.truth[next_truth_].valid) {
      snap.has_truth = true;
      const Mat3& C_true = rec_.truth[next_truth_].C_nav_body;
      snap.C_nav_body_true = C_true;
      score(C_true, rec_.truth[next_truth_].movement);
    }
  }
  return true;
}

// The trailing window (t - detect_window_s, t] of raw readings; once samples have left it,
// it spans the whole length, and when it is at rest by the detect limits and starts after
// the last window used, its mean gyro is one measurement of the bias.
void Replay::track_bias(std::size_t i) {
  const GyroBiasSettings& g = settings_.gyro_bias;
  const ImuRecord& r = rec_.imu[i];
  const double t = r.t_s;
  track_var_rad2_s2_ += std::pow(rad(g.track_walk_deg_s_sqrt_s), 2) * std::max(0.0, t - track_t_prev_);
  track_t_prev_ = t;
  track_gyro_.add(r.gyro_body_rad_s, 1.0);
  track_accel_.add(r.accel_body_m_s2, 1.0);
  for (; track_mag_to_ < rec_.mag.size() && rec_.mag[track_mag_to_].t_s <= t; ++track_mag_to_)
    track_mag_.add(rec_.mag[track_mag_to_].mag_body_uT, 1.0);
  bool full = false;
  for (; track_imu_from_ < i && rec_.imu[track_imu_from_].t_s <= t - g.detect_window_s; ++track_imu_from_) {
    track_gyro_.add(rec_.imu[track_imu_from_].gyro_body_rad_s, -1.0);
    track_accel_.add(rec_.imu[track_imu_from_].accel_body_m_s2, -1.0);
    full = true;
  }
  for (; track_mag_from_ < track_mag_to_ && rec_.mag[track_mag_from_].t_s <= t - g.detect_window_s; ++track_mag_from_)
    track_mag_.add(rec_.mag[track_mag_from_].mag_body_uT, -1.0);
  full = full || (track_imu_from_ > imu_begin_);
  bias_.bias_sigma_end_rad_s = std::sqrt(track_var_rad2_s2_);
  if (!full || rec_.imu[track_imu_from_].t_s <= track_next_from_s_) return;
  const double n = static_cast<double>(i + 1 - track_imu_from_);
  const double n_mag = static_cast<double>(track_mag_to_ - track_mag_from_);
  if (n < 10 || n_mag < 2) return;
  auto max_var = [](const Moments& m, double count) {
    const Vec3 mean = m.s1 / count;
    return (m.s2 / count - mean.cwiseAbs2()).maxCoeff();
  };
  const double var_gyro = max_var(track_gyro_, n);
  if (var_gyro > std::pow(rad(g.detect_max_std_deg_s), 2) ||
      max_var(track_accel_, n) > g.detect_max_accel_std_m_s2 * g.detect_max_accel_std_m_s2 ||
      max_var(track_mag_, n_mag) > g.detect_max_mag_std_uT * g.detect_max_mag_std_uT)
    return;
  const Vec3 z = track_gyro_.s1 / n;
  const double R = std::max(var_gyro, 0.0) / n;
  const double K = track_var_rad2_s2_ / (track_var_rad2_s2_ + R);
  bias_.bias_end_rad_s += K * (z - bias_.bias_end_rad_s);
  track_var_rad2_s2_ *= 1.0 - K;
  bias_.bias_sigma_end_rad_s = std::sqrt(track_var_rad2_s2_);
  ++bias_.rest_updates;
  bias_.last_rest_to_s = t;
  track_next_from_s_ = t;
}

void Replay::score(const Mat3& C_true, bool movement) {
  const AttitudeEstimate& att = estimator_.attitude();
  const Tilt& tilt = att.tilt;  // levels every field-based estimate
  const double cd = cos_declination_, sd = sin_declination_;
  const Vec3& m = snapshot_.mag_body_uT;
  // Every field-based estimate shares the gravity channel's tilt, hence its inclination.
  const Vec3 down_true = C_true.row(2).transpose();
  // The reported down direction: C_tilt_out's third row (G's, or the tilt low-pass's).
  const double inclination = inclination_error_part(att.C_tilt_out.row(2).transpose(), down_true);
  const SharedTiltHeadingError heading_error_of(tilt, att.C_tilt_out, C_true, cd, sd);
  auto field_error = [&](const Vec3& field_body) { return HeadingInclination{heading_error_of(field_body), inclination}; };
  snapshot_.error = field_error(snapshot_.field_body_est_uT);
  snapshot_.error_raw = field_error(m);
  snapshot_.fused_uses_filter = estimator_.attitude().fused_uses_filter;
  snapshot_.error_fused = snapshot_.fused_uses_filter ? snapshot_.error : field_error(estimator_.fallback_field_body_uT());
  const bool broad = rec_.has_movement && movement;
  const bool settled = snapshot_.t_s + 1e-9 >= rec_.imu[imu_begin_].t_s + settings_.settle_s;
  if (settled) {
    ++truth_scored_;
    fused_from_filter_ += snapshot_.fused_uses_filter ? 1 : 0;
  }
  // The trust signal: a heading the filter vouches for lies within 3 of its sigmas + 2 deg.
  if (snapshot_.fused_uses_filter) {
    ++trusted_;
    if (std::abs(snapshot_.error.heading_rad) > 3.0 * att.heading_sigma_rad + rad(2.0)) ++trusted_outside_;
  }
  if (!broad && !settled) return;
  if (broad) ++broad_scored_;
  auto add = [&](Scored& sc, const HeadingInclination& e) {
    if (settled) {
      sc.heading.add(e.heading_rad);
      sc.inclination.add(e.inclination_rad);
    }
    if (broad) {
      sc.broad_heading.add(e.heading_rad);
      sc.broad_inclination.add(e.inclination_rad);
    }
  };
  add(scored_[0], snapshot_.error_fused);
  add(scored_[1], snapshot_.error);
  add(scored_[2], snapshot_.error_raw);
  if (sphere_) add(scored_[3], field_error(apply(*sphere_, m)));
  if (ellipsoid_) add(scored_[4], field_error(apply(*ellipsoid_, m)));
  if (complementary_.initialised()) add(scored_[5], split_error(complementary_.C_nav_body(), C_true));
  add(scored_[6], split_error(vqf_.C_nav_body(), C_true));
}

void Replay::run() {
  while (step()) {
  }
}

ReplaySummary Replay::summary() const {
  ReplaySummary r;
  r.source = rec_.source;
  r.format = rec_.format;
  r.t_from_s = rec_.imu[imu_begin_].t_s;
  r.t_to_s = rec_.imu[imu_end_ - 1].t_s;
  r.settle_s = settings_.settle_s;
  r.samples = events_;
  r.imu_samples = imu_done_;
  r.mag_samples = mag_done_;
  r.truth_samples_scored = truth_scored_;
  r.has_truth = truth_scored_ > 0;
  auto rms_deg = [](const RunningRms& x) { return x.count() ? deg(x.rms()) : kNaN; };
  r.heading_rmse_deg = rms_deg(scored_[0].heading);
  r.inclination_rmse_deg = rms_deg(scored_[0].inclination);
  r.heading_rmse_filter_deg = rms_deg(scored_[1].heading);
  r.heading_rmse_raw_deg = rms_deg(scored_[2].heading);
  r.filter_heading_share = truth_scored_ ? static_cast<double>(fused_from_filter_) / truth_scored_ : kNaN;
  r.broad_heading_rmse_deg = rms_deg(scored_[0].broad_heading);
  r.broad_inclination_rmse_deg = rms_deg(scored_[0].broad_inclination);
  r.broad_heading_rmse_filter_deg = rms_deg(scored_[1].broad_heading);
  r.broad_samples_scored = broad_scored_;
  if (rec_.truth.empty())
    r.broad_note = "no reference orientation: no BROAD metric";
  else if (!rec_.has_movement)
    r.broad_note = "the log has no movement column: no BROAD metric";
  else if (broad_scored_ == 0)
    r.broad_note = "no reference sample with movement == 1 in the replayed part";
  else
    r.broad_note = "RMS over the replayed samples with movement == 1 (no settle)";
  r.trusted_samples = trusted_;
  r.trusted_outside_3sigma_share = trusted_ ? static_cast<double>(trusted_outside_) / trusted_ : kNaN;
  r.device_profile = settings_.device;
  r.calibration_claim = estimator_.claim();
  r.claim_uT = settings_.filter.hard_iron_prior_uT;
  r.heading_sources = sources_;
  r.heading_source_changes = source_changes_;
  r.heading_filter_share_all = events_ ? static_cast<double>(filter_steps_) / events_ : kNaN;
  r.hard_iron_est_uT = estimator_.mag().hard_iron_body_uT();
  r.hard_iron_3sigma_uT = estimator_.mag().hard_iron_3sigma_uT();
  r.soft_iron_learnt = estimator_.mag().learns_soft_iron();
  r.soft_iron_W = estimator_.mag().soft_iron_W();
  const Vec3 T = estimator_.mag().field_without_soft_iron_uT();
  const Vec3 G = estimator_.gravity().gravity_body_m_s2();
  r.field_magnitude_est_uT = T.norm();
  r.field_inclination_est_deg = T.norm() > 0.0 && G.norm() > 0.0 ? 90.0 - deg(angle_between(T, G)) : kNaN;
  r.r_uT_used = settings_.filter.r_uT;
  r.field_aid = settings_.filter.field_aid.enabled;
  r.observability = estimator_.observability();
  r.nis_mean = nis_.count() ? nis_.mean() : kNaN;
  r.observability_rank_min = rank_min_;
  r.observability_rank_max = rank_max_;
  r.gyro_bias = bias_;
  r.magnetometer_delay = delay_;
  r.mag_rejected = estimator_.mag().rejected_updates();
  r.hard_iron_changes = estimator_.mag().hard_iron_changes();
  auto shares = [](const std::array<std::size_t, 3>& count, std::array<double, 3>& share, ObservabilityCase& dominant) {
    const std::size_t total = count[0] + count[1] + count[2];
    std::size_t best = 0;
    for (std::size_t i = 0; i < 3; ++i) {
      share[i] = total ? static_cast<double>(count[i]) / total : 0.0;
      if (count[i] > count[best]) best = i;
    }
    dominant = static_cast<ObservabilityCase>(best);
  };
  shares(case_count_, r.case_share, r.dominant_case);
  shares(case_count_aided_, r.case_share_aided, r.dominant_case_aided);

  for (std::size_t i = 2; i < scored_.size(); ++i) {
    BaselineResult b;
    b.name = scored_[i].name;
    b.heading_rmse_deg = rms_deg(scored_[i].heading);
    b.inclination_rmse_deg = rms_deg(scored_[i].inclination);
    b.broad_heading_rmse_deg = rms_deg(scored_[i].broad_heading);
    b.broad_inclination_rmse_deg = rms_deg(scored_[i].broad_inclination);
    b.available = true;
    if (b.name == "sphere_fit") {
      b.available = sphere_.has_value();
      b.note = sphere_ ? "center of a least-squares sphere through the window's readings" : sphere_note_;
      if (sphere_) {
        b.offset_uT = sphere_->center_uT;
        b.radius_uT = sphere_->radius_uT;
      }
    } else if (b.name == "ellipsoid_fit") {
      b.available = ellipsoid_.has_value();
      b.note = ellipsoid_ ? "least-squares ellipsoid through the window's readings (hard and soft iron)" : ellipsoid_note_;
      if (ellipsoid_) {
        b.offset_uT = ellipsoid_->center_uT;
        b.radius_uT = ellipsoid_->radius_uT;
        b.soft_iron = ellipsoid_->W;
      }
    } else if (b.name == "uncompensated") {
      b.note = "raw magnetometer, tilt-compensated with the same gravity estimate";
    } else if (b.name == "complementary") {
      b.note = "invariant complementary filter (no hard-iron state)";
    } else {
      b.note = "VQF (Laidig and Seel 2023), its default parameters, on the raw gyro (its own bias estimate, the "
               "rest-period bias not removed), its own tilt";
    }
    r.baselines.push_back(b);
  }
  return r;
}

}  // namespace magcone
