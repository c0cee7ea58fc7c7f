// R by the three-sigma rule and Q by the Fig. 3 Monte Carlo (tuning.hpp).
#include "magcone/tuning.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "magcone/mag_filter.hpp"
#include "magcone/motion.hpp"
#include "magcone/sensors.hpp"

namespace magcone {

RTuneResult tune_r_three_sigma(const std::vector<Vec3>& m) {
  if (m.size() < 2) throw std::invalid_argument("tune-r: need at least 2 magnetometer samples, got " + std::to_string(m.size()));
  RTuneResult r;
  r.samples = m.size();
  for (std::size_t k = 0; k < m.size(); ++k) {
    if (!m[k].allFinite()) throw std::invalid_argument("tune-r: sample " + std::to_string(k) + " is not finite");
    r.mean_uT += m[k];
  }
  r.mean_uT /= static_cast<double>(m.size());
  Vec3 sum_sq = Vec3::Zero();
  for (const Vec3& v : m) {
    const Vec3 d = v - r.mean_uT;
    r.max_deviation_uT = r.max_deviation_uT.cwiseMax(d.cwiseAbs());
    sum_sq += d.cwiseProduct(d);
  }
  r.sample_std_uT = (sum_sq / static_cast<double>(m.size() - 1)).cwiseSqrt();
  r.sigma_three_sigma_uT = r.max_deviation_uT / 3.0;
  r.r_uT = r.sigma_three_sigma_uT.maxCoeff();
  return r;
}

void RTuneAccumulator::add(const Vec3& m) {
  if (!m.allFinite()) throw std::invalid_argument("tune-r: sample " + std::to_string(n_) + " is not finite");
  if (n_ == 0) {
    min_ = max_ = m;
  } else {
    min_ = min_.cwiseMin(m);
    max_ = max_.cwiseMax(m);
  }
  ++n_;
  sum_ += m;
  const Vec3 d = m - welford_mean_;
  welford_mean_ += d / static_cast<double>(n_);
  welford_m2_ += d.cwiseProduct(m - welford_mean_);
}

RTuneResult RTuneAccumulator::result() const {
  if (n_ < 2) throw std::invalid_argument("tune-r: need at least 2 magnetometer samples, got " + std::to_string(n_));
  RTuneResult r;
  r.samples = n_;
  r.mean_uT = sum_ / static_cast<double>(n_);
  r.max_deviation_uT = (max_ - r.mean_uT).cwiseMax(r.mean_uT - min_);
  r.sample_std_uT = (welford_m2_ / static_cast<double>(n_ - 1)).cwiseSqrt();
  r.sigma_three_sigma_uT = r.max_deviation_uT / 3.0;
  r.r_uT = r.sigma_three_sigma_uT.maxCoeff();
  return r;
}

QTuneRun::QTuneRun(const QTuningSettings& s, const GyroSettings& gyro, const EarthFieldSettings& field,
                   Propagation propagation, std::size_t max_recorded_errors)
    : settings_(s), gyro_(gyro), propagation_(propagation), rng_(s.seed) {
  dt_ = 1.0 / gyro.rate_hz;
  steps_ = static_cast<int>(std::floor(s.duration_s / dt_));
  if (steps_ < 1) throw std::invalid_argument("tuning.duration_s: shorter than one gyro step");
  if (s.trajectories < 1) throw std::invalid_argument("tuning.trajectories: must be at least 1");
  T_nav_ = field_nav_from_angles(field.magnitude_uT, rad(field.inclination_deg), rad(field.declination_deg));
  if (max_recorded_errors > 0) {
    stride_ = (steps_total() + max_recorded_errors - 1) / max_recorded_errors;
    recorded_.reserve(steps_total() / stride_ + 1);
  }
  begin_trajectory();
}

Mat3 QTuneRun::attitude_at(double t) const {
  double v[3];
  for (int k = 0; k < 3; ++k) v[k] = law_[k].a0 + law_[k].amp * std::sin(law_[k].w * t + law_[k].ph);
  return C_nav_body_from_euler(EulerZYX{v[0], v[1], v[2]});
}

void QTuneRun::begin_trajectory() {
  for (int k = 0; k < 3; ++k) {
    law_[k].a0 = k == 0 ? rng_.uniform(-kPi, kPi) : 0.0;
    law_[k].amp = rad(rng_.uniform(0.0, settings_.max_amplitude_deg[k]));
    law_[k].w = 2.0 * kPi * rng_.uniform(0.0, settings_.max_frequency_hz);
    law_[k].ph = rng_.uniform(0.0, 2.0 * kPi);
  }
  bias_ = gyro_.bias_deg_s * kRadPerDeg;
  sum_sq_ = 0.0;
  i_ = 0;
  C_ = attitude_at(0.0);
  T_ = C_.transpose() * T_nav_;
}

std::size_t QTuneRun::step(std::size_t max_steps) {
  std::size_t taken = 0;
  while (taken < max_steps && !done()) {
    const Mat3 C_next = attitude_at((i_ + 1) * dt_);
    // A gyro integrates over its sample interval: the ideal reading is the mean rate that
    // takes C to C_next (as the simulator's gyro), not the rate at the interval's start,
    // whose difference from the mean (half the angular acceleration times dt) is no gyro
    // error and would dominate D_pred.
    const Vec3 w_ideal = mean_body_rate(C_, C_next, dt_);
    bias_ += rng_.normal3(rad(gyro_.bias_walk_deg_s_sqrt_s) * std::sqrt(dt_));
    const Vec3 w = (Vec3::Ones() + gyro_.scale_factor_error).cwiseProduct(w_ideal) + gyro_.misalignment * w_ideal +
                   bias_ + rng_.normal3(rad(gyro_.noise_deg_s));
    const Vec3 T_pred = body_vector_transition(w, dt_, propagation_) * T_;
    const Vec3 T_next = C_next.transpose() * T_nav_;
    const Vec3 err = T_pred - T_next;
    sum_sq_ += err.squaredNorm();
    error_sum_ += err;
    if (stride_ > 0 && steps_done_ % stride_ == 0) recorded_.push_back(err);
    T_ = T_next;
    C_ = C_next;
    ++i_;
    ++steps_done_;
    ++taken;
    if (i_ == steps_) {
      per_trajectory_uT2_.push_back(sum_sq_ / (3.0 * steps_));
      if (++trajectory_ < settings_.trajectories) begin_trajectory();
    }
  }
  return taken;
}

QTuneResult QTuneRun::result() const {
  if (per_trajectory_uT2_.empty()) throw std::logic_error("tune-q: no trajectory finished yet");
  QTuneResult out;
  out.per_trajectory_uT2 = per_trajectory_uT2_;
  out.steps = static_cast<std::size_t>(steps_) * per_trajectory_uT2_.size();
  // The error sum also holds the unfinished trajectory's steps: the mean is over those too.
  out.mean_error_uT = error_sum_ / static_cast<double>(steps_done_);
  double mean = 0.0;
  for (double d : out.per_trajectory_uT2) mean += d;
  mean /= out.per_trajectory_uT2.size();
  double var = 0.0;
  for (double d : out.per_trajectory_uT2) var += (d - mean) * (d - mean);
  out.q_uT2 = mean;
  out.spread_uT2 = out.per_trajectory_uT2.size() > 1 ? std::sqrt(var / (out.per_trajectory_uT2.size() - 1)) : 0.0;
  out.min_uT2 = *std::min_element(out.per_trajectory_uT2.begin(), out.per_trajectory_uT2.end());
  out.max_uT2 = *std::max_element(out.per_trajectory_uT2.begin(), out.per_trajectory_uT2.end());
  return out;
}

QTuneResult tune_q_monte_carlo(const QTuningSettings& s, const GyroSettings& gyro, const EarthFieldSettings& field,
                               Propagation propagation) {
  QTuneRun run(s, gyro, field, propagation);
  run.step(run.steps_total());
  return run.result();
}

}  // namespace magcone
