// Live sensor lines (line_protocol.hpp): MotionCal's Raw: counts scaled as MotionCal scales
// them, Adafruit's Uni: lines, generic rows, the sensor axes to FRD, bytes cut anywhere, every
// skip reason counted, the arrival-time clock, and live sessions written as generic
// recordings that load back to the same numbers.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "magcone/io/json_settings.hpp"
#include "magcone/io/line_protocol.hpp"
#include "magcone/io/live_source.hpp"
#include "magcone/io/recording_io.hpp"

namespace magcone {
namespace {

using io::LineDecoder;
using io::LineDecoderSettings;
using io::LineProtocol;
using io::LiveSample;
using io::SkipReason;

constexpr double kG = kStandardGravity_m_s2;

std::size_t skipped(const LineDecoder& d, SkipReason r) { return d.stats().skipped[static_cast<std::size_t>(r)]; }

std::vector<LiveSample> decode(LineDecoder& d, const std::string& bytes, double t = 0.0) {
  std::vector<LiveSample> out;
  d.feed(bytes, t, out);
  return out;
}

void expect_balanced(const io::LineStats& s) {
  EXPECT_EQ(s.lines, s.samples + s.skipped_total() + s.text_lines + s.other_protocol + s.calibration_echoes + s.headers);
}

TEST(LineProtocol, RawCountsScaleAsMotionCalAndTurnIntoFrd) {
  LineDecoder d;
  const auto out = decode(d, "Raw:8192,-4096,100,16,-32,800,123,-456,789\r\n");
  ASSERT_EQ(out.size(), 1u);
  // MotionCal: accel count / 8192 g, gyro count / 16 deg/s, mag count * 0.1 uT (imuread.h),
  // in sensor axes z up; FRD = (x, -y, -z).
  const Vec3 a_sensor_g(1.0, -0.5, 100.0 / 8192.0), w_sensor_deg_s(1.0, -2.0, 50.0), m_sensor_uT(12.3, -45.6, 78.9);
  const LiveSample& s = out[0];
  EXPECT_NEAR(s.accel_body_m_s2.x(), a_sensor_g.x() * kG, 1e-12);
  EXPECT_NEAR(s.accel_body_m_s2.y(), -a_sensor_g.y() * kG, 1e-12);
  EXPECT_NEAR(s.accel_body_m_s2.z(), -a_sensor_g.z() * kG, 1e-12);
  EXPECT_NEAR(s.gyro_body_rad_s.x(), w_sensor_deg_s.x() * kPi / 180.0, 1e-12);
  EXPECT_NEAR(s.gyro_body_rad_s.y(), -w_sensor_deg_s.y() * kPi / 180.0, 1e-12);
  EXPECT_NEAR(s.gyro_body_rad_s.z(), -w_sensor_deg_s.z() * kPi / 180.0, 1e-12);
  ASSERT_TRUE(s.has_mag);
  EXPECT_NEAR(s.mag_body_uT.x(), m_sensor_uT.x(), 1e-12);
  EXPECT_NEAR(s.mag_body_uT.y(), -m_sensor_uT.y(), 1e-12);
  EXPECT_NEAR(s.mag_body_uT.z(), -m_sensor_uT.z(), 1e-12);
  EXPECT_EQ(d.protocol(), LineProtocol::kRaw);
}

TEST(LineProtocol, BoardLyingFlatReadsGravityUpInFrdAsTheCore) {
  // A level board at rest: +1 g on the sensor's z (up). The core's specific force at rest is
  // -G_body = (0, 0, -g) in FRD.
  LineDecoder d;
  const auto out = decode(d, "Raw:0,0,8192,0,0,0,200,0,-400\n");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].accel_body_m_s2.z(), -kG, 1e-12);
  EXPECT_NEAR(out[0].mag_body_uT.z(), 40.0, 1e-12);  // the field's downward part, northern hemisphere
}

