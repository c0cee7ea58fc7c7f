// Live sensor lines -> samples (line_protocol.hpp).
#include "magcone/io/line_protocol.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <string_view>

#include "magcone/io/sensor_axes.hpp"
#include "magcone/io/text.hpp"

namespace magcone::io {

namespace {

// MotionCal's scales (imuread.h): G_PER_COUNT = 1/8192 g, DEG_PER_SEC_PER_COUNT = 1/16
// deg/s, UT_PER_COUNT = 0.1 uT.
constexpr double kGPerCount = 1.0 / 8192.0;
constexpr double kDegPerSecPerCount = 1.0 / 16.0;
constexpr double kUtPerCount = 0.1;

// The physical ranges a reading may take (the same bounds as the recording formats,
// recording_io.hpp): beyond them a finite value is a broken line, not a reading.
constexpr double kMaxGyro_rad_s = 1e5 * kRadPerDeg;
constexpr double kMaxAccel_m_s2 = 2000.0;
constexpr double kMaxMag_uT = 1e5;

// A board's sensor axes (z up when lying flat) to FRD.
Vec3 frd_from_z_up(const Vec3& v) { return body_from_sensor(SensorAxes::kZUp, v); }

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\"");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\"");
  return s.substr(b, e - b + 1);
}

std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = s.find(',', start);
    out.push_back(trim(s.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

std::string lower_unsigned(std::string_view s) {
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) s.remove_prefix(1);
  std::string lower(s);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower;
}

bool is_not_finite_word(std::string_view s) {
  const std::string w = lower_unsigned(s);
  return w == "nan" || w == "inf" || w == "infinity";
}

// The result of reading one field.
enum class Field { kOk, kUnparsable, kNotFinite, kOutOfRange };

Field read_count(std::string_view s, double& v) {
  if (is_not_finite_word(s)) return Field::kNotFinite;
  const std::size_t first = (!s.empty() && (s[0] == '-' || s[0] == '+')) ? 1 : 0;
  if (first == s.size()) return Field::kUnparsable;
  for (std::size_t k = first; k < s.size(); ++k)
    if (s[k] < '0' || s[k] > '9') return Field::kUnparsable;
  if (s.size() - first > 6) return Field::kOutOfRange;  // no int16 has more digits
  long n = 0;
  for (std::size_t k = first; k < s.size(); ++k) n = n * 10 + (s[k] - '0');
  if (s[0] == '-') n = -n;
  if (n < -32768 || n > 32767) return Field::kOutOfRange;  // MotionCal keeps int16_t counts
  v = static_cast<double>(n);
  return Field::kOk;
}

Field read_decimal(std::string_view s, double& v) {
  if (is_not_finite_word(s)) return Field::kNotFinite;
  if (!parse_decimal(s, v)) return Field::kUnparsable;
  if (!std::isfinite(v)) return Field::kOutOfRange;  // overflowed
  return Field::kOk;
}

SkipReason reason_of(Field f) {
  switch (f) {
    case Field::kNotFinite: return SkipReason::kNotFinite;
    case Field::kOutOfRange: return SkipReason::kOutOfRange;
    default: return SkipReason::kUnparsable;
  }
}

bool within(const Vec3& v, double max_abs) { return v.cwiseAbs().maxCoeff() <= max_abs; }

bool printable(std::string_view s) {
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if ((u < 0x20 && c != '\t') || u == 0x7F) return false;
  }
  return valid_utf8(s);
}

bool starts_with(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

}  // namespace

const char* skip_reason_name(SkipReason r) {
  switch (r) {
    case SkipReason::kUnparsable: return "unparsable";
    case SkipReason::kFieldCount: return "field_count";
    case SkipReason::kNotFinite: return "not_finite";
    case SkipReason::kOutOfRange: return "out_of_range";
    case SkipReason::kTooLong: return "too_long";
    case SkipReason::kGarbled: return "garbled";
    case SkipReason::kTimeOrder: return "time_order";
    case SkipReason::kIncomplete: return "incomplete";
  }
  return "?";
}

std::size_t LineStats::skipped_total() const {
  std::size_t n = 0;
  for (std::size_t k : skipped) n += k;
  return n;
}

SampleClock::SampleClock(const SampleClockSettings& s) : s_(s), period_s_(1.0 / s.nominal_rate_hz) {}

