// Observability over the attitudes visited (observability.hpp): the paper's three cases, the
// unobservable direction [a; -a], the |T| = B aid, a threshold tied to the model's errors
// (gyro noise, residual bias, scale factor and misalignment over the turn, the
// magnetometer's model error), the verdict that accumulates and the window the filter
// learns from.
#include <Eigen/SVD>

#include "magcone/observability.hpp"
#include "test_support.hpp"

namespace magcone {
namespace {

// Feeds a monitor with gyro readings of a given motion and returns its evaluation.
constexpr double kMagNoise_uT = 0.3;

GyroErrorModel gyro_model(double noise_rad_s, double bias_deg_s = 0.1) {
  GyroErrorModel g;
  g.noise_deg_s = deg(noise_rad_s);
  g.bias_deg_s = bias_deg_s;
  return g;
}

// Gyro samples from from_s to seconds (100 Hz), a magnetometer instant at each.
ObservabilityResult observe(const MotionSettings& motion, double seconds, double noise_rad_s,
                            const Vec3& field_body_uT, double aid_weight, double from_s = 0.0,
                            const GyroErrorModel* model = nullptr, const ObservabilitySettings* given = nullptr) {
  const ObservabilitySettings settings = given ? *given : ObservabilitySettings{};
  const double dt = 0.01;
  ObservabilityMonitor monitor(settings, dt, 100.0, kMagNoise_uT, model ? *model : gyro_model(noise_rad_s), aid_weight);
  const MotionProfile profile(motion);
  Rng rng(3);
  const int first = static_cast<int>(std::lround(from_s / dt));
  Mat3 C_prev = profile.at(first * dt).C_nav_body;
  monitor.push_measurement();
  const int steps = static_cast<int>(std::lround(seconds / dt));
  for (int k = first + 1; k <= steps; ++k) {
    const Mat3 C = profile.at(k * dt).C_nav_body;
    const Vec3 w = mean_body_rate(C_prev, C, dt) + rng.normal3(noise_rad_s);
    monitor.push_gyro(w, dt);
    monitor.push_measurement();
    C_prev = C;
  }
  return monitor.evaluate(steps * dt, field_body_uT);
}

MotionSettings one_segment(SegmentType type, const Vec3& axis = Vec3::UnitX()) {
  MotionSettings m;
  m.initial_euler_deg = Vec3(30, 10, -5);
  m.segments[0].type = type;
  m.segments[0].axis_body = axis;
  m.segments[0].rate_deg_s = type == SegmentType::kTumble ? 40.0 : 30.0;  // as the presets
  m.segments[0].axis2_body = Vec3::UnitZ();
  m.segments[0].rate2_deg_s = 25.0;
  return m;
}

const Vec3 kField(20.0, -5.0, 45.0);

TEST(Observability, AtRestRankIsThreeWithThreeUnobservableDirections) {
  const auto r = observe(one_segment(SegmentType::kStatic), 5.0, rad(0.05), kField, 0.0);
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.rank, 3);
  EXPECT_EQ(r.observability_case, ObservabilityCase::kNoRotation);
  ASSERT_EQ(r.unobservable_directions.size(), 3u);
  // Each unobservable direction is [v; -v]/sqrt(2): T and dT move oppositely.
  for (const StateVec& d : r.unobservable_directions) {
    EXPECT_NEAR(d.norm(), 1.0, 1e-12);
    EXPECT_LT((d.head<3>() + d.tail<3>()).norm(), 1e-3);  // up to the gyro noise's turning
  }
  // The three "sum" singular values are sqrt(2); the others are ~0.
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.singular_values[i], std::sqrt(2.0), 1e-6);
  for (int i = 3; i < 6; ++i) EXPECT_LT(r.singular_values[i], 1e-3);
}