TEST(LineProtocol, UniLinesInAdafruitUnits) {
  LineDecoderSettings s;
  s.protocol = LineProtocol::kUni;
  LineDecoder d(s);
  const auto out = decode(d, "Uni:0.10,-0.20,9.81,0.0100,-0.0200,0.0300,20.5,-3.25,-40.00\n");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR((out[0].accel_body_m_s2 - Vec3(0.10, 0.20, -9.81)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((out[0].gyro_body_rad_s - Vec3(0.01, 0.02, -0.03)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((out[0].mag_body_uT - Vec3(20.5, 3.25, 40.0)).norm(), 0.0, 1e-12);
}

TEST(LineProtocol, AutoLocksOntoTheFirstSampleLinesProtocol) {
  // The Adafruit sketch prints both lines for every reading; each reading counts once.
  const std::string adafruit = "Raw:1,2,8192,0,0,0,10,20,30\nUni:0.01,0.02,9.80,0.0,0.0,0.0,1.00,2.00,3.00\n";
  std::string stream;
  for (int k = 0; k < 5; ++k) stream += adafruit;
  LineDecoder automatic;
  EXPECT_EQ(decode(automatic, stream).size(), 5u);
  EXPECT_EQ(automatic.protocol(), LineProtocol::kRaw);
  EXPECT_EQ(automatic.stats().other_protocol, 5u);
  LineDecoderSettings uni;
  uni.protocol = LineProtocol::kUni;
  LineDecoder chosen(uni);
  const auto out = decode(chosen, stream);
  ASSERT_EQ(out.size(), 5u);
  EXPECT_NEAR(out[0].mag_body_uT.x(), 1.0, 1e-12);
  EXPECT_EQ(chosen.stats().other_protocol, 5u);
  expect_balanced(automatic.stats());
  expect_balanced(chosen.stats());
}

TEST(LineProtocol, BytesCutAnywhereGiveTheSameSamples) {
  std::string stream = "Adafruit AHRS - IMU Calibration!\r\n";
  for (int k = 0; k < 40; ++k)
    stream += "Raw:" + std::to_string(k * 7 - 100) + ",-3,8190," + std::to_string(k) + ",0,-5,300,-" + std::to_string(k) +
              ",-500" + (k % 3 == 0 ? "\r\n" : k % 3 == 1 ? "\n" : "\r");
  LineDecoder whole;
  const auto expected = decode(whole, stream);
  ASSERT_EQ(expected.size(), 40u);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    LineDecoder d;
    std::vector<LiveSample> got;
    std::size_t at = 0;
    while (at < stream.size()) {
      const std::size_t n = std::min<std::size_t>(stream.size() - at, 1 + rng() % (trial < 5 ? 2 : 40));
      d.feed(stream.data() + at, n, 0.0, got);
      at += n;
    }
    ASSERT_EQ(got.size(), expected.size()) << "trial " << trial;
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i].mag_body_uT, expected[i].mag_body_uT);
    EXPECT_EQ(d.stats().lines, 41u);  // a CRLF cut between CR and LF is still one line end
    EXPECT_EQ(d.stats().text_lines, 1u);
  }
}

TEST(LineProtocol, EveryBrokenLineIsSkippedAndCountedByReason) {
  LineDecoderSettings s;
  s.max_line_bytes = 80;
  LineDecoder d(s);
  const std::string good = "Raw:0,0,8192,0,0,0,200,0,-400\n";
  const std::string stream = good +
                             "Raw:0,0,8192,0,0,0,200,0\n"            // eight fields
                             "Raw:0,0,8192,0,0,0,200,0,-400,5\n"     // ten
                             "Raw:0,0,81.5,0,0,0,200,0,-400\n"       // not an integer
                             "Raw:0,0,8192,0,x,0,200,0,-400\n"       // not a number
                             "Raw:0,0,8192,0,nan,0,200,0,-400\n"     // NaN
                             "Raw:0,0,8192,0,0,0,200,0,-INF\n"       // infinite
                             "Raw:0,0,32768,0,0,0,200,0,-400\n"      // beyond int16
                             "Raw:0,0,-32769,0,0,0,200,0,-400\n"     // beyond int16
                             "Raw:0,0,1234567890123,0,0,0,200,0,-400\n" +
                             std::string("Raw:0,0,8\x01\xff" "92,0,0,0,200,0,-400\n") +  // line noise
                             "Raw:" + std::string(200, '1') + "\n" +  // too long
                             good + "Cal1:0.000,0.000,0.000,0.000,0.000,0.000,1.500,-2.250,30.000,48.500\n" +
                             "Cal2:1.0000,0.0100,0.0200,0.0100,0.9900,0.0000,0.0200,0.0000,1.0100\n" + "Raw:0,0,8192,0,0,0";
  auto out = decode(d, stream);
  EXPECT_EQ(out.size(), 2u);
  EXPECT_EQ(skipped(d, SkipReason::kFieldCount), 2u);
  EXPECT_EQ(skipped(d, SkipReason::kUnparsable), 2u);
  EXPECT_EQ(skipped(d, SkipReason::kNotFinite), 2u);
  EXPECT_EQ(skipped(d, SkipReason::kOutOfRange), 3u);
  EXPECT_EQ(skipped(d, SkipReason::kGarbled), 1u);
  EXPECT_EQ(skipped(d, SkipReason::kTooLong), 1u);
  EXPECT_EQ(skipped(d, SkipReason::kIncomplete), 0u);
  d.finish(out);  // the stream ends inside the last line
  EXPECT_EQ(skipped(d, SkipReason::kIncomplete), 1u);
  EXPECT_EQ(d.stats().skipped_total(), 12u);
  EXPECT_EQ(d.stats().calibration_echoes, 2u);
  expect_balanced(d.stats());
  // The sketch's echo of what it stores (Cal1: offsets, hard iron, field; Cal2: soft iron).
  const io::CalibrationEcho& e = d.calibration_echo();
  ASSERT_TRUE(e.has_cal1 && e.has_cal2);
  EXPECT_DOUBLE_EQ(e.cal1[6], 1.5);
  EXPECT_DOUBLE_EQ(e.cal1[7], -2.25);
  EXPECT_DOUBLE_EQ(e.cal1[9], 48.5);
  EXPECT_DOUBLE_EQ(e.cal2[1], 0.01);
  EXPECT_DOUBLE_EQ(e.cal2[8], 1.01);
  EXPECT_STREQ(io::skip_reason_name(SkipReason::kTooLong), "too_long");
}

TEST(LineProtocol, UniValuesBeyondThePhysicalRangesAreSkipped) {
  LineDecoderSettings s;
  s.protocol = LineProtocol::kUni;
  LineDecoder d(s);
  decode(d, "Uni:0,0,2001,0,0,0,1,2,3\nUni:0,0,9.8,1746,0,0,1,2,3\nUni:0,0,9.8,0,0,0,1,2,100001\nUni:0,0,9.8,0,0,0,1,2,3e999\n"
            "Uni:0,0,9.8,0,0,0,1,2,3\n");
  EXPECT_EQ(d.stats().samples, 1u);
  EXPECT_EQ(skipped(d, SkipReason::kOutOfRange), 4u);
}

TEST(LineProtocol, GenericRowsByTheirHeaderAndUnits) {
  LineDecoder d;
  const auto out = decode(d,
                          "t_s,acc_x_g,acc_y_g,acc_z_g,gyr_x_deg_s,gyr_y_deg_s,gyr_z_deg_s,mag_x_gauss,mag_y_gauss,mag_z_gauss\n"
                          "10.00,0,0,-1,90,0,0,0.2,0,0.4\n"
                          "10.01,0,0,-1,90,0,0,,,\n"
                          "10.02,0,0,-1,90,0,0,nan,nan,nan\n"
                          "10.02,0,0,-1,90,0,0,0.2,0,0.4\n"    // time does not increase
                          "10.03,0,0,-1,90,0,0,0.2,,0.4\n"     // a partial magnetometer group
                          "11.00,0,0,-1,90,0,0,0.2,0,0.4\n");  // after a gap of 0.97 s
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(d.protocol(), LineProtocol::kGeneric);
  EXPECT_DOUBLE_EQ(out[0].t_s, 10.0);
  EXPECT_NEAR(out[0].gyro_body_rad_s.x(), kPi / 2, 1e-12);
  EXPECT_NEAR(out[0].accel_body_m_s2.z(), -kG, 1e-12);
  EXPECT_NEAR((out[0].mag_body_uT - Vec3(20, 0, 40)).norm(), 0.0, 1e-12);
  EXPECT_FALSE(out[1].has_mag);
  EXPECT_FALSE(out[2].has_mag);
  EXPECT_TRUE(out[3].after_gap);
  EXPECT_FALSE(out[2].after_gap);
  EXPECT_EQ(skipped(d, SkipReason::kTimeOrder), 1u);
  EXPECT_EQ(skipped(d, SkipReason::kUnparsable), 1u);
  EXPECT_EQ(d.stats().gaps, 1u);
  EXPECT_EQ(d.stats().headers, 1u);
  expect_balanced(d.stats());
}

TEST(LineProtocol, GenericRowsWithoutAHeaderTakeTheLayoutsOrder) {
  LineDecoder d;
  const auto out = decode(d, "0.5,0.1,0.2,0.3,0,0,-9.8,20,0,45\n0.51,0.1,0.2,0.3,0,0,-9.8\n0.52,1,2\n");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].gyro_body_rad_s, Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(out[0].mag_body_uT, Vec3(20, 0, 45));
  EXPECT_FALSE(out[1].has_mag);
  EXPECT_EQ(skipped(d, SkipReason::kFieldCount), 1u);
}

