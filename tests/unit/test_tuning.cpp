// Tuning: R by the three-sigma rule on static records, Q by the paper's Fig. 3 Monte Carlo.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "magcone/rng.hpp"
#include "magcone/tuning.hpp"

namespace magcone {
namespace {

TEST(Tuning, ThreeSigmaRuleExactOnConstructedRecord) {
  // x: mean 0, largest deviation 4; y: mean 0.5, largest deviation 2.5; z: constant.
  const std::vector<Vec3> record{{1.0, 0.0, 7.0}, {-1.0, 0.0, 7.0}, {1.0, 0.0, 7.0},
                                 {-1.0, 0.0, 7.0}, {4.0, 0.0, 7.0}, {-4.0, 3.0, 7.0}};
  const RTuneResult r = tune_r_three_sigma(record);
  EXPECT_EQ(r.samples, 6u);
  EXPECT_LT((r.mean_uT - Vec3(0.0, 0.5, 7.0)).norm(), 1e-15);
  EXPECT_LT((r.max_deviation_uT - Vec3(4.0, 2.5, 0.0)).norm(), 1e-15);
  EXPECT_LT((r.sigma_three_sigma_uT - Vec3(4.0 / 3.0, 2.5 / 3.0, 0.0)).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(r.r_uT, 4.0 / 3.0);  // the largest axis
  // Sample std (n - 1): x: 36 / 5; y: (5 * 0.25 + 6.25) / 5.
  EXPECT_NEAR(r.sample_std_uT.x(), std::sqrt(36.0 / 5.0), 1e-14);
  EXPECT_NEAR(r.sample_std_uT.y(), std::sqrt(7.5 / 5.0), 1e-14);
  EXPECT_EQ(r.sample_std_uT.z(), 0.0);

  // Per axis: the largest deviation on z alone decides r.
  const std::vector<Vec3> z_noisy{{0.0, 0.0, 0.0}, {0.0, 0.0, 9.0}};
  const RTuneResult rz = tune_r_three_sigma(z_noisy);
  EXPECT_DOUBLE_EQ(rz.r_uT, 1.5);  // deviation 4.5 from the mean 4.5
  EXPECT_EQ(rz.sigma_three_sigma_uT.x(), 0.0);
}

TEST(Tuning, ThreeSigmaRuleRejectsBadRecords) {
  EXPECT_THROW(tune_r_three_sigma({}), std::invalid_argument);
  EXPECT_THROW(tune_r_three_sigma({Vec3(1.0, 2.0, 3.0)}), std::invalid_argument);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(tune_r_three_sigma({Vec3(1.0, 2.0, 3.0), Vec3(1.0, nan, 3.0), Vec3(1.0, 2.0, 3.0)}), std::invalid_argument);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(tune_r_three_sigma({Vec3(1.0, 2.0, 3.0), Vec3(inf, 2.0, 3.0)}), std::invalid_argument);
  EXPECT_NO_THROW(tune_r_three_sigma({Vec3(1.0, 2.0, 3.0), Vec3(1.0, 2.0, 3.5)}));
}

TEST(Tuning, ThreeSigmaRuleOverEstimatesGaussianSigma) {
  // The largest of 6000 |N(0, 1)| draws is ~3.8 sigma, so max deviation / 3 reads ~1.27 s
  // per axis and r (the largest of three axes) ~1.3 s: the rule is conservative.
  const double s_uT = 0.3;
  Rng rng(801);
  std::vector<Vec3> record;
  for (int i = 0; i < 6000; ++i) record.push_back(Vec3(10.0, -20.0, 40.0) + rng.normal3(s_uT));
  const RTuneResult r = tune_r_three_sigma(record);
  EXPECT_GT(r.r_uT, 1.0 * s_uT);
  EXPECT_LT(r.r_uT, 1.5 * s_uT);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(r.sigma_three_sigma_uT[i], 1.0 * s_uT) << i;
    EXPECT_LT(r.sigma_three_sigma_uT[i], 1.5 * s_uT) << i;
    EXPECT_NEAR(r.sample_std_uT[i], s_uT, 0.03 * s_uT) << i;  // the plain std is right
  }
}

// Slow trajectories (0.01 Hz) so the one-step model error of the trajectory itself is
// negligible against the gyro noise.
QTuningSettings slow_tuning() {
  QTuningSettings s;
  s.trajectories = 40;
  s.duration_s = 20.0;
  s.max_frequency_hz = 0.01;
  s.seed = 11;
  return s;
}

GyroSettings noise_only_gyro(double noise_deg_s) {
  GyroSettings g;
  g.rate_hz = 100.0;
  g.noise_deg_s = noise_deg_s;
  g.bias_deg_s = Vec3::Zero();
  g.bias_walk_deg_s_sqrt_s = 0.0;
  g.scale_factor_error = Vec3::Zero();
  return g;
}

TEST(Tuning, MonteCarloIsReproducible) {
  const QTuningSettings s = slow_tuning();
  const EarthFieldSettings field;
  const QTuneResult a = tune_q_monte_carlo(s, noise_only_gyro(0.05), field, Propagation::kExact);
  const QTuneResult b = tune_q_monte_carlo(s, noise_only_gyro(0.05), field, Propagation::kExact);
  ASSERT_EQ(a.per_trajectory_uT2.size(), 40u);
  EXPECT_EQ(a.per_trajectory_uT2, b.per_trajectory_uT2);
  EXPECT_EQ(a.q_uT2, b.q_uT2);
  EXPECT_EQ(a.steps, 40u * 2000u);
  QTuningSettings other = s;
  other.seed = 12;
  EXPECT_NE(tune_q_monte_carlo(other, noise_only_gyro(0.05), field, Propagation::kExact).q_uT2, a.q_uT2);
  // Summary statistics are those of the per-trajectory values.
  double mean = 0.0;
  for (double d : a.per_trajectory_uT2) mean += d / a.per_trajectory_uT2.size();
  EXPECT_NEAR(a.q_uT2, mean, 1e-15 * mean);
  EXPECT_LE(a.min_uT2, a.q_uT2);
  EXPECT_GE(a.max_uT2, a.q_uT2);
  EXPECT_GT(a.spread_uT2, 0.0);
}

TEST(Tuning, NoiseOnlyQMatchesTheory) {
  // With gyro noise n (std sigma_w per axis) the predicted field is exp(-[(w + n) dt x]) T,
  // so to first order the error is e = -(n dt) x T. For isotropic n,
  //   E|n x T|^2 = E[|n|^2 |T|^2 - (n . T)^2] = 3 s^2 B^2 - s^2 B^2 = 2 s^2 B^2,
  // and per axis (the mean over the three axes) q = (2/3) (sigma_w dt)^2 B^2.
  const EarthFieldSettings field;  // B = 50 uT
  for (double noise_deg_s : {0.05, 0.5}) {
    const GyroSettings gyro = noise_only_gyro(noise_deg_s);
    const double dt_s = 1.0 / gyro.rate_hz;
    const double expected_uT2 = 2.0 / 3.0 * std::pow(rad(noise_deg_s) * dt_s * field.magnitude_uT, 2);
    const QTuneResult r = tune_q_monte_carlo(slow_tuning(), gyro, field, Propagation::kExact);
    EXPECT_NEAR(r.q_uT2 / expected_uT2, 1.0, 0.05) << noise_deg_s;
    // Zero-mean error: the mean is a small fraction of its std.
    EXPECT_LT(r.mean_error_uT.norm(), 0.05 * std::sqrt(r.q_uT2)) << noise_deg_s;
  }
}

TEST(Tuning, QGrowsWithGyroNoiseAndBias) {
  const EarthFieldSettings field;
  const QTuningSettings s = slow_tuning();
  const double q_low = tune_q_monte_carlo(s, noise_only_gyro(0.05), field, Propagation::kExact).q_uT2;
  const double q_high = tune_q_monte_carlo(s, noise_only_gyro(0.5), field, Propagation::kExact).q_uT2;
  EXPECT_NEAR(q_high / q_low, 100.0, 5.0);  // q goes as sigma_w^2
  GyroSettings biased = noise_only_gyro(0.05);
  biased.bias_deg_s = Vec3(0.5, -0.3, 0.2);
  const QTuneResult with_bias = tune_q_monte_carlo(s, biased, field, Propagation::kExact);
  EXPECT_GT(with_bias.q_uT2, 10.0 * q_low);
  // A bias is a systematic error: it leaves a mean in the prediction error.
  const QTuneResult without_bias = tune_q_monte_carlo(s, noise_only_gyro(0.05), field, Propagation::kExact);
  EXPECT_GT(with_bias.mean_error_uT.norm(), 10.0 * without_bias.mean_error_uT.norm());
  GyroSettings walking = noise_only_gyro(0.05);
  walking.bias_walk_deg_s_sqrt_s = 0.2;
  EXPECT_GT(tune_q_monte_carlo(s, walking, field, Propagation::kExact).q_uT2, 2.0 * q_low);
}

TEST(Tuning, MonteCarloRejectsBadSettings) {
  QTuningSettings s = slow_tuning();
  s.trajectories = 0;
  EXPECT_THROW(tune_q_monte_carlo(s, GyroSettings{}, EarthFieldSettings{}, Propagation::kExact), std::invalid_argument);
  QTuningSettings short_run = slow_tuning();
  short_run.duration_s = 0.001;  // below one 100 Hz step
  EXPECT_THROW(tune_q_monte_carlo(short_run, GyroSettings{}, EarthFieldSettings{}, Propagation::kExact), std::invalid_argument);
}

TEST(Tuning, FirstOrderAndExactDifferForFastTrajectories) {
  const EarthFieldSettings field;
  const GyroSettings gyro = noise_only_gyro(0.05);
  QTuningSettings fast = slow_tuning();
  fast.max_frequency_hz = 5.0;
  const double q_exact = tune_q_monte_carlo(fast, gyro, field, Propagation::kExact).q_uT2;
  const double q_first = tune_q_monte_carlo(fast, gyro, field, Propagation::kFirstOrder).q_uT2;
  // The first-order form drops [theta x]^2 / 2 per step, which matters at large rates.
  EXPECT_GT(q_first, 1.5 * q_exact);
  // At slow rates the two agree.
  const double slow_exact = tune_q_monte_carlo(slow_tuning(), gyro, field, Propagation::kExact).q_uT2;
  const double slow_first = tune_q_monte_carlo(slow_tuning(), gyro, field, Propagation::kFirstOrder).q_uT2;
  EXPECT_NEAR(slow_first / slow_exact, 1.0, 0.01);
}

// The Monte Carlo in slices (the lab's way) draws the same numbers in the same order: the
// result equals the one-call run bit for bit, whatever the slice size, also with a bias
// random walk and scale-factor errors (which consume the generator between trajectories).
TEST(Tuning, QTuneRunInSlicesEqualsTheOneCallMonteCarlo) {
  QTuningSettings s;
  s.trajectories = 7;
  s.duration_s = 3.0;
  s.seed = 21;
  GyroSettings g;
  g.rate_hz = 100.0;
  g.noise_deg_s = 0.1;
  g.bias_deg_s = Vec3(0.2, -0.1, 0.05);
  g.bias_walk_deg_s_sqrt_s = 0.01;
  g.scale_factor_error = Vec3(0.01, -0.005, 0.002);
  EarthFieldSettings f;
  const QTuneResult whole = tune_q_monte_carlo(s, g, f, Propagation::kFirstOrder);
  for (std::size_t slice : std::vector<std::size_t>{1, 7, 299, 300, 301, 5000}) {
    QTuneRun run(s, g, f, Propagation::kFirstOrder);
    EXPECT_THROW(run.result(), std::logic_error);
    std::size_t frames = 0;
    while (!run.done()) {
      const std::size_t before = run.steps_done();
      const std::size_t n = run.step(slice);
      EXPECT_EQ(n, std::min(slice, run.steps_total() - before));  // the budget, counted
      ++frames;
    }
    EXPECT_EQ(frames, (run.steps_total() + slice - 1) / slice) << slice;
    EXPECT_EQ(run.step(slice), 0u);
    const QTuneResult r = run.result();
    EXPECT_EQ(r.q_uT2, whole.q_uT2) << slice;
    EXPECT_EQ(r.spread_uT2, whole.spread_uT2) << slice;
    EXPECT_EQ(r.per_trajectory_uT2, whole.per_trajectory_uT2) << slice;
    EXPECT_EQ((r.mean_error_uT - whole.mean_error_uT).norm(), 0.0) << slice;
    EXPECT_EQ(r.steps, whole.steps);
  }
  // Partial results: over the trajectories finished so far.
  QTuneRun part(s, g, f, Propagation::kFirstOrder);
  part.step(2 * 300 + 10);
  EXPECT_EQ(part.trajectories_done(), 2);
  const QTuneResult two = part.result();
  ASSERT_EQ(two.per_trajectory_uT2.size(), 2u);
  EXPECT_EQ(two.per_trajectory_uT2[1], whole.per_trajectory_uT2[1]);
  EXPECT_EQ(two.steps, 600u);
}

TEST(Tuning, QTuneRunRecordsAStridedSampleOfTheErrors) {
  QTuningSettings s;
  s.trajectories = 4;
  s.duration_s = 2.5;  // 250 steps each, 1000 in all
  GyroSettings g;
  EarthFieldSettings f;
  QTuneRun run(s, g, f, Propagation::kExact, 300);  // stride ceil(1000 / 300) = 4
  run.step(run.steps_total());
  const auto& e = run.recorded_errors();
  EXPECT_EQ(e.size(), 250u);
  // Their mean square is the q they sample.
  double sum_sq = 0.0;
  for (const Vec3& v : e) sum_sq += v.squaredNorm() / 3.0;
  EXPECT_NEAR(sum_sq / e.size(), run.result().q_uT2, 0.25 * run.result().q_uT2);
  QTuneRun none(s, g, f, Propagation::kExact);
  none.step(none.steps_total());
  EXPECT_TRUE(none.recorded_errors().empty());
}

}  // namespace
}  // namespace magcone

