// Replay over a recording that grows while it is replayed (replay.hpp extend/ready, the live
// run's stepping): stepping only while ready() as chunks of seeded sizes arrive, then to the
// end, gives the replay of the final recording event for event (asynchronous streams, a
// magnetometer lag, the rest tracking); the rest period find_rest_period reports is the one
// mode detect uses, and mode window over it gives the same run; fixed nominal intervals
// equal to the recording's own change nothing; the baselines fitted again over the grown
// window are those of the replay of the final recording.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <gtest/gtest.h>

#include "magcone/replay.hpp"
#include "magcone/rng.hpp"
#include "magcone/simulation.hpp"
#include "replay_support.hpp"
#include "test_support.hpp"

namespace magcone {
namespace {

// A rest, a spin and a tumble with a gyro bias, the magnetometer at half the gyro's rate.
Recording simulated_recording() {
  Scenario sc = test::load_preset("rest-spin-tumble");
  sc.duration_s = 30.0;
  sc.motion.segments[1].duration_s = 8.0;  // the tumble from 18 s: the fits need its directions
  sc.magnetometer.rate_hz = sc.gyro.rate_hz / 2.0;
  sc.gyro.bias_deg_s = Vec3(0.3, -0.2, 0.1);
  return test::record(sc, false);
}

struct Event {
  double t_s;
  Vec3 hard_iron, field, hard_iron_3sigma;
  double heading, nis;
};

Event event_of(const Replay& r) {
  const ReplaySnapshot& s = r.snapshot();
  return {s.t_s, s.hard_iron_body_est_uT, s.field_body_est_uT, s.hard_iron_3sigma_uT, s.euler_est.yaw_rad, s.nis};
}

// The settings a live run fixes at its start, from the part of the recording it has then.
ReplaySettings fixed_start(const Recording& rec) {
  ReplaySettings s = replay_defaults();
  const auto rest = find_rest_period(rec, s.gyro_bias);
  EXPECT_TRUE(rest.has_value());
  s.gyro_bias.mode = GyroBiasMode::kWindow;
  s.gyro_bias.window_from_s = rest->first;
  s.gyro_bias.window_to_s = rest->second;
  s.magnetometer_delay.estimate = false;
  s.magnetometer_delay.value_s = 0.004;  // a lag: readings are taken 4 ms before their stamps
  s.nominal_gyro_dt_s = 0.01;
  s.nominal_mag_dt_s = 0.02;
  return s;
}

TEST(ReplayGrowing, SteppingWhileReadyGivesTheReplayOfTheFinalRecording) {
  const Recording full = simulated_recording();
  // The first 4 s (inside the rest, as a live run starts), then chunks of 1 to 60 gyro samples.
  Recording growing, naive_growing;
  growing.source = full.source;
  growing.format = full.format;
  std::size_t i = 0, k = 0;
  auto take_until = [&](double t) {
    for (; i < full.imu.size() && full.imu[i].t_s <= t; ++i) growing.imu.push_back(full.imu[i]);
    for (; k < full.mag.size() && full.mag[k].t_s <= t; ++k) growing.mag.push_back(full.mag[k]);
  };
  take_until(4.0);
  naive_growing = growing;
  // What a live run fixes from the part it has at its start (the rest so far, not the whole).
  const ReplaySettings s = fixed_start(growing);
  std::vector<Event> want;
  Replay whole(full, s);
  while (whole.step()) want.push_back(event_of(whole));

  Replay live(growing, s);
  // The same chunks stepped as far as each one goes, ignoring ready(): the gate must matter.
  Replay naive(naive_growing, s);
  std::vector<Event> got, naive_got;
  Rng rng(21);
  while (i < full.imu.size()) {
    const std::size_t n = 1 + static_cast<std::size_t>(rng.uniform() * 60.0);
    const std::size_t i0 = i, k0 = k;
    take_until(full.imu[std::min(full.imu.size() - 1, i + n - 1)].t_s);
    naive_growing.imu.insert(naive_growing.imu.end(), full.imu.begin() + static_cast<std::ptrdiff_t>(i0),
                             full.imu.begin() + static_cast<std::ptrdiff_t>(i));
    naive_growing.mag.insert(naive_growing.mag.end(), full.mag.begin() + static_cast<std::ptrdiff_t>(k0),
                             full.mag.begin() + static_cast<std::ptrdiff_t>(k));
    live.extend();
    naive.extend();
    while (live.ready()) {
      ASSERT_TRUE(live.step());
      got.push_back(event_of(live));
    }
    EXPECT_FALSE(live.done());
    while (naive.step()) naive_got.push_back(event_of(naive));
  }
  while (live.step()) got.push_back(event_of(live));
  bool naive_differs = naive_got.size() != want.size();
  for (std::size_t e = 0; !naive_differs && e < want.size(); ++e)
    naive_differs = naive_got[e].t_s != want[e].t_s || naive_got[e].hard_iron != want[e].hard_iron;
  EXPECT_TRUE(naive_differs) << "stepping each chunk to its end gives the final replay too: the test checks nothing";
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t e = 0; e < want.size(); ++e) {
    ASSERT_EQ(got[e].t_s, want[e].t_s) << "event " << e;
    ASSERT_EQ(got[e].hard_iron, want[e].hard_iron) << "event " << e << " at " << want[e].t_s << " s";
    ASSERT_EQ(got[e].field, want[e].field) << "event " << e;
    ASSERT_EQ(got[e].hard_iron_3sigma, want[e].hard_iron_3sigma) << "event " << e;
    ASSERT_EQ(got[e].heading, want[e].heading) << "event " << e;
    ASSERT_EQ(got[e].nis, want[e].nis) << "event " << e;
  }
  const ReplaySummary a = whole.summary(), b = live.summary();
  EXPECT_EQ(a.hard_iron_est_uT, b.hard_iron_est_uT);
  EXPECT_EQ(a.dominant_case, b.dominant_case);
  EXPECT_EQ(a.observability_rank_max, b.observability_rank_max);
  EXPECT_EQ(a.gyro_bias.rest_updates, b.gyro_bias.rest_updates);
  EXPECT_GT(a.gyro_bias.rest_updates, 0) << "the rest tracking was not exercised";
  // The fits were made from the first 4 s at the start; again over everything, they are the
  // replay of the final recording's.
  live.refit_baselines();
  const ReplaySummary c = live.summary();
  EXPECT_EQ(test::baseline(c, "sphere_fit").available, test::baseline(a, "sphere_fit").available);
  EXPECT_TRUE(test::baseline(a, "sphere_fit").available);
  EXPECT_EQ(test::baseline(c, "sphere_fit").offset_uT, test::baseline(a, "sphere_fit").offset_uT);
  EXPECT_EQ(test::baseline(c, "ellipsoid_fit").soft_iron, test::baseline(a, "ellipsoid_fit").soft_iron);
}

TEST(ReplayGrowing, TheRestPeriodFoundIsModeDetectsAndModeWindowOverItIsTheSameRun) {
  const Recording rec = simulated_recording();
  ReplaySettings detect = replay_defaults();
  const auto rest = find_rest_period(rec, detect.gyro_bias);
  ASSERT_TRUE(rest.has_value());
  Replay d(rec, detect);
  EXPECT_TRUE(d.gyro_bias().found);
  EXPECT_EQ(rest->first, d.gyro_bias().from_s);
  EXPECT_EQ(rest->second, d.gyro_bias().to_s);
  ReplaySettings window = detect;
  window.gyro_bias.mode = GyroBiasMode::kWindow;
  window.gyro_bias.window_from_s = rest->first;
  window.gyro_bias.window_to_s = rest->second;
  const ReplaySummary a = test::replay(rec, detect), b = test::replay(rec, window);
  EXPECT_EQ(a.gyro_bias.bias_rad_s, b.gyro_bias.bias_rad_s);
  EXPECT_EQ(a.r_uT_used, b.r_uT_used);
  EXPECT_EQ(a.hard_iron_est_uT, b.hard_iron_est_uT);
  // No rest at all: nothing found.
  Recording spinning = rec;
  for (ImuRecord& r : spinning.imu) r.gyro_body_rad_s += Vec3(0.0, 0.0, 1.0 + 0.5 * std::sin(r.t_s));
  EXPECT_FALSE(find_rest_period(spinning, detect.gyro_bias).has_value());
}

TEST(ReplayGrowing, NominalIntervalsEqualToTheRecordingsChangeNothingAndOthersDo) {
  const Recording rec = simulated_recording();
  const ReplaySettings s = replay_defaults();
  // The recording's own median intervals, to the bit (the simulation's stamps are sums of its
  // steps: 0.01 s and 0.02 s only to rounding).
  auto median = [](const auto& v) {
    std::vector<double> d;
    for (std::size_t j = 1; j < v.size(); ++j) d.push_back(v[j].t_s - v[j - 1].t_s);
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    return d[d.size() / 2];
  };
  ReplaySettings same = s;
  same.nominal_gyro_dt_s = median(rec.imu);
  same.nominal_mag_dt_s = median(rec.mag);
  ReplaySettings other = s;
  other.nominal_gyro_dt_s = 0.05;
  const ReplaySummary a = test::replay(rec, s), b = test::replay(rec, same), c = test::replay(rec, other);
  EXPECT_EQ(a.hard_iron_est_uT, b.hard_iron_est_uT);
  EXPECT_EQ(a.observability.spread_floor_deg, b.observability.spread_floor_deg);
  EXPECT_NE(a.observability.spread_floor_deg, c.observability.spread_floor_deg);
}

}  // namespace
}  // namespace magcone