// A device at rate_hz read in bursts: each read, max_wait_s or less after the last, hands
// over every line that arrived since, all with the read's time. Checks what the stamps must
// hold after the first second: the device's period, an error (less its mean, a constant
// latency) with a standard deviation under 4 ms, no gap, and stamps that always increase.
void expect_clock_keeps_the_device_time(double rate_hz, double max_wait_s, unsigned seed) {
  SCOPED_TRACE(testing::Message() << rate_hz << " Hz, reads up to " << max_wait_s << " s apart, seed " << seed);
  io::SampleClock clock;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> wait(0.0, max_wait_s);
  const int n = 3000;
  double read_at = 0.0;
  int next = 0;
  std::vector<double> stamps, truth;
  while (next < n) {
    read_at += wait(rng);
    while (next < n && next / rate_hz <= read_at) {
      bool gap = false;
      stamps.push_back(clock.stamp(read_at, gap));
      truth.push_back(next / rate_hz);
      ASSERT_FALSE(gap);
      ++next;
    }
  }
  const int from = n / 3;
  EXPECT_NEAR((stamps.back() - stamps[from]) / (n - 1 - from) * rate_hz, 1.0, 0.005);
  double mean = 0.0, var = 0.0;
  for (int k = from; k < n; ++k) mean += stamps[k] - truth[k];
  mean /= n - from;
  for (int k = from; k < n; ++k) var += std::pow(stamps[k] - truth[k] - mean, 2);
  EXPECT_LT(std::sqrt(var / (n - from)), 0.004);
  for (int k = 1; k < n; ++k) ASSERT_GT(stamps[k], stamps[k - 1]);
}

