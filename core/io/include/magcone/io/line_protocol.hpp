// A live sensor's text lines -> samples in the core's convention (FRD body, rad/s, m/s^2
// specific force, uT), from bytes cut anywhere (serial reads, Web Serial chunks). One line
// is one sample, ended by LF, CR or CRLF:
//   Raw:ax,ay,az,gx,gy,gz,mx,my,mz  MotionCal's line: nine int16 counts, scaled exactly as
//        MotionCal scales them (MotionCal rawdata.c raw_data(), constants in imuread.h):
//        a_g = count * G_PER_COUNT (1/8192 g), w_deg_s = count * DEG_PER_SEC_PER_COUNT
//        (1/16 deg/s), m_uT = count * UT_PER_COUNT (0.1 uT); then g -> m/s^2 with
//        kStandardGravity_m_s2, deg/s -> rad/s.
//   Uni:ax,ay,az,gx,gy,gz,mx,my,mz  the Adafruit calibration sketch's second line (Adafruit_AHRS
//        examples/calibration/calibration.ino): the same reading in Adafruit's unified
//        units, m/s^2, rad/s, uT. MotionCal itself ignores it.
//   a generic row                   the generic recording layout's columns (recording_io.hpp),
//        named by a header line (t_s,gyr_x_rad_s,...; units as there); before any header,
//        the order t_s, gyr_[xyz]_rad_s, acc_[xyz]_m_s2[, mag_[xyz]_uT]. Gyro and
//        accelerometer in every row, the magnetometer's three cells may be empty.
// Axes: Raw and Uni lines carry the board's sensor axes, right-handed with z up when the
// board lies flat (MotionCal's Mahony filter, mahony.c, expects +1 g on z at rest: the
// accelerometer gives specific force), x taken as forward: v_FRD = (x, -y, -z), as the
// z-up recording formats. A generic row is already FRD.
// Raw and Uni lines carry no time: a sample's t_s is its arrival time through SampleClock.
// A generic row carries its own t_s.
// Every line that is not a sample is classified, never thrown on: text (a sketch's banner),
// the sketches' Cal1:/Cal2: echo of the stored calibration (kept), the other protocol's
// lines (auto locks onto the first sample line's protocol: the Adafruit sketch prints Raw:
// and Uni: for each reading), and broken sample lines, skipped and counted by SkipReason.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "magcone/conventions.hpp"
#include "magcone/settings.hpp"