TEST(Observability, PlainNumericalRankIsFooledByGyroNoiseAtRest) {
  // The reason for a physical threshold: with gyro noise the stacked observability matrix
  // [H; H Phi_1; ...] has full numerical rank at rest although nothing turned.
  const double dt = 0.01, noise = rad(0.05);
  Rng rng(5);
  Eigen::MatrixXd O(600, 6);
  Mat3 Pi = Mat3::Identity();
  for (int k = 0; k < 200; ++k) {
    O.block<3, 3>(3 * k, 0) = Pi;
    O.block<3, 3>(3 * k, 3) = Mat3::Identity();
    Pi = rotation_from_rotvec(-rng.normal3(noise) * dt) * Pi;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(O);
  EXPECT_EQ(svd.rank(), 6);  // Eigen's default threshold: round-off level
  // ...while the monitor, with the same kind of data, says 3.
  EXPECT_EQ(observe(one_segment(SegmentType::kStatic), 2.0, noise, kField, 0.0).rank, 3);
}

TEST(Observability, SingleAxisSpinIsRankFiveWithDirectionAMinusA) {
  for (const Vec3& axis : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 0).normalized()}) {
    const auto r = observe(one_segment(SegmentType::kSpin, axis), 5.0, rad(0.05), kField, 0.0);
    EXPECT_EQ(r.rank, 5) << axis.transpose();
    EXPECT_EQ(r.observability_case, ObservabilityCase::kSingleAxis);
    ASSERT_EQ(r.unobservable_directions.size(), 1u);
    StateVec expected;
    expected << axis, -axis;
    expected /= std::sqrt(2.0);
    EXPECT_LT(test::distance_up_to_sign(r.unobservable_directions[0], expected), 1e-3) << axis.transpose();
  }
}

TEST(Observability, ChangingAxisIsRankSix) {
  const auto r = observe(one_segment(SegmentType::kTumble), 5.0, rad(0.05), kField, 0.0);
  EXPECT_EQ(r.rank, 6);
  EXPECT_EQ(r.observability_case, ObservabilityCase::kChangingAxis);
  EXPECT_TRUE(r.unobservable_directions.empty());
  for (double spread : r.spread_deg) EXPECT_GT(spread, r.threshold_deg);
}

TEST(Observability, FieldMagnitudeAidMakesSingleAxisObservable) {
  const auto plain = observe(one_segment(SegmentType::kSpin), 5.0, rad(0.05), kField, 0.0);
  const auto aided = observe(one_segment(SegmentType::kSpin), 5.0, rad(0.05), kField, 0.3 / 0.5);
  EXPECT_EQ(plain.rank_aided, 5);  // no aid weight: nothing gained
  EXPECT_EQ(aided.rank, 5);        // the motion is still single-axis...
  EXPECT_EQ(aided.rank_aided, 6);  // ...but |T| = B pins the missing direction
  EXPECT_TRUE(aided.unobservable_directions_aided.empty());
}

TEST(Observability, AidCannotHelpWhenTheFieldIsPerpendicularToTheSpinAxis) {
  // |T| does not change to first order with T_a when T_a = 0: d|T| = t . dT.
  const Vec3 field_perpendicular_to_x(0.0, 20.0, 45.0);
  const auto r = observe(one_segment(SegmentType::kSpin), 5.0, rad(0.05), field_perpendicular_to_x, 0.6);
  EXPECT_EQ(r.rank_aided, 5);
}

TEST(Observability, AidAtRestAddsOnlyTheFieldDirection) {
  const auto r = observe(one_segment(SegmentType::kStatic), 5.0, rad(0.05), kField, 0.6);
  EXPECT_EQ(r.rank, 3);
  EXPECT_EQ(r.rank_aided, 4);
}

TEST(Observability, SlowRotationIsBelowTheThreshold) {
  // 0.5 deg/s for a 2 s window turns the body by 1 deg: below the 2 deg threshold.
  MotionSettings slow = one_segment(SegmentType::kSpin);
  slow.segments[0].rate_deg_s = 0.5;
  EXPECT_EQ(observe(slow, 5.0, rad(0.05), kField, 0.0).rank, 3);
  slow.segments[0].rate_deg_s = 10.0;
  EXPECT_EQ(observe(slow, 5.0, rad(0.05), kField, 0.0).rank, 5);
}