TEST(LineProtocol, ClockKeepsTheDevicesRateAndSmoothsTheReadJitter) {
  // A sketch at 90 Hz (MotionCal assumes 100), or 100 or 250 Hz, read every 0-25 ms.
  for (double rate_hz : {90.0, 100.0, 250.0}) expect_clock_keeps_the_device_time(rate_hz, 0.025, 3);
}

TEST(LineProtocol, ClockKeepsTheSpacingOfLinesReadInLongBursts) {
  // A browser's event loop hands the port's bytes over every 0-200 ms: twenty lines at a
  // time share one arrival. The stamps, whose steps are the gyro's integration times, must
  // not follow the reads' pattern (up to 20 periods).
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u}) expect_clock_keeps_the_device_time(100.0, 0.2, seed);
}

TEST(LineProtocol, ClockKeepsTheDevicesRateOverASilence) {
  // A sketch at 90 Hz read every 0-25 ms; it stops for 1 s (the board paused) and the page,
  // busy when it resumes, reads its first 20 lines at once. The rate measured before the
  // silence is the device's after it, and the backlog keeps its spacing: every step after
  // the silence is the device's period within 1 % (0.35 % here; measuring the rate again
  // from the new segment's start and pulling the stamps back to that late first read
  // squeezed steps to a quarter period).
  io::SampleClock clock;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> wait(0.0, 0.025);
  const double rate_hz = 90.0;
  double read_at = 0.0;
  int next = 0;
  for (; next < 600; ++next) {
    while (next / rate_hz > read_at) read_at += wait(rng);
    bool gap = false;
    clock.stamp(read_at, gap);
    ASSERT_FALSE(gap);
  }
  const int resume = next + 90;  // the lines of the silence were never sent
  read_at = (resume + 19) / rate_hz + 0.004;
  std::vector<double> stamps;
  for (int k = resume; k < resume + 600; ++k) {
    if (k >= resume + 20)
      while (k / rate_hz > read_at) read_at += wait(rng);
    bool gap = false;
    stamps.push_back(clock.stamp(read_at, gap));
    EXPECT_EQ(gap, k == resume) << k;
  }
  EXPECT_NEAR(clock.period_s() * rate_hz, 1.0, 0.002);
  for (std::size_t i = 1; i < stamps.size(); ++i)
    ASSERT_NEAR((stamps[i] - stamps[i - 1]) * rate_hz, 1.0, 0.01) << "step " << i << " after the silence";
}