namespace magcone::io {

// One sample from a live source, in the core's convention.
struct LiveSample {
  double t_s = 0.0;
  Vec3 gyro_body_rad_s = Vec3::Zero();
  Vec3 accel_body_m_s2 = Vec3::Zero();
  bool has_mag = false;
  Vec3 mag_body_uT = Vec3::Zero();
  bool after_gap = false;  // the first sample after a silence longer than max_gap_s
};

enum class LineProtocol { kAuto, kRaw, kUni, kGeneric };

inline const Choices<LineProtocol>& line_protocol_choices() {
  static const Choices<LineProtocol> c{
      {{LineProtocol::kAuto, "auto"}, {LineProtocol::kRaw, "raw"}, {LineProtocol::kUni, "uni"}, {LineProtocol::kGeneric, "generic"}}};
  return c;
}

// Time stamps for lines without time. A line's arrival a_k is its sample time t_k plus a
// latency >= 0 (the host's reads, a browser's event loop), so the stamps follow the lower
// envelope of the arrivals at the device's own period T (a sketch with delay(10) runs near
// 90 Hz, not MotionCal's assumed 100 Hz):
//   t_k = max(p_k + min(a_k - p_k, 0.02 T), t_(k-1) + T / 4),   p_k = t_(k-1) + T,
//         in a segment that began with T measured: t_k = p_k + clamp(a_k - p_k, -0.002 T, 0.02 T),
//   T   = the least-squares slope of a_k over k, one slope over every segment so far, each
//         with its own intercept (T_nominal for the first n0 samples),
// so a burst of lines read together keeps its spacing instead of the reads' jitter (which
// would be the gyro's integration time, step by step). A silence longer than max_gap_s
// starts a new segment at the arrival time; the device's rate carries over it (a rate
// measured again from the new segment's first reads, often a backlog read at once, would
// be a fraction of the device's for seconds), and the backlog keeps its spacing: stamps
// ahead of their arrivals there say the segment's first read was late, not that T is long.
struct SampleClockSettings {
  double nominal_rate_hz = 100.0;  // the first guess of the rate: MotionCal's SENSORFS
  double prior_samples = 20.0;     // n0: samples on the first guess before the rate is measured
  double max_gap_s = 0.5;
  // After such a silence the lines are held up to this long before they are stamped: a
  // host that stopped reading (a busy page, a stalled process) gets the device's backlog at
  // once, as many lines as the silence lasted, and they continue the stream; a device that
  // paused sends fewer, and the first starts a new segment.
  double hold_s = 0.25;
};

template <class V>
void describe(V& v, SampleClockSettings& s) {
  v.field("nominal_rate_hz", s.nominal_rate_hz, Meta{"Hz", 1.0, 10000.0, "first guess of the sample rate of lines without time (MotionCal assumes 100)"});
  v.field("prior_samples", s.prior_samples, Meta{"samples", 1.0, 1e6, "samples stamped at the first guess before the rate is measured from the arrivals"});
  v.field("max_gap_s", s.max_gap_s, Meta{"s", 0.01, 3600.0, "a silence longer than this starts a new segment (a gap)"});
  v.field("hold_s", s.hold_s, Meta{"s", 0.0, 10.0, "after such a silence, lines are held this long to tell a host's stall (the backlog arrives at once: no gap) from the device's pause"});
}

struct LineDecoderSettings {
  LineProtocol protocol = LineProtocol::kAuto;
  SampleClockSettings clock;
  int max_line_bytes = 512;  // a longer line is dropped whole (noise or a wrong baud rate)
};

template <class V>
void describe(V& v, LineDecoderSettings& s) {
  v.choice("protocol", s.protocol, line_protocol_choices(),
           Meta{"", 0, 0, "auto (the first sample line's kind), raw (MotionCal Raw:), uni (Adafruit Uni:) or generic (CSV rows)"});
  v.object("clock", s.clock, Meta{"", 0, 0, "time stamps of lines without time"});
  v.field("max_line_bytes", s.max_line_bytes, Meta{"bytes", 64, 65536, "longest line read; a longer one is skipped"});
}

// Why a sample line was skipped.
enum class SkipReason {
  kUnparsable,   // a field is not a number (or not an integer on a Raw: line)
  kFieldCount,   // not nine fields (Raw:, Uni:) or not the header's columns
  kNotFinite,    // nan or inf
  kOutOfRange,   // a Raw: count outside int16, or a value beyond the physical ranges
  kTooLong,      // longer than max_line_bytes
  kGarbled,      // bytes that are not printable text (line noise, a wrong baud rate)
  kTimeOrder,    // a generic row whose t_s does not increase
  kIncomplete,   // the stream ended in the middle of the line
};
constexpr std::size_t kSkipReasonCount = 8;
const char* skip_reason_name(SkipReason r);  // "unparsable", "field_count", ...

struct LineStats {
  std::size_t bytes = 0;
  std::size_t lines = 0;           // non-empty lines seen
  std::size_t samples = 0;
  std::array<std::size_t, kSkipReasonCount> skipped{};
  std::size_t text_lines = 0;      // printable lines that are no sample (banners, messages)
  std::size_t other_protocol = 0;  // lines of the protocol not chosen
  std::size_t calibration_echoes = 0;  // Cal1:/Cal2: lines
  std::size_t headers = 0;         // generic header lines
  std::size_t gaps = 0;            // samples with after_gap

  // lines == samples + skipped_total() + text_lines + other_protocol + calibration_echoes + headers
  std::size_t skipped_total() const;
};

// What a MotionCal sketch says it stores (Cal1: accel offsets 3, gyro offsets 3, hard iron
// 3 uT, field uT; Cal2: the soft-iron matrix, 9 entries row by row), in its sensor axes.
struct CalibrationEcho {
  std::array<double, 10> cal1{};
  std::array<double, 9> cal2{};
  bool has_cal1 = false, has_cal2 = false;
};

// Time stamps for lines without time (SampleClockSettings).
class SampleClock {
 public:
  explicit SampleClock(const SampleClockSettings& s = {});
  // The stamp of the next sample, which arrived at arrival_t_s (non-decreasing); after_gap
  // tells whether it starts a new segment.
  double stamp(double arrival_t_s, bool& after_gap);
  // How long the stream has been silent when a line arrives at arrival_t_s (0 before the
  // first): stamp() starts a new segment when this exceeds max_gap_s.
  double silence_s(double arrival_t_s) const;
  // The stamp of a sample of a host's backlog (read late, at arrival_t_s, with the lines of
  // the silence before it): one period after the last stamp, in the segment's count but not
  // in its rate fit (its arrival says when the host read, not when the device sent).
  double continue_backlog(double arrival_t_s);
  double period_s() const { return period_s_; }
  // The rule's band for a step, as a fraction of the period: [-kCreepBack, kCreep] (above).
  static constexpr double kCreep = 0.02, kCreepBack = 0.1 * kCreep;
  // The stamps are the gyro's integration times, so a step's error is a gyro scale-factor
  // error: its RMS for steps spread evenly over the rule's band, sqrt(m^2 + w^2 / 12) with m
  // the band's middle and w its width (1.1 %). Read in bursts (a page's reads, 100 ms
  // apart), the stamps do ride that band for seconds after a silence.
  static double step_error_rms() {
    const double m = 0.5 * (kCreep - kCreepBack), w = kCreep + kCreepBack;
    return std::sqrt(m * m + w * w / 12.0);
  }

