// The method on real recordings nobody here made (../shared/data, or $MAGCONE_DATA), with
// the targets of the recordings issue. Each test skips, saying why, when its files are
// absent; the data are read in place, never copied into the project.
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "magcone/io/recording_io.hpp"
#include "magcone/replay.hpp"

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
// north, so the declination is 0.
ReplaySettings broad_settings(double t_from_s, double t_to_s, double settle_s) {
  ReplaySettings s;
  s.t_from_s = t_from_s;
  s.t_to_s = t_to_s;
  s.settle_s = settle_s;
  s.earth_field.magnitude_uT = 44.0;
  s.earth_field.inclination_deg = 69.0;
  s.earth_field.declination_deg = 0.0;
  return s;
}

const BaselineResult& baseline(const ReplaySummary& s, const std::string& name) {
  for (const auto& b : s.baselines)
    if (b.name == name) return b;
  throw std::runtime_error("no baseline " + name);
}

ReplaySummary replay(const Recording& rec, const ReplaySettings& s) {
  Replay r(rec, s);
  r.run();
  return r.summary();
}

TEST(RealData, BroadAttachedMagnetIsRemovedInFlight) {
  LOAD_OR_SKIP(rec, "broad/33_disturbed_attached_magnet_2cm.csv", kBroad);
  // The magnet is on the board from about 40 s to 98 s: a constant hard iron in 45..95 s.
  const ReplaySummary s = replay(rec, broad_settings(45.0, 95.0, 20.0));
  ASSERT_TRUE(s.has_truth);
  EXPECT_LE(s.heading_rmse_deg, 5.0);
  EXPECT_LE(s.heading_rmse_filter_deg, 5.0);
  EXPECT_GT(s.heading_rmse_raw_deg, 20.0);  // tens of degrees off without compensation
  const BaselineResult& sphere = baseline(s, "sphere_fit");
  ASSERT_TRUE(sphere.available) << sphere.note;
  EXPECT_LT((s.hard_iron_est_uT - sphere.offset_uT).norm(), 2.0);
  EXPECT_GT(s.hard_iron_est_uT.norm(), 20.0);  // the magnet is really there (about 27 uT)
  EXPECT_EQ(s.dominant_case, ObservabilityCase::kChangingAxis);
}

class BroadUndisturbed : public ::testing::TestWithParam<const char*> {};

TEST_P(BroadUndisturbed, NoWorseThanTheCalibratedMagnetometer) {
  LOAD_OR_SKIP(rec, std::string("broad/") + GetParam() + ".csv", kBroad);
  const ReplaySummary s = replay(rec, broad_settings(-1e9, 1e9, 20.0));
  ASSERT_TRUE(s.has_truth);
  // Calibrated magnetometer, no magnet: the filter must not make the heading worse (by
  // more than 1 deg) and must find (almost) no hard iron. The rest at the start is
  // unobservable: there the fused heading is the uncompensated one.
  EXPECT_LE(s.heading_rmse_deg, s.heading_rmse_raw_deg + 1.0);
  EXPECT_LT(s.hard_iron_est_uT.norm(), 2.0);
  EXPECT_LT(s.filter_heading_share, 1.0);
  EXPECT_GT(s.filter_heading_share, 0.5);
  EXPECT_TRUE(s.gyro_bias.found) << s.gyro_bias.note;
}

INSTANTIATE_TEST_SUITE_P(Trials, BroadUndisturbed,
                         ::testing::Values("01_undisturbed_slow_rotation_A", "07_undisturbed_fast_rotation_B"));

// The sunsided gyro's bias (about 4.5 deg/s on x) comes from the unmoved recording; moved
// recordings have no rest period of their own, so it is applied to them as a value, and
// the observability floor is told it may be 0.5 deg/s off.
ReplaySettings sunsided_settings(const Vec3& bias_rad_s) {
  ReplaySettings s;
  s.gyro_bias.mode = GyroBiasMode::kValue;
  s.gyro_bias.value_deg_s = bias_rad_s * kDegPerRad;
  s.observability.residual_bias_deg_s = 0.5;
  return s;
}

const std::string kUnmoved = "sunsided/unmoved-with-x-pointing-forward";