double SampleClock::stamp(double arrival_t_s, bool& after_gap) {
  after_gap = false;
  const double nominal = 1.0 / s_.nominal_rate_hz;
  // The silence since the last line: from its stamp or its arrival, whichever was earlier
  // (the floor of a quarter period lets the stamps of a long burst pass their arrival).
  if (silence_s(arrival_t_s) > s_.max_gap_s) after_gap = true;
  samples_ += 1.0;
  if (!started_ || after_gap) {
    // The ended segment's centred sums join the pooled slope: the device's rate is the same
    // on both sides of a silence, only the count of the samples missed in it is unknown.
    if (started_) {
      const double n = segment_points_;
      past_sxx_ += sum_kk_ - sum_k_ * sum_k_ / n;
      past_sxy_ += sum_ka_ - sum_k_ * sum_a_ / n;
    }
    segment_t0_s_ = arrival_t_s;
    segment_n_ = sum_k_ = sum_a_ = sum_kk_ = sum_ka_ = 0.0;
    segment_points_ = 1.0;
    if (!started_) period_s_ = nominal;
    segment_rate_measured_ = samples_ > s_.prior_samples;
    t_s_ = started_ ? std::max(arrival_t_s, t_s_ + period_s_) : arrival_t_s;
    started_ = true;
    last_arrival_s_ = arrival_t_s;
    return t_s_;
  }
  last_arrival_s_ = arrival_t_s;
  segment_n_ += 1.0;
  // The least-squares slope of the arrivals over the sample count (k, a_k - a_0 from the
  // segment's start), its error shrinking as k^-1.5, pooled with the ended segments'; the
  // first guess until n0 samples.
  const double k = segment_n_, a = arrival_t_s - segment_t0_s_;
  sum_k_ += k;
  sum_a_ += a;
  sum_kk_ += k * k;
  sum_ka_ += k * a;
  segment_points_ += 1.0;
  const double n = segment_points_;  // with the segment's first sample (k = 0, a = 0)
  const double sxx = past_sxx_ + sum_kk_ - sum_k_ * sum_k_ / n, sxy = past_sxy_ + sum_ka_ - sum_k_ * sum_a_ / n;
  const double slope = sxx > 0.0 ? sxy / sxx : nominal;
  // Within a factor of ten of the nominal rate (a burst after a stall must not drive it to zero).
  period_s_ = samples_ <= s_.prior_samples ? nominal : std::clamp(slope, 0.1 * nominal, 10.0 * nominal);
  // Later than the prediction by at most kCreep of a period, so that stamps that fell
  // behind the arrivals' lower envelope (a rate first guessed too high) return to it. Ahead
  // of the arrival: while the rate is a guess, that guess was too low (never after the
  // arrival, a quarter period at least). In a segment that began with the rate measured,
  // its first read was late (a backlog read at once after the silence): the stamps keep
  // the backlog's spacing and return to the arrivals by kCreepBack of a period a step, a
  // tenth of kCreep (a constant lead costs the gyro nothing, a shortened step costs it
  // that step's share of the turn).
  const double predicted = t_s_ + period_s_;
  if (segment_rate_measured_)
    t_s_ = predicted + std::clamp(arrival_t_s - predicted, -kCreepBack * period_s_, kCreep * period_s_);
  else
    t_s_ = std::max(predicted + std::min(arrival_t_s - predicted, kCreep * period_s_), t_s_ + 0.25 * period_s_);
  return t_s_;
}

double SampleClock::silence_s(double arrival_t_s) const {
  return started_ ? arrival_t_s - (std::min(t_s_, last_arrival_s_) + period_s_) : 0.0;
}

double SampleClock::continue_backlog(double arrival_t_s) {
  samples_ += 1.0;
  segment_n_ += 1.0;
  last_arrival_s_ = arrival_t_s;
  t_s_ += period_s_;
  return t_s_;
}

LineDecoder::LineDecoder(const LineDecoderSettings& s)
    : s_(s), clock_(s.clock), locked_(s.protocol) {}

void LineDecoder::feed(const char* data, std::size_t n, double arrival_t_s, std::vector<LiveSample>& out) {
  stats_.bytes += n;
  if (!held_.empty() && arrival_t_s - hold_from_s_ > s_.clock.hold_s) release_held(false, out);
  const std::size_t max_line = static_cast<std::size_t>(std::max(1, s_.max_line_bytes));
  for (std::size_t i = 0; i < n; ++i) {
    const char c = data[i];
    if (c == '\n' || c == '\r') {
      const bool lf_after_cr = c == '\n' && after_cr_;
      after_cr_ = c == '\r';
      if (lf_after_cr) continue;
      if (dropping_) {
        dropping_ = false;
        ++stats_.lines;
        skip(SkipReason::kTooLong);
      } else if (!pending_.empty()) {
        line(pending_, arrival_t_s, out);
      }
      pending_.clear();
      continue;
    }
    after_cr_ = false;
    if (dropping_) continue;
    if (pending_.size() >= max_line) {
      pending_.clear();
      dropping_ = true;
      continue;
    }
    pending_ += c;
  }
}

