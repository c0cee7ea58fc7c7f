// The VQF port (vqf.hpp) on the simulator (fixed seeds): at rest it finds the tilt and the
// heading at once, in the core's frames (FRD, NED, declination); it estimates a constant gyro
// bias at rest and, from the inclination correction, in motion; it rejects a short magnetic
// disturbance; as the replay's "vqf" baseline it keeps the heading error small in a tumble,
// is biased by hard iron (it has no hard-iron state) and gets the raw gyro whatever bias the
// replay removes for the other estimators; plus the settings' JSON round trip.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "magcone/io/json_settings.hpp"
#include "magcone/io/replay_io.hpp"
#include "magcone/metrics.hpp"
#include "magcone/replay.hpp"
#include "replay_support.hpp"
#include "magcone/simulation.hpp"
#include "magcone/vqf.hpp"
#include "test_support.hpp"

namespace magcone {
namespace {

constexpr double kDeclinationDeg = 8.0;

Scenario static_scenario(const Vec3& initial_euler_deg, double duration_s) {
  Scenario sc;
  sc.name = "vqf-static";
  sc.duration_s = duration_s;
  sc.seed = 31;
  sc.earth_field.declination_deg = kDeclinationDeg;
  sc.magnetometer.hard_iron_uT = Vec3::Zero();
  sc.magnetometer.rate_hz = 50.0;  // slower than the gyro: VQF's own magnetometer interval
  sc.motion.initial_euler_deg = initial_euler_deg;
  MotionSegment seg;
  seg.type = SegmentType::kStatic;
  seg.duration_s = duration_s;
  sc.motion.segments = {seg};
  return sc;
}

// The tumble preset (40 deg/s about body x carried round z at 25 deg/s), clean magnetometer.
Scenario tumble_scenario(double duration_s) {
  Scenario sc = test::load_preset("tumble");
  sc.duration_s = duration_s;
  sc.motion.segments.at(0).duration_s = duration_s;
  sc.magnetometer.hard_iron_uT = Vec3::Zero();
  return sc;
}

struct VqfRun {
  std::vector<double> t_s, heading_err_deg, tilt_err_deg;
  std::vector<bool> disturbed;
  Vec3 bias_est_rad_s = Vec3::Zero(), bias_true_rad_s = Vec3::Zero();
  double bias_sigma_rad_s = 0.0;
  bool rest_at_end = false;
  Mat3 C_final = Mat3::Identity(), C_true_final = Mat3::Identity();
  double max_abs_heading_deg(double from_s, double to_s) const {
    double m = 0.0;
    for (std::size_t i = 0; i < t_s.size(); ++i)
      if (t_s[i] >= from_s && t_s[i] <= to_s) m = std::max(m, std::abs(heading_err_deg[i]));
    return m;
  }
  double max_tilt_deg(double from_s, double to_s) const {
    double m = 0.0;
    for (std::size_t i = 0; i < t_s.size(); ++i)
      if (t_s[i] >= from_s && t_s[i] <= to_s) m = std::max(m, tilt_err_deg[i]);
    return m;
  }
};

// VQF on the scenario's sensors, in VQF's order per sample; `disturb` is added to the
// magnetometer reading while t is in [disturb_from_s, disturb_to_s).
VqfRun run_vqf(const Scenario& sc, const VqfSettings& settings = {}, const Vec3& disturb_uT = Vec3::Zero(),
               double disturb_from_s = 0.0, double disturb_to_s = 0.0) {
  Simulation sim(sc);
  Vqf vqf(settings, 1.0 / sc.gyro.rate_hz, 1.0 / sc.accelerometer.rate_hz, 1.0 / sc.magnetometer.rate_hz,
          rad(sc.earth_field.declination_deg));
  VqfRun r;
  while (sim.step()) {
    const Snapshot& s = sim.snapshot();
    vqf.update_gyro(s.sensors.gyro_body_rad_s);
    if (s.sensors.has_accel) vqf.update_accel(s.sensors.accel_body_m_s2);
    if (s.sensors.has_mag) {
      const bool on = s.t_s >= disturb_from_s && s.t_s < disturb_to_s;
      vqf.update_mag(s.sensors.mag_body_uT + (on ? disturb_uT : Vec3::Zero()));
    }
    const HeadingInclination e = split_error(vqf.C_nav_body(), s.C_nav_body_true);
    r.t_s.push_back(s.t_s);
    r.heading_err_deg.push_back(deg(e.heading_rad));
    r.tilt_err_deg.push_back(deg(e.inclination_rad));
    r.disturbed.push_back(vqf.mag_disturbance_detected());
    r.C_final = vqf.C_nav_body();
    r.C_true_final = s.C_nav_body_true;
  }
  r.bias_est_rad_s = vqf.gyro_bias_body_rad_s();
  r.bias_true_rad_s = rad(1.0) * sc.gyro.bias_deg_s;
  r.bias_sigma_rad_s = vqf.gyro_bias_sigma_rad_s();
  r.rest_at_end = vqf.rest_detected();
  return r;
}

// ---------------------------------------------------------------------------------------
TEST(Vqf, StaticConvergesToTheTiltAndTheTrueHeadingInTheCoresFrames) {
  // Level, and tilted far from level at a heading in another quadrant: the FRD/FLU and
  // NED/ENU mappings and the declination must all be right for both.
  for (const Vec3& euler : {Vec3(120.0, 0.0, 0.0), Vec3(-150.0, 20.0, -35.0)}) {
    const VqfRun r = run_vqf(static_scenario(euler, 20.0));
    // The first readings set tilt and heading at once (running mean, gain 1/n).
    EXPECT_LT(r.max_tilt_deg(0.5, 20.0), 0.1) << euler.transpose();
    EXPECT_LT(r.max_abs_heading_deg(1.0, 20.0), 1.0) << euler.transpose();
    EXPECT_LT(r.max_abs_heading_deg(10.0, 20.0), 0.5) << euler.transpose();
    const EulerZYX e = euler_from_C_nav_body(r.C_final);
    EXPECT_NEAR(wrap_pi(e.yaw_rad - rad(euler.x())), 0.0, rad(0.5)) << euler.transpose();
    EXPECT_NEAR(e.pitch_rad, rad(euler.y()), rad(0.1));
    EXPECT_NEAR(e.roll_rad, rad(euler.z()), rad(0.1));
  }
}

TEST(Vqf, RestEstimatesAConstantGyroBias) {
  Scenario sc = static_scenario(Vec3(40.0, 5.0, -10.0), 40.0);
  sc.gyro.bias_deg_s = Vec3(0.6, -0.4, 0.3);
  const VqfRun r = run_vqf(sc);
  EXPECT_TRUE(r.rest_at_end);
  // In the core's body axes (FRD), like the simulator's bias.
  EXPECT_LT((r.bias_est_rad_s - r.bias_true_rad_s).cwiseAbs().maxCoeff(), rad(0.01))
      << deg(1.0) * r.bias_est_rad_s.transpose();
  EXPECT_LT(r.bias_sigma_rad_s, rad(0.05));
  // With the bias removed the heading does not drift.
  EXPECT_LT(r.max_abs_heading_deg(20.0, 40.0), 0.5);
  // Without bias estimation the same gyro turns the 6D attitude; the heading correction
  // (tau_mag 9 s) holds a lag of about bias * tau behind.
  VqfSettings off;
  off.rest_bias_estimation = false;
  off.motion_bias_estimation = false;
  const VqfRun r_off = run_vqf(sc, off);
  EXPECT_EQ(r_off.bias_est_rad_s, Vec3::Zero());
  EXPECT_GT(r_off.max_abs_heading_deg(20.0, 40.0), 1.0);
}

TEST(Vqf, MotionEstimatesTheGyroBiasFromTheInclinationCorrection) {
  // A tumble is never rest: only the motion update sees the bias, through the tilt the
  // changing axis turns it into. That update is slow by design (its measurement weight is
  // set for a converged 0.1 deg/s, and a weak zero measurement pulls on the vertical part):
  // after two minutes most of the bias is found (here 0.18 of 0.95 deg/s is left).
  Scenario sc = tumble_scenario(120.0);
  sc.gyro.bias_deg_s = Vec3(0.5, -0.7, 0.4);
  const VqfRun r = run_vqf(sc);
  EXPECT_FALSE(r.rest_at_end);
  EXPECT_LT((r.bias_est_rad_s - r.bias_true_rad_s).norm(), 0.3 * r.bias_true_rad_s.norm())
      << deg(1.0) * r.bias_est_rad_s.transpose();
  EXPECT_GT(r.bias_est_rad_s.dot(r.bias_true_rad_s), 0.7 * r.bias_true_rad_s.squaredNorm());
  VqfSettings off;
  off.motion_bias_estimation = false;
  EXPECT_EQ(run_vqf(sc, off).bias_est_rad_s, Vec3::Zero());
}

TEST(Vqf, ShortMagneticDisturbanceIsRejected) {
  // 3 s of a 25 uT offset mid-tumble (about half the field): with rejection the heading
  // rides on the gyro; without, the correction follows the disturbed field.
  const Scenario sc = tumble_scenario(40.0);
  const Vec3 disturbance(25.0, 0.0, 0.0);
  const VqfRun on = run_vqf(sc, {}, disturbance, 25.0, 28.0);
  VqfSettings off_settings;
  off_settings.mag_disturbance_rejection = false;
  const VqfRun off = run_vqf(sc, off_settings, disturbance, 25.0, 28.0);
  std::size_t flagged = 0, during = 0;
  for (std::size_t i = 0; i < on.t_s.size(); ++i) {
    if (on.t_s[i] >= 25.2 && on.t_s[i] < 28.0) {
      ++during;
      flagged += on.disturbed[i] ? 1 : 0;
    }
    if (on.t_s[i] > 15.0 && on.t_s[i] < 25.0) {
      EXPECT_FALSE(on.disturbed[i]) << "t = " << on.t_s[i];
    }
  }
  EXPECT_EQ(flagged, during);
  EXPECT_LT(on.max_abs_heading_deg(25.0, 35.0), 1.0);
  EXPECT_GT(off.max_abs_heading_deg(25.0, 35.0), 3.0 * on.max_abs_heading_deg(25.0, 35.0));
}

TEST(Vqf, RejectsSampleIntervalsThatAreNotPositive) {
  EXPECT_THROW(Vqf(VqfSettings{}, 0.0, 0.01, 0.01), std::invalid_argument);
  EXPECT_THROW(Vqf(VqfSettings{}, 0.01, -0.01, 0.01), std::invalid_argument);
  EXPECT_THROW(Vqf(VqfSettings{}, 0.01, 0.01, std::nan("")), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// The replay's "vqf" baseline.

using test::baseline;
using test::record;
using test::replay;

TEST(VqfBaseline, TumbleKeepsTheHeadingErrorSmall) {
  const Scenario sc = tumble_scenario(30.0);
  ReplaySettings s;
  s.settle_s = 10.0;
  const ReplaySummary r = replay(record(sc), s);
  const BaselineResult& v = baseline(r, "vqf");
  EXPECT_TRUE(v.available);
  EXPECT_NE(v.note.find("raw gyro"), std::string::npos) << v.note;
  EXPECT_LT(v.heading_rmse_deg, 1.0);
  EXPECT_LT(v.inclination_rmse_deg, 0.5);
  // Its own tilt, not the gravity channel's shared one.
  EXPECT_NE(v.inclination_rmse_deg, r.inclination_rmse_deg);
  const io::Json j = io::replay_summary_to_json(r);
  EXPECT_TRUE(j["baselines"]["vqf"]["heading_rmse_deg"].is_number());
}

TEST(VqfBaseline, HardIronBiasesItsHeading) {
  Scenario sc = tumble_scenario(30.0);
  sc.magnetometer.hard_iron_uT = Vec3(15.0, -10.0, 25.0);
  ReplaySettings s;
  s.settle_s = 10.0;
  const ReplaySummary r = replay(record(sc), s);
  EXPECT_GT(baseline(r, "vqf").heading_rmse_deg, 5.0);
  EXPECT_LT(r.heading_rmse_filter_deg, 1.0);  // the filter learns dT
}

TEST(VqfBaseline, GetsTheRawGyroWhateverBiasTheReplayRemoves) {
  Scenario sc = tumble_scenario(30.0);
  sc.gyro.bias_deg_s = Vec3(0.3, -0.2, 0.25);
  const Recording rec = record(sc);
  ReplaySettings none;
  none.gyro_bias.mode = GyroBiasMode::kNone;
  ReplaySettings value = none;
  value.gyro_bias.mode = GyroBiasMode::kValue;
  value.gyro_bias.value_deg_s = sc.gyro.bias_deg_s;
  const ReplaySummary a = replay(rec, none), b = replay(rec, value);
  EXPECT_EQ(baseline(a, "vqf").heading_rmse_deg, baseline(b, "vqf").heading_rmse_deg);
  EXPECT_EQ(baseline(a, "vqf").inclination_rmse_deg, baseline(b, "vqf").inclination_rmse_deg);
  // The complementary filter does get the bias-removed gyro.
  EXPECT_NE(baseline(a, "complementary").heading_rmse_deg, baseline(b, "complementary").heading_rmse_deg);
}

// ---------------------------------------------------------------------------------------
TEST(VqfSettings, JsonRoundTripKeepsEveryFieldAndTheDefaultsAreVqfs) {
  VqfSettings s;
  s.tau_acc_s = 2.5;
  s.tau_mag_s = 12.0;
  s.motion_bias_estimation = false;
  s.mag_disturbance_rejection = false;
  s.bias_sigma_rest_deg_s = 0.05;
  s.mag_dip_th_deg = 7.5;
  s.mag_new_first_time_s = 3.0;
  s.mag_rejection_factor = 3.0;
  const io::Json j = io::to_json(s);
  EXPECT_EQ(j.size(), 25u);
  EXPECT_EQ(j.at("tau_mag_s").get<double>(), 12.0);
  EXPECT_EQ(j.at("motion_bias_estimation").get<bool>(), false);
  const auto back = io::from_json<VqfSettings>(io::Json::parse(j.dump()));
  EXPECT_EQ(io::to_json(back), j);
  EXPECT_EQ(back.tau_acc_s, 2.5);
  EXPECT_FALSE(back.motion_bias_estimation);
  EXPECT_TRUE(back.rest_bias_estimation);
  EXPECT_FALSE(back.mag_disturbance_rejection);
  EXPECT_EQ(back.mag_dip_th_deg, 7.5);
  EXPECT_EQ(back.mag_rejection_factor, 3.0);

  // Missing keys keep VQF's own defaults (VQFParams).
  const auto d = io::from_json<VqfSettings>(io::Json::object());
  EXPECT_EQ(d.tau_acc_s, 3.0);
  EXPECT_EQ(d.tau_mag_s, 9.0);
  EXPECT_TRUE(d.motion_bias_estimation && d.rest_bias_estimation && d.mag_disturbance_rejection);
  EXPECT_EQ(d.bias_sigma_init_deg_s, 0.5);
  EXPECT_EQ(d.bias_forgetting_time_s, 100.0);
  EXPECT_EQ(d.bias_clip_deg_s, 2.0);
  EXPECT_EQ(d.bias_sigma_motion_deg_s, 0.1);
  EXPECT_EQ(d.bias_vertical_forgetting_factor, 1e-4);
  EXPECT_EQ(d.bias_sigma_rest_deg_s, 0.03);
  EXPECT_EQ(d.rest_min_t_s, 1.5);
  EXPECT_EQ(d.rest_filter_tau_s, 0.5);
  EXPECT_EQ(d.rest_th_gyro_deg_s, 2.0);
  EXPECT_EQ(d.rest_th_accel_m_s2, 0.5);
  EXPECT_EQ(d.mag_current_tau_s, 0.05);
  EXPECT_EQ(d.mag_ref_tau_s, 20.0);
  EXPECT_EQ(d.mag_norm_th, 0.1);
  EXPECT_EQ(d.mag_dip_th_deg, 10.0);
  EXPECT_EQ(d.mag_new_time_s, 20.0);
  EXPECT_EQ(d.mag_new_first_time_s, 5.0);
  EXPECT_EQ(d.mag_new_min_gyro_deg_s, 20.0);
  EXPECT_EQ(d.mag_min_undisturbed_time_s, 0.5);
  EXPECT_EQ(d.mag_max_rejection_time_s, 60.0);
  EXPECT_EQ(d.mag_rejection_factor, 2.0);

  // Inside the replay settings, next to the complementary filter's.
  ReplaySettings rs;
  rs.vqf = s;
  const io::Json jr = io::to_json(rs);
  EXPECT_EQ(jr.at("vqf"), j);
  EXPECT_EQ(io::to_json(io::from_json<ReplaySettings>(io::Json::parse(jr.dump()))), jr);
  EXPECT_EQ(io::from_json<ReplaySettings>(io::Json::parse(R"({"vqf": {"tau_mag_s": 4}})")).vqf.tau_mag_s, 4.0);
}

TEST(VqfSettings, JsonRejectsBadValuesWithTheKey) {
  try {
    io::from_json<ReplaySettings>(io::Json::parse(R"({"vqf": {"tau_acc_s": 0}})"));
    FAIL() << "accepted tau_acc_s = 0";
  } catch (const io::SettingsError& e) {
    EXPECT_NE(std::string(e.what()).find("vqf.tau_acc_s"), std::string::npos) << e.what();
  }
  EXPECT_THROW(io::from_json<VqfSettings>(io::Json{{"tau_mag", 9.0}}), io::SettingsError);
  EXPECT_THROW(io::from_json<VqfSettings>(io::Json{{"rest_bias_estimation", "yes"}}), io::SettingsError);
}

}  // namespace
}  // namespace magcone