TEST(LineProtocol, SilenceLongerThanTheGapStartsANewSegment) {
  LineDecoder d;
  std::vector<LiveSample> out;
  for (int k = 0; k < 100; ++k) d.feed("Raw:0,0,8192,0,0,0,200,0,-400\n", k * 0.01, out);
  for (int k = 0; k < 100; ++k) d.feed("Raw:0,0,8192,0,0,0,200,0,-400\n", 3.0 + k * 0.01, out);
  ASSERT_EQ(out.size(), 200u);
  EXPECT_TRUE(out[100].after_gap);
  EXPECT_EQ(d.stats().gaps, 1u);
  EXPECT_NEAR(out[100].t_s, 3.0, 1e-12);
  EXPECT_NEAR(out[199].t_s - out[100].t_s, 0.99, 0.01);
}

// A board at 100 Hz read every 10 ms, then for stall_s nothing is read: a host that stopped
// reading (the lines wait in the port's buffer and arrive at once) or a board that paused
// (its lines of that time never sent). Returns the samples out of the decoder, the stream
// ended after 2 s more.
std::vector<LiveSample> around_a_silence(LineDecoder& d, double stall_s, bool host_stalled) {
  std::vector<LiveSample> out;
  const std::string line = "Raw:0,0,8192,0,0,0,200,0,-400\n";
  const int before = 300, silence = static_cast<int>(std::lround(stall_s * 100.0)), after = 200;
  for (int k = 0; k < before; ++k) d.feed(line, k * 0.01 + 0.002, out);
  const double resume_s = (before + silence) * 0.01 + 0.002;
  if (host_stalled) {  // the backlog, in 64-line reads a millisecond apart
    for (int k = 0; k < silence; k += 64) {
      std::string burst;
      for (int j = k; j < std::min(silence, k + 64); ++j) burst += line;
      d.feed(burst, resume_s + 0.001 * (k / 64), out);
    }
  }
  for (int k = 0; k < after; ++k) d.feed(line, resume_s + 0.01 + k * 0.01, out);
  d.finish(out);
  return out;
}