 private:
  SampleClockSettings s_;
  bool started_ = false;
  double t_s_ = 0.0, period_s_ = 0.01, last_arrival_s_ = 0.0;
  double segment_t0_s_ = 0.0;  // a_0: the segment's first arrival
  double segment_n_ = 0.0;     // k: samples since it
  double segment_points_ = 0.0;  // of them in the rate fit, with the first
  double sum_k_ = 0.0, sum_a_ = 0.0, sum_kk_ = 0.0, sum_ka_ = 0.0;  // the segment's running sums
  double samples_ = 0.0;                   // in every segment
  bool segment_rate_measured_ = false;     // the segment began with the rate measured
  double past_sxx_ = 0.0, past_sxy_ = 0.0;  // the ended segments' centred sums (the pooled slope)
};

class LineDecoder {
 public:
  explicit LineDecoder(const LineDecoderSettings& s = {});
  // Decodes every line the bytes complete; appends the samples to out. arrival_t_s: when
  // these bytes arrived (a steady clock, seconds). Never throws on any input.
  void feed(const char* data, std::size_t n, double arrival_t_s, std::vector<LiveSample>& out);
  void feed(const std::string& bytes, double arrival_t_s, std::vector<LiveSample>& out) {
    feed(bytes.data(), bytes.size(), arrival_t_s, out);
  }
  // The stream has ended: the lines held after a silence are stamped (SampleClockSettings::
  // hold_s) and appended to out; a line without its end is counted as kIncomplete.
  void finish(std::vector<LiveSample>& out);

  const LineStats& stats() const { return stats_; }
  const CalibrationEcho& calibration_echo() const { return echo_; }
  // The protocol in use: the setting, or what auto locked onto (kAuto before any sample).
  LineProtocol protocol() const { return locked_; }

 private:
  void line(std::string_view text, double arrival_t_s, std::vector<LiveSample>& out);
  void skip(SkipReason r) { ++stats_.skipped[static_cast<std::size_t>(r)]; }
  // A sample without time: stamped now, or held after a silence until the backlog's count or
  // hold_s tells a host's stall from the device's pause.
  void timeless(LiveSample s, double arrival_t_s, std::vector<LiveSample>& out);
  void push(const LiveSample& s, std::vector<LiveSample>& out);
  void release_held(bool stall, std::vector<LiveSample>& out);

  LineDecoderSettings s_;
  SampleClock clock_;
  LineProtocol locked_;
  std::string pending_;
  bool dropping_ = false;      // inside a line longer than max_line_bytes
  bool after_cr_ = false;      // the previous byte ended a line with CR (an LF after it is no line)
  // A generic row's columns: the layout's order until a header line names them.
  struct Columns {
    int t = 0, gyr[3] = {1, 2, 3}, acc[3] = {4, 5, 6}, mag[3] = {7, 8, 9};
    double gyr_scale = 1.0, acc_scale = 1.0, mag_scale = 1.0;
    bool has_mag = true;
    int count = -1;  // fields in a row, from the header; -1: 7 or 10 (no header seen)
  } columns_;
  bool has_last_t_ = false;
  double last_t_s_ = 0.0;
  CalibrationEcho echo_;
  LineStats stats_;
  struct Held {
    LiveSample sample;
    double arrival_t_s;
  };
  std::vector<Held> held_;
  double hold_from_s_ = 0.0, hold_expected_ = 0.0;  // the first held line's arrival; the silence in periods
};

}  // namespace magcone::io