TEST(Observability, ThresholdFollowsMagnetometerNoiseWindowAndGyroNoise) {
  ObservabilitySettings s;
  // Resolution term: sigma_M / (sqrt(W) resolution) = 0.3 / (sqrt(200) * 2).
  const ObservabilityMonitor quiet(s, 0.01, 100.0, 0.3, gyro_model(rad(0.05)), 0.0);
  EXPECT_NEAR(quiet.threshold_sv(200), 0.3 / (std::sqrt(200.0) * 2.0), 1e-12);
  // A noisier magnetometer needs more turning; more instants less.
  const ObservabilityMonitor noisy_mag(s, 0.01, 100.0, 3.0, gyro_model(rad(0.05)), 0.0);
  EXPECT_NEAR(noisy_mag.threshold_sv(200), 10.0 * quiet.threshold_sv(200), 1e-12);
  EXPECT_LT(quiet.threshold_sv(2000), quiet.threshold_sv(200));
  // The spread floor after 2 s at rest (201 instants at 100 Hz, counted since the start):
  // the instants' mean age is 1 s and 100 gyro steps lie between an instant and now on
  // average, so the floor is 3 * (sigma_w dt sqrt(100) + 0.1 deg/s * 1 s).
  ObservabilityMonitor noisy_gyro(s, 0.01, 100.0, 0.3, gyro_model(rad(30.0)), 0.0);
  noisy_gyro.push_measurement();
  for (int k = 0; k < 200; ++k) {
    noisy_gyro.push_gyro(Vec3::Zero(), 0.01);
    noisy_gyro.push_measurement();
  }
  EXPECT_NEAR(noisy_gyro.weight(), 201.0, 1e-9);
  const SpreadFloor parts = noisy_gyro.spread_floor();
  EXPECT_NEAR(parts.window_span_s, 1.0, 1e-9);
  EXPECT_NEAR(parts.noise_deg, 3.0 * 30.0 * 0.01 * std::sqrt(100.0), 1e-9);
  EXPECT_NEAR(parts.bias_deg, 3.0 * 0.1 * 1.0, 1e-9);
  EXPECT_EQ(parts.scale_misalignment_deg, 0.0);
  EXPECT_EQ(parts.magnetometer_deg, 0.0);
  EXPECT_NEAR(noisy_gyro.spread_floor_deg(), parts.noise_deg + parts.bias_deg, 1e-12);
  EXPECT_NEAR(noisy_gyro.threshold_sv(201), std::sqrt(1.0 - std::cos(rad(noisy_gyro.spread_floor_deg()))), 1e-12);
  // A calibrated gyro on an empty monitor: nothing to fake, the minimum spread stands.
  const ObservabilityMonitor calibrated(s, 0.01, 100.0, 0.3, gyro_model(0.0, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(calibrated.spread_floor_deg(), s.min_spread_deg);
  // The magnetometer's model error (a fraction eps of the field) fakes a turn of eps rad.
  ObservabilityMonitor soft(s, 0.01, 100.0, 0.3, gyro_model(0.0, 0.0), 0.0);
  soft.set_noise(0.3, gyro_model(0.0, 0.0), 0.0, 0.05, 50.0);
  EXPECT_NEAR(soft.spread_floor().magnetometer_deg, 3.0 * deg(0.05), 1e-12);
}

TEST(Observability, SpreadFloorGrowsWithTheTurnForScaleFactorAndMisalignment) {
  // Between an instant and now the body turned Theta: a gyro error model with scale factor
  // s and misalignment m fakes up to (s + sqrt(2) m) Theta; the floor is 3 times that,
  // averaged over the instants.
  ObservabilitySettings s;
  GyroErrorModel g = gyro_model(0.0, 0.0);
  g.scale_factor = 0.01;
  g.misalignment_rad = 0.005;
  ObservabilityMonitor m(s, 0.01, 100.0, 0.3, g, 0.0);
  m.push_measurement();
  for (int k = 0; k < 200; ++k) {
    m.push_gyro(Vec3(0.0, 0.0, rad(90.0)), 0.01);  // 180 deg in 2 s
    m.push_measurement();
  }
  const ObservabilityResult r = m.evaluate(2.0, kField);
  // 201 instants, 180 deg turned since the first, 0 since the last: 90 deg on average.
  EXPECT_NEAR(r.turned_deg, 90.0, 1e-9);
  EXPECT_NEAR(r.spread_floor_deg, 3.0 * (0.01 + std::sqrt(2.0) * 0.005) * 90.0, 1e-6);
  EXPECT_NEAR(m.spread_floor_deg(), r.spread_floor_deg, 1e-12);
  // What the floor is made of (the lab's observability panel shows it): here the turn alone.
  EXPECT_NEAR(r.floor.scale_misalignment_deg, r.spread_floor_deg, 1e-9);
  EXPECT_EQ(r.floor.noise_deg, 0.0);
  EXPECT_EQ(r.floor.bias_deg, 0.0);
  EXPECT_NEAR(r.floor.window_span_s, 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.floor.total_deg, r.spread_floor_deg);
}

TEST(Observability, HandHeldTurnWithWobbleIsSingleAxisForAConsumerGyro) {
  // Two turns about the body's down axis by hand: the axis wobbles by a few degrees at
  // about 1 Hz. With a calibrated gyro the wobble counts as a changing axis; a gyro whose
  // model states 1 % scale factor and misalignment could fake that much over the turn, so
  // the window stays single-axis, and its unobservable direction is the turn's axis.
  MotionSettings m;
  m.initial_euler_deg = Vec3(0, 0, 0);
  m.segments[0].type = SegmentType::kHarmonic;
  m.segments[0].yaw.rate_deg_s = 36.0;
  m.segments[0].pitch.amplitude_deg = 3.0;
  m.segments[0].pitch.frequency_hz = 0.9;
  m.segments[0].roll.amplitude_deg = 2.5;
  m.segments[0].roll.frequency_hz = 1.3;
  GyroErrorModel calibrated = gyro_model(rad(0.05), 0.005);
  const auto r_cal = observe(m, 10.0, rad(0.05), kField, 0.0, 0.0, &calibrated);
  EXPECT_EQ(r_cal.rank, 6);
  GyroErrorModel consumer = gyro_model(rad(0.05), 0.05);
  consumer.scale_factor = 0.01;
  consumer.misalignment_rad = 0.01;
  const auto r = observe(m, 10.0, rad(0.05), kField, 0.0, 0.0, &consumer);
  EXPECT_EQ(r.rank, 5);
  ASSERT_EQ(r.unobservable_directions.size(), 1u);
  // [a; -a] / sqrt(2) with a within a few degrees of the body's z axis.
  EXPECT_GT(std::abs(r.unobservable_directions[0][2]) * std::sqrt(2.0), std::cos(rad(6.0)));
  EXPECT_GT(std::abs(r.unobservable_directions[0][5]) * std::sqrt(2.0), std::cos(rad(6.0)));
}

TEST(Observability, ResolutionIsSigmaOverRootNTimesSingularValue) {
  const auto r = observe(one_segment(SegmentType::kTumble), 5.0, rad(0.05), kField, 0.0);
  ASSERT_EQ(r.window_samples, 501);  // every reading since the start counts
  for (int j = 0; j < 3; ++j)
    EXPECT_NEAR(r.resolution_uT[j], kMagNoise_uT / (std::sqrt(501.0) * r.singular_values[3 + j]), 1e-9);
  EXPECT_LT(r.resolution_uT[2], ObservabilitySettings{}.resolution_uT);
  // Singular values are reported in descending order.
  for (int i = 0; i + 1 < 6; ++i) EXPECT_GE(r.singular_values[i], r.singular_values[i + 1]);
}

TEST(Observability, SpreadMatchesTheRotationAngleForAFullTurn) {
  // Instants spread evenly over whole turns about x: the mean rotation in the y-z plane is
  // 0, so the spread of those directions is 90 deg, and along x it is 0.
  MotionSettings m = one_segment(SegmentType::kSpin);
  m.segments[0].rate_deg_s = 180.0;  // two full turns in 4 s
  const auto r = observe(m, 4.0, 0.0, kField, 0.0);
  EXPECT_NEAR(r.spread_deg[0], 90.0, 1.0);
  EXPECT_NEAR(r.spread_deg[1], 90.0, 1.0);
  EXPECT_NEAR(r.spread_deg[2], 0.0, 1e-3);
}

TEST(Observability, TheVerdictKeepsTheSpinWhileTheLearningWindowForgetsIt) {
  // A spin, then rest: the attitudes the spin visited still separate T and dT (the verdict
  // counts every attitude since the start), but the recent ones, what the filter learns
  // from (window_s, 5 s), are all one attitude again after 40 s of rest.
  MotionSettings m = one_segment(SegmentType::kSpin);
  m.segments[0].duration_s = 5.0;
  MotionSegment rest;
  rest.type = SegmentType::kStatic;
  m.segments.push_back(rest);
  const auto spinning = observe(m, 4.9, rad(0.05), kField, 0.0);
  EXPECT_EQ(spinning.rank, 5);
  EXPECT_EQ(spinning.recent_rank, 5);
  const auto rested = observe(m, 45.0, rad(0.05), kField, 0.0);
  EXPECT_EQ(rested.rank, 5);
  EXPECT_EQ(rested.recent_rank, 3);
  EXPECT_EQ(rested.unexcited_directions.size(), 3u);
}

TEST(Observability, LongRunsDoNotDrift) {
  // M is carried in the current body axes (M <- M A^T at every step): after 10^5 samples a
  // monitor that forgets (memory_s = window_s = 2 s) equals a fresh one fed only the last
  // 30 s, whose start is exp(-15) forgotten.
  const MotionSettings m = one_segment(SegmentType::kTumble);
  ObservabilitySettings s;
  s.memory_s = s.window_s = 2.0;
  const auto long_run = observe(m, 1000.0, 0.0, kField, 0.6, 0.0, nullptr, &s);
  const auto fresh = observe(m, 1000.0, 0.0, kField, 0.6, 970.0, nullptr, &s);
  EXPECT_EQ(long_run.rank, 6);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(long_run.singular_values[i], fresh.singular_values[i], 1e-6);
    EXPECT_NEAR(long_run.singular_values_aided[i], fresh.singular_values_aided[i], 1e-6);
  }
}

TEST(Observability, ASlowlyPrecessingSpinReadsChangingAxisOnceItsAxisHasMoved) {
  // A spin whose axis itself turns at 2 deg/s: within 2 s the attitudes barely differ from
  // a spin's (single axis); over 30 s the axis has moved 60 deg and every direction is
  // separated. A slower change of axis only means later, never no.
  MotionSettings m = one_segment(SegmentType::kTumble);
  m.segments[0].rate2_deg_s = 2.0;
  const auto early = observe(m, 2.0, rad(0.05), kField, 0.0);
  EXPECT_EQ(early.rank, 5);
  EXPECT_LT(early.spread_deg[2], early.threshold_deg);
  const auto later = observe(m, 30.0, rad(0.05), kField, 0.0);
  EXPECT_EQ(later.rank, 6);
  EXPECT_EQ(later.observability_case, ObservabilityCase::kChangingAxis);
}

// Every field of two results, bit for bit (an invalid result leaves the direction arrays
// unset).
void expect_same(const ObservabilityResult& a, const ObservabilityResult& b) {
  EXPECT_EQ(a.valid, b.valid);
  if (a.valid && b.valid) {
    EXPECT_EQ(a.weak_directions, b.weak_directions);
    EXPECT_EQ(a.recent_weak_directions, b.recent_weak_directions);
  }
  EXPECT_EQ(a.window_samples, b.window_samples);
  EXPECT_EQ(a.threshold_sv, b.threshold_sv);
  EXPECT_EQ(a.threshold_deg, b.threshold_deg);
  EXPECT_EQ(a.spread_floor_deg, b.spread_floor_deg);
  EXPECT_EQ(a.turned_deg, b.turned_deg);
  EXPECT_EQ(a.floor.total_deg, b.floor.total_deg);
  EXPECT_EQ(a.rank, b.rank);
  EXPECT_EQ(a.observability_case, b.observability_case);
  EXPECT_EQ(a.singular_values, b.singular_values);
  EXPECT_EQ(a.spread_deg, b.spread_deg);
  EXPECT_EQ(a.resolution_uT, b.resolution_uT);
  EXPECT_EQ(a.unobservable_directions, b.unobservable_directions);
  EXPECT_EQ(a.unexcited_directions, b.unexcited_directions);
  EXPECT_EQ(a.weak_sv, b.weak_sv);
  EXPECT_EQ(a.weight, b.weight);
  EXPECT_EQ(a.s_spread, b.s_spread);
  EXPECT_EQ(a.systematic_uT, b.systematic_uT);
  EXPECT_EQ(a.recent_weak_sv, b.recent_weak_sv);
  EXPECT_EQ(a.recent_s_spread, b.recent_s_spread);
  EXPECT_EQ(a.recent_rank, b.recent_rank);
  EXPECT_EQ(a.recent_turned, b.recent_turned);
  EXPECT_EQ(a.rank_aided, b.rank_aided);
  EXPECT_EQ(a.singular_values_aided, b.singular_values_aided);
  EXPECT_EQ(a.unobservable_directions_aided, b.unobservable_directions_aided);
  EXPECT_EQ(a.unexcited_directions_aided, b.unexcited_directions_aided);
}

TEST(Observability, AVerdictCompletedLaterIsTheOneOfItsEvaluation) {
  // evaluate(t, field, verdict) leaves the verdict for complete(): completed after more
  // steps and a change of the noise levels, it is what evaluate(t, field) gave at t.
  for (const double aid_weight : {0.0, 0.5}) {
    const ObservabilitySettings settings;
    ObservabilityMonitor monitor(settings, 0.01, 100.0, kMagNoise_uT, gyro_model(rad(0.05)), aid_weight, 0.02);
    const MotionProfile profile(one_segment(SegmentType::kTumble));
    Rng rng(5);
    Mat3 C_prev = profile.at(0.0).C_nav_body;
    monitor.push_measurement();
    auto step = [&](int k) {
      const Mat3 C = profile.at(k * 0.01).C_nav_body;
      monitor.push_gyro(mean_body_rate(C_prev, C, 0.01) + rng.normal3(rad(0.05)), 0.01);
      monitor.push_measurement();
      C_prev = C;
    };
    for (int k = 1; k <= 300; ++k) step(k);
    ObservabilityMonitor copy = monitor;
    const ObservabilityResult at_once = copy.evaluate(3.0, kField);
    PendingVerdict verdict;
    ObservabilityResult later = monitor.evaluate(3.0, kField, verdict);
    EXPECT_TRUE(verdict.pending);
    EXPECT_EQ(later.recent_weak_directions, at_once.recent_weak_directions);  // what a step needs: there now
    EXPECT_EQ(later.unexcited_directions, at_once.unexcited_directions);
    for (int k = 301; k <= 400; ++k) step(k);
    monitor.set_noise(2.0 * kMagNoise_uT, gyro_model(rad(0.2), 1.0), aid_weight, 0.1, 50.0);
    ObservabilityMonitor::complete(later, verdict);
    EXPECT_FALSE(verdict.pending);
    expect_same(later, at_once);
    EXPECT_EQ(later.rank, 6);
    ObservabilityMonitor::complete(later, verdict);  // once only
    expect_same(later, at_once);
  }
}

TEST(Observability, TheEstimatorsResultIsTheSameReadAtOnceOrLater) {
  // Estimator::observability() completes the verdict when read: a run that reads it at
  // every evaluation and one that reads it now and then see the same results and attitudes.
  Scenario s = test::load_preset("tumble");
  s.filter.field_variation_uT = 1.0;  // eps B > 0: the attitude's heading sigma reads the verdict
  Simulation every(s), seldom(s);
  int evaluations = 0;
  for (std::size_t k = 0; every.step() && seldom.step(); ++k) {
    if (every.estimator().observability_updated()) {
      ++evaluations;
      const ObservabilityResult first = every.observability();
      if (k % 7 == 0) expect_same(seldom.observability(), first);
    }
    if (k % 5 == 0) {
      EXPECT_EQ(seldom.estimator().attitude().heading_sigma_rad, every.estimator().attitude().heading_sigma_rad);
      EXPECT_EQ(seldom.estimator().attitude().euler.yaw_rad, every.estimator().attitude().euler.yaw_rad);
    }
  }
  EXPECT_GT(evaluations, 100);
  expect_same(seldom.observability(), every.observability());
}

TEST(Observability, CaseNamesAndDescriptions) {
  EXPECT_STREQ(case_name(case_from_rank(3)), "no_rotation");
  EXPECT_STREQ(case_name(case_from_rank(5)), "single_axis");
  EXPECT_STREQ(case_name(case_from_rank(6)), "changing_axis");
  EXPECT_NE(std::string(case_description(ObservabilityCase::kSingleAxis)).find("one axis"), std::string::npos);
}

}  // namespace
}  // namespace magcone