TEST(LineProtocol, AHostsStallIsNoGapAndADevicesPauseIs) {
  for (double stall_s : {0.6, 1.5, 4.0}) {
    SCOPED_TRACE(testing::Message() << stall_s << " s");
    LineDecoder host;
    const std::vector<LiveSample> read_late = around_a_silence(host, stall_s, true);
    // Every line comes out, none after a gap, and the backlog keeps the device's spacing.
    ASSERT_EQ(read_late.size(), static_cast<std::size_t>(500 + std::lround(stall_s * 100.0)));
    EXPECT_EQ(host.stats().gaps, 0u);
    double worst_step = 0.0;
    for (std::size_t i = 1; i < read_late.size(); ++i) {
      EXPECT_FALSE(read_late[i].after_gap) << i;
      worst_step = std::max(worst_step, read_late[i].t_s - read_late[i - 1].t_s);
      ASSERT_GT(read_late[i].t_s, read_late[i - 1].t_s) << i;
    }
    EXPECT_LT(worst_step, 0.0125);
    EXPECT_NEAR(read_late.back().t_s - read_late.front().t_s, (read_late.size() - 1) * 0.01, 0.05);

    LineDecoder board;
    const std::vector<LiveSample> paused = around_a_silence(board, stall_s, false);
    ASSERT_EQ(paused.size(), 500u);
    EXPECT_EQ(board.stats().gaps, 1u);
    EXPECT_TRUE(paused[300].after_gap);
    EXPECT_NEAR(paused[300].t_s - paused[299].t_s, stall_s + 0.01, 0.02);  // the turn of the silence is unmeasured
    expect_balanced(board.stats());
  }
}

TEST(LineProtocol, HeldLinesComeOutWhenTheStreamEnds) {
  // The board pauses and is unplugged 0.1 s after it resumed: the lines held to tell a pause
  // from a stall are not lost.
  LineDecoder d;
  std::vector<LiveSample> out;
  const std::string line = "Raw:0,0,8192,0,0,0,200,0,-400\n";
  for (int k = 0; k < 100; ++k) d.feed(line, k * 0.01, out);
  for (int k = 0; k < 10; ++k) d.feed(line, 2.0 + k * 0.01, out);
  EXPECT_EQ(out.size(), 100u);  // held: ten lines after a 1 s silence could still be a backlog's start
  d.finish(out);
  ASSERT_EQ(out.size(), 110u);
  EXPECT_TRUE(out[100].after_gap);
  EXPECT_EQ(d.stats().samples, 110u);
}

TEST(LineProtocol, RandomBytesNeverStallTheDecoder) {
  std::mt19937 rng(11);
  const std::string pieces[] = {"Raw:", "Uni:", "Cal1:", ",", "-", "12", "nan", "\r", "\n", "t_s", "gyr_x_rad_s", "\xff", "\0",
                                "9.5e3", " ", "32767"};
  for (int trial = 0; trial < 50; ++trial) {
    std::string junk;
    for (int k = 0; k < 2000; ++k) junk += pieces[rng() % 16];
    LineDecoder d;
    std::vector<LiveSample> out;
    d.feed(junk, 0.0, out);
    d.feed("\nRaw:0,0,8192,0,0,0,200,0,-400\n", 1.0, out);  // and it still reads a good line after
    d.finish(out);
    for (const LiveSample& s : out) {
      ASSERT_TRUE(s.gyro_body_rad_s.allFinite() && s.accel_body_m_s2.allFinite() && s.mag_body_uT.allFinite());
    }
    expect_balanced(d.stats());
    EXPECT_EQ(d.stats().bytes, junk.size() + 31);
  }
}

