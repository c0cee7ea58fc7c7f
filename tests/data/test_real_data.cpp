// The method on real recordings nobody here made (../shared/data, or $MAGCONE_DATA), with
// the targets of the recordings issue. Each test skips, saying why, when its files are
// absent; the data are read in place, never copied into the project.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "magcone/io/device_io.hpp"
#include "magcone/io/lesson_io.hpp"
#include "magcone/io/recording_io.hpp"
#include "magcone/io/replay_io.hpp"
#include "magcone/replay.hpp"
#include "../unit/replay_support.hpp"

namespace magcone {
namespace {

namespace fs = std::filesystem;

std::string data_dir() {
  if (const char* env = std::getenv("MAGCONE_DATA")) return env;
  return MAGCONE_DEFAULT_DATA_DIR;
}

// Loads a recording or skips the calling test (GTEST_SKIP must run in the test body, hence
// the macro).
#define LOAD_OR_SKIP(rec, relative, format)                                                               \
  const std::string rec##_path = data_dir() + "/" + (relative);                                           \
  if (!fs::exists(rec##_path)) GTEST_SKIP() << "no recording at " << rec##_path << " (set MAGCONE_DATA)"; \
  const Recording rec = io::load_recording(rec##_path, io::RecordingFormat::format)

// BROAD's lab: about 44 uT at 69 deg inclination; its reference is aligned with magnetic
// north, so the declination is 0. The replay's defaults for the format, as the CLI uses.
ReplaySettings broad_settings(double t_from_s, double t_to_s, double settle_s) {
  ReplaySettings s = replay_defaults(io::find_device_profile("myon-aktos-t"));
  s.t_from_s = t_from_s;
  s.t_to_s = t_to_s;
  s.settle_s = settle_s;
  s.earth_field.magnitude_uT = 44.0;
  s.earth_field.inclination_deg = 69.0;
  s.earth_field.declination_deg = 0.0;
  return s;
}

using test::baseline;
using test::replay;

// Replays step by step and counts the scored samples where the fused heading is the
// filter's while the filter's heading error exceeds three times its own sigma plus 1 deg.
struct FusedTrust {
  ReplaySummary summary;
  std::size_t scored = 0, trusted_wrongly = 0;
};
FusedTrust replay_counting_trust(const Recording& rec, const ReplaySettings& s) {
  Replay r(rec, s);
  FusedTrust f;
  const double t_score = rec.imu.front().t_s > s.t_from_s ? rec.imu.front().t_s + s.settle_s : s.t_from_s + s.settle_s;
  while (r.step()) {
    const ReplaySnapshot& n = r.snapshot();
    if (!n.has_truth || n.t_s + 1e-9 < t_score) continue;
    ++f.scored;
    if (n.fused_uses_filter && std::abs(n.error.heading_rad) > 3.0 * n.heading_sigma_rad + rad(1.0)) ++f.trusted_wrongly;
  }
  f.summary = r.summary();
  return f;
}

TEST(RealData, BroadAttachedMagnetIsRemovedInFlight) {
  LOAD_OR_SKIP(rec, "broad/33_disturbed_attached_magnet_2cm.csv", kBroad);
  // The magnet is on the board from about 40 s to 98 s: a constant hard iron in 45..95 s.
  const FusedTrust f = replay_counting_trust(rec, broad_settings(45.0, 95.0, 20.0));
  const ReplaySummary& s = f.summary;
  ASSERT_TRUE(s.has_truth);
  EXPECT_LE(s.heading_rmse_deg, 4.0);
  EXPECT_LE(s.heading_rmse_filter_deg, 4.0);
  EXPECT_GT(s.heading_rmse_raw_deg, 20.0);  // tens of degrees off without compensation
  const BaselineResult& sphere = baseline(s, "sphere_fit");
  ASSERT_TRUE(sphere.available) << sphere.note;
  EXPECT_LT((s.hard_iron_est_uT - sphere.offset_uT).norm(), 2.0);
  EXPECT_GT(s.hard_iron_est_uT.norm(), 20.0);  // the magnet is really there (about 27 uT)
  // The motion separates T and dT (rank 6), though with the 35 deg a calibrated device's
  // split needs (observability.min_spread_deg) only for part of the window (0.32 measured;
  // 0.86 at the 0.5 deg default).
  EXPECT_EQ(s.observability_rank_max, 6);
  EXPECT_GT(s.case_share[static_cast<std::size_t>(ObservabilityCase::kChangingAxis)], 0.2);
  // The fused heading trusts the filter only while the filter can vouch for itself.
  ASSERT_GT(f.scored, 5000u);
  EXPECT_LE(static_cast<double>(f.trusted_wrongly), 0.02 * f.scored) << f.trusted_wrongly << " of " << f.scored;
  // Innovations no larger than the filter expects (NIS, 3 dof; R here comes from a rest
  // that ends as the magnet is attached, so it errs large).
  EXPECT_LT(s.nis_mean, 4.0);
}

// The method's home ground, scored as BROAD scores it (whole trial from t = 0, movement ==
// 1, the replay's defaults for broad with only the site's field): a magnet attached to the
// board (on from about 40 s, off 30-40 s before the end) and one fixed in the room. The
// fused heading beats VQF's in the same run by a clear margin (measured 1.3-1.8 deg against
// 2.2-3.5 on the attached magnets, 1.95 against 3.8 on 28), the lag found is the device's
// (12 ms on every trial), and the gate declares the attached magnet's changes.
class BroadMagnet : public ::testing::TestWithParam<const char*> {};

TEST_P(BroadMagnet, FusedHeadingBeatsVqfOverTheWholeTrial) {
  LOAD_OR_SKIP(rec, std::string("broad/") + GetParam() + ".csv", kBroad);
  const ReplaySummary s = replay(rec, broad_settings(-1e9, 1e9, 0.0));
  const BaselineResult& v = baseline(s, "vqf");
  ASSERT_GT(s.broad_samples_scored, 10000u) << s.broad_note;
  EXPECT_LT(s.broad_heading_rmse_deg, 0.8 * v.broad_heading_rmse_deg);
  EXPECT_LT(s.broad_heading_rmse_deg, 3.0);
  EXPECT_TRUE(s.magnetometer_delay.found) << s.magnetometer_delay.note;
  EXPECT_NEAR(s.magnetometer_delay.delay_s, 0.0124, 0.002);
  EXPECT_GT(s.mag_rejected, 0u);
}

INSTANTIATE_TEST_SUITE_P(Trials, BroadMagnet,
                         ::testing::Values("33_disturbed_attached_magnet_2cm", "34_disturbed_attached_magnet_3cm",
                                           "36_disturbed_attached_magnet_5cm", "28_disturbed_stationary_magnet_A"),
                         [](const ::testing::TestParamInfo<const char*>& param_info) {
                           return std::string(param_info.param).substr(0, 2);
                         });

TEST(RealData, BroadAttachedMagnetWindowProtocolStaysUnder4Deg) {
  // The window protocol of the earlier issues (45-95 s, settle 20): the method itself.
  LOAD_OR_SKIP(rec, "broad/33_disturbed_attached_magnet_2cm.csv", kBroad);
  const ReplaySummary s = replay(rec, broad_settings(45.0, 95.0, 20.0));
  EXPECT_LT(s.heading_rmse_deg, 4.0);
}

class BroadUndisturbed : public ::testing::TestWithParam<const char*> {};

TEST_P(BroadUndisturbed, NoWorseThanTheCalibratedMagnetometer) {
  LOAD_OR_SKIP(rec, std::string("broad/") + GetParam() + ".csv", kBroad);
  const ReplaySummary s = replay(rec, broad_settings(-1e9, 1e9, 20.0));
  ASSERT_TRUE(s.has_truth);
  // Calibrated magnetometer, no magnet: the filter must not make the heading worse (by
  // more than 1 deg) and must find (almost) no hard iron. The rest at the start is
  // unobservable, but the device's defaults know its residual hard iron to 1 uT: the
  // filter's heading is trusted from the first reading.
  EXPECT_LE(s.heading_rmse_deg, s.heading_rmse_raw_deg + 1.0);
  EXPECT_LT(s.hard_iron_est_uT.norm(), 2.0);
  EXPECT_GT(s.filter_heading_share, 0.9);
  EXPECT_GT(s.nis_mean, 0.5);
  EXPECT_LT(s.nis_mean, 12.0);  // 3 dof; the indoor field's non-uniformity shows in fast motion
  EXPECT_GT(s.filter_heading_share, 0.5);
  EXPECT_TRUE(s.gyro_bias.found) << s.gyro_bias.note;
}

INSTANTIATE_TEST_SUITE_P(Trials, BroadUndisturbed,
                         ::testing::Values("01_undisturbed_slow_rotation_A", "07_undisturbed_fast_rotation_B"));

// The VQF port against the published figures: VQF with its default parameters (the python
// vqf package on BROAD's original data, every row's magnetometer value included), BROAD's
// metric in deg. Trial 28 has a magnet in the room: VQF's disturbance rejection at work.
struct PublishedVqf {
  const char* trial;
  double heading_deg, inclination_deg;
};

class BroadVqf : public ::testing::TestWithParam<PublishedVqf> {};

TEST_P(BroadVqf, MatchesThePublishedFigures) {
  const PublishedVqf& p = GetParam();
  const std::string relative = std::string("broad/") + p.trial + ".csv";
  LOAD_OR_SKIP(rec, relative, kBroad);
  // As the replay runs it: only new magnetometer samples (held repeats dropped), VQF's
  // magnetometer interval their mean. Held values carry no news but the original run
  // updated with them every row, so the heading differs a little (up to 0.25 deg, trial 33).
  const ReplaySummary s = replay(rec, broad_settings(-1e9, 1e9, 0.0));
  const BaselineResult& v = baseline(s, "vqf");
  ASSERT_TRUE(v.available);
  EXPECT_NEAR(v.broad_heading_rmse_deg, p.heading_deg, 0.5);
  EXPECT_NEAR(v.broad_inclination_rmse_deg, p.inclination_deg, 0.05);
  // Fed as the original was (every row's value, held ones too), the port gives the
  // published figures to their last digit.
  io::RecordingLoadOptions keep;
  keep.drop_held_mag = false;
  const ReplaySummary held = replay(io::load_recording(rec_path, io::RecordingFormat::kBroad, keep),
                                    broad_settings(-1e9, 1e9, 0.0));
  EXPECT_NEAR(baseline(held, "vqf").broad_heading_rmse_deg, p.heading_deg, 0.006);
  EXPECT_NEAR(baseline(held, "vqf").broad_inclination_rmse_deg, p.inclination_deg, 0.006);
}

INSTANTIATE_TEST_SUITE_P(Trials, BroadVqf,
                         ::testing::Values(PublishedVqf{"01_undisturbed_slow_rotation_A", 1.89, 0.60},
                                           PublishedVqf{"07_undisturbed_fast_rotation_B", 1.43, 1.02},
                                           PublishedVqf{"28_disturbed_stationary_magnet_A", 3.86, 1.21}),
                         [](const ::testing::TestParamInfo<PublishedVqf>& param_info) {
                           return std::string(param_info.param.trial).substr(0, 2);
                         });

// BROAD's own metric, whole trial from t = 0, the benchmark's parameter set (the replay's
// defaults), with the gravity channel's accelerometer handling chosen.
enum class Tilt { kDefaults, kPlain, kAdaptive };
ReplaySummary broad_whole(const Recording& rec, Tilt tilt, bool track_rest = true) {
  ReplaySettings s = broad_settings(-1e9, 1e9, 0.0);
  if (tilt == Tilt::kPlain) s.gravity_filter = GravityFilterSettings{};  // every reading gravity + noise, r = 0.5
  if (tilt == Tilt::kAdaptive) {
    s.gravity_filter = GravityFilterSettings{};
    s.gravity_filter.accel_adaptive = true;
  }
  s.gyro_bias.track_rest = track_rest;
  return replay(rec, s);
}

// Hand-held translation: the accelerometer carries the hand's acceleration beside gravity.
// The nav-frame low-passes (the defaults: G's over 1 s, the reported tilt's over 2.5 s)
// average it out: BROAD's inclination error at most VQF's figure plus a margin, and well
// under the plain channel's on the fast trial (measured: 10: 0.47 -> 0.37, 14: 0.55 -> 0.45,
// 15: 1.31 -> 0.48; VQF 0.30, 0.41, 0.47).
struct TranslationTrial {
  const char* name;
  double at_most_deg;  // VQF's figure + 0.2 deg
};
class BroadTranslation : public ::testing::TestWithParam<TranslationTrial> {};

TEST_P(BroadTranslation, NavFrameLowPassKeepsTheTilt) {
  LOAD_OR_SKIP(rec, std::string("broad/") + GetParam().name + ".csv", kBroad);
  const ReplaySummary plain = broad_whole(rec, Tilt::kPlain);
  const ReplaySummary lowpass = broad_whole(rec, Tilt::kDefaults);
  EXPECT_LT(lowpass.broad_inclination_rmse_deg, GetParam().at_most_deg);
  EXPECT_LT(lowpass.broad_inclination_rmse_deg, plain.broad_inclination_rmse_deg);
}

// Carried through a room whose field is not uniform (a few uT over the path), the filter
// must not take the change of the field for a split of T and dT: while the split is
// unresolved a change of the sum goes to T as the calibrated prior says
// (filter.split_by_prior), and a split is learnt only from turns of 35 deg
// (observability.min_spread_deg). The bar: at most 2 x VQF + 1 deg in the same run
// (measured 1.83 / 0.97 / 2.98 against VQF's 1.75 / 0.65 / 2.22; the paper's half-and-half
// split with 20 deg gave 1.80 / 2.32 / 5.94).
TEST_P(BroadTranslation, HeadingWithinTwiceVqfPlusOneDeg) {
  LOAD_OR_SKIP(rec, std::string("broad/") + GetParam().name + ".csv", kBroad);
  const ReplaySummary s = broad_whole(rec, Tilt::kDefaults);
  const BaselineResult& v = baseline(s, "vqf");
  EXPECT_LT(s.broad_heading_rmse_deg, 2.0 * v.broad_heading_rmse_deg + 1.0);
}

INSTANTIATE_TEST_SUITE_P(Trials, BroadTranslation,
                         ::testing::Values(TranslationTrial{"10_undisturbed_slow_translation_A", 0.50},
                                           TranslationTrial{"14_undisturbed_slow_translation_with_breaks_B", 0.61},
                                           TranslationTrial{"15_undisturbed_fast_translation_A", 0.67}));

TEST(RealData, BroadFastTranslationLowPassHalvesThePlainError) {
  LOAD_OR_SKIP(rec, "broad/15_undisturbed_fast_translation_A.csv", kBroad);
  const ReplaySummary plain = broad_whole(rec, Tilt::kPlain);
  const ReplaySummary lowpass = broad_whole(rec, Tilt::kDefaults);
  const ReplaySummary adaptive = broad_whole(rec, Tilt::kAdaptive);
  EXPECT_GT(plain.broad_inclination_rmse_deg, 1.1);
  EXPECT_LT(lowpass.broad_inclination_rmse_deg, 0.5 * plain.broad_inclination_rmse_deg);
  // The adaptive R (off by default) helps here too, though not as much ...
  EXPECT_LT(adaptive.broad_inclination_rmse_deg, 0.7 * plain.broad_inclination_rmse_deg);
}

TEST(RealData, BroadFastRotationAdaptiveRLosesToTheLowPass) {
  // ... and in fast rotation it leans on a gyro whose errors at 800 deg/s outgrow the
  // centripetal accelerations it weighs down, which the low-pass averages out instead
  // (measured: plain 1.92, adaptive 5.2, the defaults 1.15, G's own tilt 1.51; VQF 1.21).
  LOAD_OR_SKIP(rec, "broad/28_disturbed_stationary_magnet_A.csv", kBroad);
  const ReplaySummary plain = broad_whole(rec, Tilt::kPlain);
  const ReplaySummary lowpass = broad_whole(rec, Tilt::kDefaults);
  const ReplaySummary adaptive = broad_whole(rec, Tilt::kAdaptive);
  EXPECT_LT(lowpass.broad_inclination_rmse_deg, 1.65);
  EXPECT_LT(lowpass.broad_inclination_rmse_deg, 0.85 * plain.broad_inclination_rmse_deg);
  EXPECT_GT(adaptive.broad_inclination_rmse_deg, plain.broad_inclination_rmse_deg);
}

// Rotation by hand: G, carried by the gyro over a long memory, drifts from the true vertical
// while the device turns (the gyro's errors the model does not know); the reported tilt,
// the accelerometer low-passed over 2.5 s in the gyro frame, is corrected within that time
// and the attitude tilted onto it without touching the heading. Measured on 01 / 04: G's tilt
// 0.82 / 1.01, reported 0.57 / 0.73, VQF 0.60 / 0.79; the heading 2.93 / 2.31 either way.
TEST(RealData, BroadRotationReportedTiltBeatsGsAndVqfsAndKeepsTheHeading) {
  for (const char* name : {"01_undisturbed_slow_rotation_A", "04_undisturbed_slow_rotation_with_breaks_A"}) {
    SCOPED_TRACE(name);
    LOAD_OR_SKIP(rec, std::string("broad/") + name + ".csv", kBroad);
    ReplaySettings s = broad_settings(-1e9, 1e9, 0.0);
    const ReplaySummary reported = replay(rec, s);
    s.gravity_filter.tilt_lowpass_s = 0.0;
    const ReplaySummary own = replay(rec, s);
    EXPECT_LT(reported.broad_inclination_rmse_deg, 0.8 * own.broad_inclination_rmse_deg);
    EXPECT_LT(reported.broad_inclination_rmse_deg, baseline(reported, "vqf").broad_inclination_rmse_deg);
    EXPECT_NEAR(reported.broad_heading_rmse_deg, own.broad_heading_rmse_deg, 0.01);
  }
}

// Trials with breaks (rests between motion segments): the bias is re-measured at each rest,
// and this calibrated gyro's bias barely moves over a trial (a few thousandths of a deg/s),
// so the tilt and heading stay as they are.
class BroadBreaks : public ::testing::TestWithParam<const char*> {};

TEST_P(BroadBreaks, TrackRestUpdatesAtTheBreaksAndChangesLittle) {
  LOAD_OR_SKIP(rec, std::string("broad/") + GetParam() + ".csv", kBroad);
  const ReplaySummary fixed = broad_whole(rec, Tilt::kDefaults, false);
  const ReplaySummary tracked = broad_whole(rec, Tilt::kDefaults, true);
  ASSERT_TRUE(tracked.gyro_bias.found);
  EXPECT_GE(tracked.gyro_bias.rest_updates, 5);
  EXPECT_GT(tracked.gyro_bias.last_rest_to_s, tracked.t_to_s - 10.0);  // the rest at the end
  EXPECT_LT(deg((tracked.gyro_bias.bias_end_rad_s - tracked.gyro_bias.bias_rad_s).norm()), 0.03);
  EXPECT_LT(deg(tracked.gyro_bias.bias_sigma_end_rad_s), 0.01);
  EXPECT_LT(std::abs(tracked.broad_inclination_rmse_deg - fixed.broad_inclination_rmse_deg), 0.1);
  EXPECT_LT(std::abs(tracked.broad_heading_rmse_deg - fixed.broad_heading_rmse_deg), 0.2);
}

INSTANTIATE_TEST_SUITE_P(Trials, BroadBreaks,
                         ::testing::Values("04_undisturbed_slow_rotation_with_breaks_A",
                                           "14_undisturbed_slow_translation_with_breaks_B"));

// The sunsided gyro's bias (about 4.5 deg/s on x) comes from the unmoved recording; moved
// recordings have no rest period of their own, so it is applied to them as a value (as a
// user gives it on the command line), over the replay's defaults for the format.
ReplaySettings sunsided_settings(const Vec3& bias_rad_s) {
  ReplaySettings s = replay_defaults(io::find_device_profile("mpu6050-hmc5883l"));
  s.gyro_bias.mode = GyroBiasMode::kValue;
  s.gyro_bias.value_deg_s = bias_rad_s * kDegPerRad;
  return s;
}

const std::string kUnmoved = "sunsided/unmoved-with-x-pointing-forward";

Vec3 sunsided_bias_or_fail() {
  const Recording rec = io::load_recording(data_dir() + "/" + kUnmoved, io::RecordingFormat::kSunsided);
  ReplaySettings s = replay_defaults(io::find_device_profile("mpu6050-hmc5883l"));
  Replay r(rec, s);
  EXPECT_TRUE(r.gyro_bias().found) << r.gyro_bias().note;
  return r.gyro_bias().bias_rad_s;
}

TEST(RealData, SunsidedUnmovedIsUnobservable) {
  LOAD_OR_SKIP(rec, "sunsided/unmoved-with-x-pointing-forward", kSunsided);
  const ReplaySummary s = replay(rec, replay_defaults(io::find_device_profile("mpu6050-hmc5883l")));
  ASSERT_TRUE(s.gyro_bias.found) << s.gyro_bias.note;
  EXPECT_NEAR(deg(s.gyro_bias.bias_rad_s.x()), -4.5, 0.3);  // body x: the sensor's x, sign kept
  EXPECT_EQ(s.dominant_case, ObservabilityCase::kNoRotation);
  EXPECT_EQ(s.observability_rank_max, 3);
  EXPECT_FALSE(baseline(s, "sphere_fit").available);  // a noise blob is no sphere
  EXPECT_GT(s.hard_iron_3sigma_uT.minCoeff(), 5.0);    // and the filter says it is blind
}

TEST(RealData, SunsidedFullSphereFindsTheHardIron) {
  LOAD_OR_SKIP(rec, "sunsided/full-sphere", kSunsided);
  if (!fs::exists(data_dir() + "/" + kUnmoved)) GTEST_SKIP() << "the gyro bias comes from " << kUnmoved << ", absent";
  const ReplaySummary s = replay(rec, sunsided_settings(sunsided_bias_or_fail()));
  // Over the run every axis has turned, though most windows of a hand-held sphere turn
  // about one axis at a time. The hard iron is near the sphere fit's centre: within 6 uT,
  // because this magnetometer's soft iron (7 to 12 % on the diagonal, by the ellipsoid fit)
  // is outside the filter's model of a rigidly turning field and biases both by a few uT,
  // as it does in the simulator (12 % soft iron: about 1 uT), and the filter learns the
  // split only where a turn pins it despite the 5 % its profile states (eps B / s_i). The
  // filter's own 3-sigma there is smaller: a known limit (docs/measured-figures.md, "Consistency").
  EXPECT_EQ(s.observability_rank_max, 6);
  const BaselineResult& sphere = baseline(s, "sphere_fit");
  ASSERT_TRUE(sphere.available) << sphere.note;
  EXPECT_GT(sphere.offset_uT.norm(), 5.0);  // about 0.11 gauss of hard iron
  EXPECT_LT((s.hard_iron_est_uT - sphere.offset_uT).norm(), 6.0);
  EXPECT_GT(s.nis_mean, 0.3);
  EXPECT_LT(s.nis_mean, 6.0);
}

TEST(RealData, SunsidedTurnAboutTheVerticalIsSingleAxisAndSaysSo) {
  LOAD_OR_SKIP(rec, "sunsided/rotate-ccw-around-z-pointing-up", kSunsided);
  if (!fs::exists(data_dir() + "/" + kUnmoved)) GTEST_SKIP() << "the gyro bias comes from " << kUnmoved << ", absent";
  if (!fs::exists(data_dir() + "/sunsided/full-sphere")) GTEST_SKIP() << "the reference hard iron comes from full-sphere, absent";
  const Vec3 bias = sunsided_bias_or_fail();
  ReplaySettings s = sunsided_settings(bias);
  const ReplaySummary plain = replay(rec, s);
  // Two hand-held turns about the vertical wobble by a few degrees; for this uncalibrated
  // gyro that is within what its errors fake, so the recording reads single-axis ...
  EXPECT_EQ(plain.dominant_case, ObservabilityCase::kSingleAxis);
  EXPECT_GT(plain.case_share[1], 0.7);
  // ... and the hard iron along the turn's axis (z, the sensor's up) is no better known
  // than the filter says: its error against the full-sphere estimate is within 3 sigma.
  const ReplaySummary sphere = replay(io::load_recording(data_dir() + "/sunsided/full-sphere", io::RecordingFormat::kSunsided), s);
  const double error_z = std::abs(plain.hard_iron_est_uT.z() - sphere.hard_iron_est_uT.z());
  EXPECT_LE(error_z, plain.hard_iron_3sigma_uT.z() + 2.0) << "error " << error_z << " uT";
  // The axes that did turn are known: x and y to the same 3-sigma + 2 uT.
  for (int k = 0; k < 2; ++k)
    EXPECT_LE(std::abs(plain.hard_iron_est_uT[k] - sphere.hard_iron_est_uT[k]), plain.hard_iron_3sigma_uT[k] + 2.0) << k;
  // With |T| = B (B and dip as the full-sphere recording estimates them) the windows that
  // were single-axis become observable.
  s.filter.field_aid.enabled = true;
  s.earth_field.magnitude_uT = 55.0;
  s.earth_field.inclination_deg = 66.0;
  const ReplaySummary aided = replay(rec, s);
  EXPECT_EQ(aided.dominant_case, ObservabilityCase::kSingleAxis);  // the motion has not changed
  EXPECT_EQ(aided.dominant_case_aided, ObservabilityCase::kChangingAxis);
}

TEST(RealData, XioRecordingReplays) {
  LOAD_OR_SKIP(rec, "xio_fusion/sensor_data.csv", kXio);
  EXPECT_GT(rec.mag_repeats_dropped, rec.mag.size());  // 20 Hz magnetometer in 100 Hz rows
  const ReplaySummary s = replay(rec, replay_defaults(io::find_device_profile("ngimu")));
  EXPECT_EQ(s.imu_samples, rec.imu.size());
  EXPECT_TRUE(s.gyro_bias.found);
  EXPECT_NE(s.dominant_case, ObservabilityCase::kChangingAxis);  // motion mostly about the vertical
  EXPECT_TRUE(s.hard_iron_est_uT.allFinite());
}

// A lesson step that compares a replay with the same replay with one addition off
// (check.compare on a replay): the value is the ratio of the two runs' BROAD figures, each
// run as the CLI would; beyond-the-paper's step on the lag is that comparison on trial 30, and
// every step of that lesson holds.
TEST(RealData, ReplayCheckComparesWithTheAdditionSwitchedOff) {
  LOAD_OR_SKIP(rec, "broad/30_disturbed_stationary_magnet_C.csv", kBroad);
  ReplaySettings s = broad_settings(-1e9, 1e9, 0.0);
  LessonCheck check;
  check.kind = CheckKind::kReplay;
  check.stat = "broad_heading_rmse_deg";
  check.compare_set = {"magnetometer_delay.estimate=false"};
  check.max = 0.4;
  const ReplaySummary with = replay(rec, s);
  ReplaySettings off = s;
  off.magnetometer_delay.estimate = false;
  const ReplaySummary without = replay(rec, off);
  std::string note;
  const double v = io::replay_check_value(check, with, rec, s, note);
  EXPECT_NEAR(v, with.broad_heading_rmse_deg / without.broad_heading_rmse_deg, 1e-12);
  EXPECT_LT(v, 0.4) << "the lag is the largest single gain on this trial";
  check.compare_as = "difference";
  EXPECT_NEAR(io::replay_check_value(check, with, rec, s, note), with.broad_heading_rmse_deg - without.broad_heading_rmse_deg,
              1e-12);
  check.compare_set = {"magnetometer_delay.bogus=1"};
  EXPECT_THROW(io::replay_check_value(check, with, rec, s, note), io::SettingsError);

  io::LessonContext ctx;
  ctx.data_dir = data_dir();
  const std::vector<Lesson> lessons = io::builtin_lessons();
  const auto it = std::find_if(lessons.begin(), lessons.end(), [](const Lesson& l) { return l.name == "beyond-the-paper"; });
  ASSERT_NE(it, lessons.end());
  // The lesson's step on the lag is this comparison, on BROAD's device profile.
  const auto lag = std::find_if(it->steps.begin(), it->steps.end(), [](const LessonStep& st) {
    return st.setup.replay && st.setup.replay->file == "broad/30_disturbed_stationary_magnet_C.csv" &&
           st.check.compare_set == std::vector<std::string>{"magnetometer_delay.estimate=false"};
  });
  ASSERT_NE(lag, it->steps.end()) << "beyond-the-paper has no step on the lag of trial 30";
  EXPECT_EQ(lag->setup.replay->device, "myon-aktos-t");
  const CheckResult lag_check = io::check_step(*it, static_cast<std::size_t>(lag - it->steps.begin()), ctx,
                                               "lessons/beyond-the-paper.json");
  EXPECT_NEAR(lag_check.value, with.broad_heading_rmse_deg / without.broad_heading_rmse_deg, 1e-12);
  for (std::size_t i = 0; i < it->steps.size(); ++i) {
    const CheckResult r = io::check_step(*it, i, ctx, "lessons/beyond-the-paper.json");
    if (r.skipped) continue;
    EXPECT_TRUE(r.passed) << "step " << i + 1 << ": " << r.value << " " << r.unit << " " << r.note;
  }
}

}  // namespace
}  // namespace magcone