Vec3 sunsided_bias_or_fail() {
  const Recording rec = io::load_recording(data_dir() + "/" + kUnmoved, io::RecordingFormat::kSunsided);
  ReplaySettings s;
  Replay r(rec, s);
  EXPECT_TRUE(r.gyro_bias().found) << r.gyro_bias().note;
  return r.gyro_bias().bias_rad_s;
}

TEST(RealData, SunsidedUnmovedIsUnobservable) {
  LOAD_OR_SKIP(rec, "sunsided/unmoved-with-x-pointing-forward", kSunsided);
  const ReplaySummary s = replay(rec, ReplaySettings{});
  ASSERT_TRUE(s.gyro_bias.found) << s.gyro_bias.note;
  EXPECT_NEAR(deg(s.gyro_bias.bias_rad_s.x()), -4.5, 0.3);  // body x: the sensor's x, sign kept
  EXPECT_EQ(s.dominant_case, ObservabilityCase::kNoRotation);
  EXPECT_EQ(s.observability_rank_max, 3);
  EXPECT_FALSE(baseline(s, "sphere_fit").available);  // a noise blob is no sphere
  EXPECT_GT(s.hard_iron_3sigma_uT.minCoeff(), 5.0);    // and the filter says it is blind
}

TEST(RealData, SunsidedTurnAboutTheVerticalIsSingleAxis) {
  LOAD_OR_SKIP(rec, "sunsided/rotate-ccw-around-z-pointing-up", kSunsided);
  if (!fs::exists(data_dir() + "/" + kUnmoved)) GTEST_SKIP() << "the gyro bias comes from " << kUnmoved << ", absent";
  const Vec3 bias = sunsided_bias_or_fail();
  ReplaySettings s = sunsided_settings(bias);
  const ReplaySummary plain = replay(rec, s);
  EXPECT_EQ(plain.dominant_case, ObservabilityCase::kSingleAxis);
  EXPECT_GT(plain.case_share[1], 0.7);
  // With |T| = B (B and dip as the full-sphere recording estimates them) the windows that
  // were single-axis become observable.
  s.filter.field_aid.enabled = true;
  s.earth_field.magnitude_uT = 55.0;
  s.earth_field.inclination_deg = 66.0;
  const ReplaySummary aided = replay(rec, s);
  EXPECT_EQ(aided.dominant_case, ObservabilityCase::kSingleAxis);  // the motion has not changed
  EXPECT_EQ(aided.dominant_case_aided, ObservabilityCase::kChangingAxis);
}

TEST(RealData, SunsidedFullSphereFindsTheHardIron) {
  LOAD_OR_SKIP(rec, "sunsided/full-sphere", kSunsided);
  if (!fs::exists(data_dir() + "/" + kUnmoved)) GTEST_SKIP() << "the gyro bias comes from " << kUnmoved << ", absent";
  const ReplaySummary s = replay(rec, sunsided_settings(sunsided_bias_or_fail()));
  EXPECT_EQ(s.dominant_case, ObservabilityCase::kChangingAxis);
  const BaselineResult& sphere = baseline(s, "sphere_fit");
  ASSERT_TRUE(sphere.available) << sphere.note;
  EXPECT_LT((s.hard_iron_est_uT - sphere.offset_uT).norm(), 0.1 * sphere.offset_uT.norm());
  EXPECT_GT(sphere.offset_uT.norm(), 5.0);  // about 0.11 gauss of hard iron
}

TEST(RealData, XioRecordingReplays) {
  LOAD_OR_SKIP(rec, "xio_fusion/sensor_data.csv", kXio);
  EXPECT_GT(rec.mag_repeats_dropped, rec.mag.size());  // 20 Hz magnetometer in 100 Hz rows
  const ReplaySummary s = replay(rec, ReplaySettings{});
  EXPECT_EQ(s.imu_samples, rec.imu.size());
  EXPECT_TRUE(s.gyro_bias.found);
  EXPECT_NE(s.dominant_case, ObservabilityCase::kChangingAxis);  // motion mostly about the vertical
  EXPECT_TRUE(s.hard_iron_est_uT.allFinite());
}

}  // namespace
}  // namespace magcone