TEST(LineProtocol, SettingsRoundTripThroughJson) {
  LineDecoderSettings s;
  s.protocol = LineProtocol::kUni;
  s.clock.nominal_rate_hz = 52.0;
  s.clock.prior_samples = 20.0;
  s.clock.max_gap_s = 1.5;
  s.max_line_bytes = 1000;
  const io::Json j = io::to_json(s);
  const LineDecoderSettings back = io::from_json<LineDecoderSettings>(j);
  EXPECT_EQ(io::to_json(back), j);
  EXPECT_EQ(j["protocol"], "uni");
  EXPECT_EQ(io::to_json(io::from_json<LineDecoderSettings>(io::Json::object())), io::to_json(LineDecoderSettings{}));
  EXPECT_THROW(io::from_json<LineDecoderSettings>(io::Json::parse(R"({"protocol": "morse"})")), io::SettingsError);
  EXPECT_THROW(io::from_json<LineDecoderSettings>(io::Json::parse(R"({"clock": {"prior_samples": 0}})")), io::SettingsError);
}

class LiveRecording : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("magcone-live-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(LiveRecording, WritesAGenericRecordingThatLoadsBackExactly) {
  LineDecoder d;
  std::vector<LiveSample> samples;
  for (int k = 0; k < 50; ++k)
    d.feed("Raw:" + std::to_string(k * 13 - 300) + ",77,8100,-3," + std::to_string(k) + ",11,301,-" + std::to_string(7 * k) +
               ",-499\n",
           0.0123 * k + 1e-7 * (k % 3), samples);
  samples[10].has_mag = false;  // a row without a magnetometer sample
  const std::string path = (dir_ / "live.csv").string();
  {
    std::ofstream f(path);
    io::LiveRecorder rec(f);
    for (const LiveSample& s : samples) rec.write(s);
    EXPECT_EQ(rec.rows(), samples.size());
  }
  const Recording loaded = io::load_recording(path, io::RecordingFormat::kGeneric);
  const Recording direct = io::live_recording(samples, path);
  ASSERT_EQ(loaded.imu.size(), 50u);
  ASSERT_EQ(loaded.mag.size(), 49u);
  ASSERT_EQ(direct.mag.size(), 49u);
  for (std::size_t i = 0; i < loaded.imu.size(); ++i) {
    EXPECT_EQ(loaded.imu[i].t_s, samples[i].t_s);
    EXPECT_EQ(loaded.imu[i].gyro_body_rad_s, samples[i].gyro_body_rad_s);
    EXPECT_EQ(loaded.imu[i].accel_body_m_s2, samples[i].accel_body_m_s2);
    EXPECT_EQ(direct.imu[i].accel_body_m_s2, samples[i].accel_body_m_s2);
  }
  for (std::size_t i = 0; i < loaded.mag.size(); ++i) {
    EXPECT_EQ(loaded.mag[i].t_s, direct.mag[i].t_s);
    EXPECT_EQ(loaded.mag[i].mag_body_uT, direct.mag[i].mag_body_uT);
  }
}

TEST(LiveSourceTest, DecodesPushedBytesAndEndsWithTheStreamsMessage) {
  auto stream = std::make_unique<io::PushByteStream>("stand-in");
  io::PushByteStream* push = stream.get();
  double now = 0.0;
  io::DecodingSource source(std::move(stream), {}, [&now] { return now; });
  std::vector<LiveSample> out;
  const std::string half = "Raw:0,0,8192,0,0,0,200";
  push->push(half.data(), half.size());
  EXPECT_TRUE(source.poll(out));
  EXPECT_TRUE(out.empty());
  push->push(",0,-400\nRaw:0,0,8192", 20);
  now = 0.01;
  EXPECT_TRUE(source.poll(out));
  EXPECT_EQ(out.size(), 1u);
  const std::uint8_t packet[3] = {117, 84, 0};
  EXPECT_TRUE(source.write(packet, 3));
  EXPECT_EQ(push->take_written(), std::string("uT\0", 3));
  push->end("unplugged");
  EXPECT_TRUE(source.poll(out));  // the end is seen; samples before it stay delivered
  EXPECT_FALSE(source.poll(out));
  EXPECT_EQ(source.end_message(), "unplugged");
  EXPECT_EQ(source.stats().skipped[static_cast<std::size_t>(SkipReason::kIncomplete)], 1u);
  EXPECT_FALSE(source.write(packet, 3));
  EXPECT_EQ(source.name(), "stand-in");
}

}  // namespace
}  // namespace magcone
