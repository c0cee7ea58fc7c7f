// Tuning helpers, as the paper sets R and Q.
// R (three-sigma rule): from a static record m_k, per axis
//   sigma = max_k |m_k - mean(m)| / 3,   r_uT = the largest of the three (R = r^2 E).
// Q (paper's Fig. 3): for each of n random trajectories of harmonic Euler angles
//   angle(t) = angle0 + A sin(2 pi f t + phase),  A ~ U(0, A_max), f ~ U(0, f_max), phase ~ U(0, 2 pi),
// the ideal gyro w_i is the mean body rate over [t_i, t_i+1] (log(C_i^T C_i+1) / dt: a gyro
// integrates over its sample interval, as the simulator's does), the gyro's errors are added
//   w~_i = (E + diag(s) + M) w_i + b_i + n_i,
// T is predicted one step, T^_{i+1} = A(w~_i, dt) T_i with T_i = C_i^T T_nav the truth, and
// e_i = T^_{i+1} - T_{i+1}. Per trajectory D = mean over steps and axes of e^2 (the zero-mean
// error power Q stands for); q_uT2 = the mean of D over trajectories, spread = their std.
// What it measures: for white gyro noise sigma_w, e = [T x] n dt has mean square
// (2/3) |T|^2 sigma_w^2 dt^2 per axis, the isotropic average of the gyro_errors model's Q
// (process_noise.hpp), which keeps its direction (perpendicular to T) and follows |T| and
// the turn. Constant errors (bias, scale factor) enter D as if they were white, which a
// filter using q = D takes for fresh noise every step.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "magcone/conventions.hpp"
#include "magcone/rng.hpp"
#include "magcone/settings.hpp"

namespace magcone {

struct RTuneResult {
  std::size_t samples = 0;
  Vec3 mean_uT = Vec3::Zero();
  Vec3 max_deviation_uT = Vec3::Zero();
  Vec3 sigma_three_sigma_uT = Vec3::Zero();  // max deviation / 3
  Vec3 sample_std_uT = Vec3::Zero();         // for comparison
  double r_uT = 0.0;                         // largest three-sigma sigma
};

// Throws std::invalid_argument with fewer than 2 samples or non-finite values.
RTuneResult tune_r_three_sigma(const std::vector<Vec3>& static_mag_uT);

// The same rule on a stream, in constant memory: max |m_k - mean| per axis is
// max(max_k m - mean, mean - min_k m), so running sums, minima and maxima suffice (the
// sample standard deviation by Welford's update). For records too long to keep.
class RTuneAccumulator {
 public:
  // Throws std::invalid_argument for a non-finite sample (naming its index).
  void add(const Vec3& mag_uT);
  std::size_t samples() const { return n_; }
  // Throws std::invalid_argument with fewer than 2 samples.
  RTuneResult result() const;

 private:
  std::size_t n_ = 0;
  Vec3 sum_ = Vec3::Zero(), min_ = Vec3::Zero(), max_ = Vec3::Zero();
  Vec3 welford_mean_ = Vec3::Zero(), welford_m2_ = Vec3::Zero();
};

struct QTuneResult {
  double q_uT2 = 0.0;          // mean over trajectories of D
  double spread_uT2 = 0.0;     // standard deviation of D over trajectories
  double min_uT2 = 0.0, max_uT2 = 0.0;
  Vec3 mean_error_uT = Vec3::Zero();
  std::vector<double> per_trajectory_uT2;
  std::size_t steps = 0;
};

class QTuneRun {
 public:
  // Throws std::invalid_argument for a run shorter than one gyro step or no trajectories.
  // max_recorded_errors > 0 keeps that many one-step errors e_i at most, every stride-th of
  // the run (stride = ceil(total steps / max)), for a histogram in bounded memory.
  QTuneRun(const QTuningSettings& settings, const GyroSettings& gyro, const EarthFieldSettings& field,
           Propagation propagation, std::size_t max_recorded_errors = 0);
  // Runs at most max_steps gyro steps (across trajectories); returns the steps taken.
  std::size_t step(std::size_t max_steps);
  bool done() const { return trajectory_ >= settings_.trajectories; }
  std::size_t steps_done() const { return steps_done_; }
  std::size_t steps_total() const { return static_cast<std::size_t>(steps_) * settings_.trajectories; }
  int trajectories_done() const { return trajectory_; }
  // Over the trajectories finished so far; throws std::logic_error before the first one.
  QTuneResult result() const;
  const std::vector<Vec3>& recorded_errors() const { return recorded_; }

 private:
  struct Law {
    double a0, amp, w, ph;
  };
  void begin_trajectory();
  Mat3 attitude_at(double t) const;

  QTuningSettings settings_;
  GyroSettings gyro_;
  Propagation propagation_;
  double dt_ = 0.0;
  int steps_ = 0;
  Vec3 T_nav_ = Vec3::Zero();
  Rng rng_;
  std::size_t stride_ = 0;
  std::vector<Vec3> recorded_;
  // The trajectory under way: its laws, gyro bias, attitude and truth at step i_.
  int trajectory_ = 0, i_ = 0;
  Law law_[3]{};
  Vec3 bias_ = Vec3::Zero(), T_ = Vec3::Zero();
  Mat3 C_ = Mat3::Identity();
  double sum_sq_ = 0.0;
  std::size_t steps_done_ = 0;
  Vec3 error_sum_ = Vec3::Zero();
  std::vector<double> per_trajectory_uT2_;
};

QTuneResult tune_q_monte_carlo(const QTuningSettings& settings, const GyroSettings& gyro,
                               const EarthFieldSettings& field, Propagation propagation);

}  // namespace magcone