void LineDecoder::finish(std::vector<LiveSample>& out) {
  if (!held_.empty()) release_held(false, out);
  if (dropping_ || !trim(pending_).empty()) {
    ++stats_.lines;
    skip(dropping_ ? SkipReason::kTooLong : SkipReason::kIncomplete);
  }
  pending_.clear();
  dropping_ = false;
}

void LineDecoder::line(std::string_view raw, double arrival_t_s, std::vector<LiveSample>& out) {
  const std::string_view text = trim(raw);
  if (text.empty()) return;
  ++stats_.lines;
  if (!printable(text)) return skip(SkipReason::kGarbled);

  LineProtocol kind;
  std::string_view body;
  if (starts_with(text, "Raw:")) {
    kind = LineProtocol::kRaw;
    body = text.substr(4);
  } else if (starts_with(text, "Uni:")) {
    kind = LineProtocol::kUni;
    body = text.substr(4);
  } else if (starts_with(text, "Cal1:") || starts_with(text, "Cal2:")) {
    ++stats_.calibration_echoes;
    const bool first = text[3] == '1';
    const std::vector<std::string_view> f = split(text.substr(5));
    if (f.size() != (first ? 10u : 9u)) return;
    double v[10];
    for (std::size_t k = 0; k < f.size(); ++k)
      if (read_decimal(f[k], v[k]) != Field::kOk) return;
    if (first) {
      std::copy(v, v + 10, echo_.cal1.begin());
      echo_.has_cal1 = true;
    } else {
      std::copy(v, v + 9, echo_.cal2.begin());
      echo_.has_cal2 = true;
    }
    return;
  } else {
    const char c = text[0];
    const bool numeric = (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.';
    const std::vector<std::string_view> f = split(text);
    const bool header = std::find(f.begin(), f.end(), std::string_view("t_s")) != f.end();
    if (!numeric && !header) {
      ++stats_.text_lines;
      return;
    }
    kind = LineProtocol::kGeneric;
    body = text;
    if (header) {
      if (locked_ != LineProtocol::kAuto && locked_ != LineProtocol::kGeneric) {
        ++stats_.other_protocol;
        return;
      }
      locked_ = LineProtocol::kGeneric;
      // Columns by name, with the unit in the name (recording_io.hpp's generic layout).
      const auto col = [&](const std::string& name) {
        const auto it = std::find(f.begin(), f.end(), std::string_view(name));
        return it == f.end() ? -1 : static_cast<int>(it - f.begin());
      };
      const auto group = [&](const char* prefix, const std::vector<std::pair<const char*, double>>& units, int cols[3],
                             double& scale) {
        for (const auto& [unit, sc] : units) {
          const std::string p = std::string(prefix) + "_";
          const int x = col(p + "x_" + unit), y = col(p + "y_" + unit), z = col(p + "z_" + unit);
          if (x >= 0 && y >= 0 && z >= 0) {
            cols[0] = x, cols[1] = y, cols[2] = z;
            scale = sc;
            return true;
          }
        }
        return false;
      };
      Columns c2;
      c2.t = col("t_s");
      const bool ok = group("gyr", {{"rad_s", 1.0}, {"deg_s", kRadPerDeg}}, c2.gyr, c2.gyr_scale) &&
                      group("acc", {{"m_s2", 1.0}, {"g", kStandardGravity_m_s2}}, c2.acc, c2.acc_scale);
      if (!ok || c2.t < 0) return skip(SkipReason::kUnparsable);
      c2.has_mag = group("mag", {{"uT", 1.0}, {"nT", 1e-3}, {"gauss", 100.0}, {"mG", 0.1}}, c2.mag, c2.mag_scale);
      c2.count = static_cast<int>(f.size());
      columns_ = c2;
      ++stats_.headers;
      return;
    }
  }

  if (locked_ == LineProtocol::kAuto) locked_ = kind;
  if (kind != locked_) {
    ++stats_.other_protocol;
    return;
  }
  const std::vector<std::string_view> f = split(body);
  LiveSample s;
  if (kind == LineProtocol::kRaw || kind == LineProtocol::kUni) {
    if (f.size() != 9) return skip(SkipReason::kFieldCount);
    double v[9];
    for (int k = 0; k < 9; ++k) {
      const Field r = kind == LineProtocol::kRaw ? read_count(f[k], v[k]) : read_decimal(f[k], v[k]);
      if (r != Field::kOk) return skip(reason_of(r));
    }
    Vec3 a(v[0], v[1], v[2]), w(v[3], v[4], v[5]), m(v[6], v[7], v[8]);
    if (kind == LineProtocol::kRaw) {
      a *= kGPerCount * kStandardGravity_m_s2;
      w *= kDegPerSecPerCount * kRadPerDeg;
      m *= kUtPerCount;
    }
    if (!within(a, kMaxAccel_m_s2) || !within(w, kMaxGyro_rad_s) || !within(m, kMaxMag_uT))
      return skip(SkipReason::kOutOfRange);
    s.accel_body_m_s2 = frd_from_z_up(a);
    s.gyro_body_rad_s = frd_from_z_up(w);
    s.mag_body_uT = frd_from_z_up(m);
    s.has_mag = true;
    return timeless(s, arrival_t_s, out);
  } else {
    const Columns& c = columns_;
    if (c.count < 0 ? (f.size() != 7 && f.size() != 10) : static_cast<int>(f.size()) != c.count)
      return skip(SkipReason::kFieldCount);
    const bool mag_columns = c.count < 0 ? f.size() == 10 : c.has_mag;
    double t = 0.0;
    Vec3 g, a, m;
    const auto read3 = [&](const int cols[3], Vec3& v) {
      for (int k = 0; k < 3; ++k) {
        const Field r = read_decimal(f[static_cast<std::size_t>(cols[k])], v[k]);
        if (r != Field::kOk) return r;
      }
      return Field::kOk;
    };
    Field r = read_decimal(f[static_cast<std::size_t>(c.t)], t);
    if (r == Field::kOk) r = read3(c.gyr, g);
    if (r == Field::kOk) r = read3(c.acc, a);
    if (r != Field::kOk) return skip(reason_of(r));
    bool has_mag = false;
    if (mag_columns) {
      // All three cells empty (or nan): no magnetometer sample in this row, as in the files.
      int empty = 0;
      for (int k = 0; k < 3; ++k) {
        const std::string_view cell = f[static_cast<std::size_t>(c.mag[k])];
        empty += cell.empty() || lower_unsigned(cell) == "nan" ? 1 : 0;
      }
      if (empty == 0) {
        r = read3(c.mag, m);
        if (r != Field::kOk) return skip(reason_of(r));
        has_mag = true;
      } else if (empty != 3) {
        return skip(SkipReason::kUnparsable);
      }
    }
    g *= c.gyr_scale;
    a *= c.acc_scale;
    m *= c.mag_scale;
    if (!(std::abs(t) <= 1e9) || !within(g, kMaxGyro_rad_s) || !within(a, kMaxAccel_m_s2) || (has_mag && !within(m, kMaxMag_uT)))
      return skip(SkipReason::kOutOfRange);
    if (has_last_t_ && !(t > last_t_s_)) return skip(SkipReason::kTimeOrder);
    s.after_gap = has_last_t_ && t - last_t_s_ > s_.clock.max_gap_s;
    has_last_t_ = true;
    last_t_s_ = t;
    s.t_s = t;
    s.gyro_body_rad_s = g;
    s.accel_body_m_s2 = a;
    s.has_mag = has_mag;
    if (has_mag) s.mag_body_uT = m;
  }
  ++stats_.samples;
  push(s, out);
}

void LineDecoder::push(const LiveSample& s, std::vector<LiveSample>& out) {
  stats_.gaps += s.after_gap ? 1 : 0;
  out.push_back(s);
}

// A host's backlog holds about one line per period of the silence; a device that paused
// sent none of those. Most of them, counted, is a stall.
constexpr double kBacklogShare = 0.8;

void LineDecoder::timeless(LiveSample s, double arrival_t_s, std::vector<LiveSample>& out) {
  ++stats_.samples;
  if (held_.empty()) {
    const double silence = clock_.silence_s(arrival_t_s);
    if (!(silence > s_.clock.max_gap_s && s_.clock.hold_s > 0.0)) {
      s.t_s = clock_.stamp(arrival_t_s, s.after_gap);
      return push(s, out);
    }
    hold_from_s_ = arrival_t_s;
    hold_expected_ = silence / clock_.period_s();
  }
  held_.push_back({s, arrival_t_s});
  if (static_cast<double>(held_.size()) >= kBacklogShare * hold_expected_) release_held(true, out);
}

void LineDecoder::release_held(bool stall, std::vector<LiveSample>& out) {
  for (Held& h : held_) {
    if (stall) {
      h.sample.t_s = clock_.continue_backlog(h.arrival_t_s);
      h.sample.after_gap = false;
    } else {
      h.sample.t_s = clock_.stamp(h.arrival_t_s, h.sample.after_gap);
    }
    push(h.sample, out);
  }
  held_.clear();
}

}  // namespace magcone::io
