// R by the three-sigma rule and Q by the Fig. 3 Monte Carlo (tuning.hpp).
#include "magcone/tuning.hpp"

#include <stdexcept>

#include "magcone/mag_filter.hpp"
#include "magcone/motion.hpp"
#include "magcone/rng.hpp"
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

QTuneResult tune_q_monte_carlo(const QTuningSettings& s, const GyroSettings& gyro,
                               const EarthFieldSettings& field, Propagation propagation) {
  const double dt = 1.0 / gyro.rate_hz;
  const int steps = static_cast<int>(std::floor(s.duration_s / dt));
  if (steps < 1) throw std::invalid_argument("tuning.duration_s: shorter than one gyro step");
  if (s.trajectories < 1) throw std::invalid_argument("tuning.trajectories: must be at least 1");
  const Vec3 T_nav = field_nav_from_angles(field.magnitude_uT, rad(field.inclination_deg), rad(field.declination_deg));
  Rng rng(s.seed);
  QTuneResult out;
  Vec3 error_sum = Vec3::Zero();
  for (int n = 0; n < s.trajectories; ++n) {
    struct Law { double a0, amp, w, ph; };
    Law law[3];
    for (int k = 0; k < 3; ++k) {
      law[k].a0 = k == 0 ? rng.uniform(-kPi, kPi) : 0.0;
      law[k].amp = rad(rng.uniform(0.0, s.max_amplitude_deg[k]));
      law[k].w = 2.0 * kPi * rng.uniform(0.0, s.max_frequency_hz);
      law[k].ph = rng.uniform(0.0, 2.0 * kPi);
    }
    auto euler_at = [&](double t, EulerZYX& e, EulerZYX& rate) {
      double v[3], r[3];
      for (int k = 0; k < 3; ++k) {
        v[k] = law[k].a0 + law[k].amp * std::sin(law[k].w * t + law[k].ph);
        r[k] = law[k].amp * law[k].w * std::cos(law[k].w * t + law[k].ph);
      }
      e = {v[0], v[1], v[2]};
      rate = {r[0], r[1], r[2]};
    };
    Vec3 bias = gyro.bias_deg_s * kRadPerDeg;
    double sum_sq = 0.0;
    EulerZYX e, e_rate;
    euler_at(0.0, e, e_rate);
    Mat3 C = C_nav_body_from_euler(e);
    Vec3 T = C.transpose() * T_nav;
    for (int i = 0; i < steps; ++i) {
      euler_at((i + 1) * dt, e, e_rate);
      const Mat3 C_next = C_nav_body_from_euler(e);
      // A gyro integrates over its sample interval: the ideal reading is the mean rate that
      // takes C to C_next (as the simulator's gyro), not the rate at the interval's start,
      // whose difference from the mean (half the angular acceleration times dt) is no gyro
      // error and would dominate D_pred.
      const Vec3 w_ideal = mean_body_rate(C, C_next, dt);
      bias += rng.normal3(rad(gyro.bias_walk_deg_s_sqrt_s) * std::sqrt(dt));
      const Vec3 w = (Vec3::Ones() + gyro.scale_factor_error).cwiseProduct(w_ideal) + gyro.misalignment * w_ideal +
                     bias + rng.normal3(rad(gyro.noise_deg_s));
      const Vec3 T_pred = body_vector_transition(w, dt, propagation) * T;
      const Vec3 T_next = C_next.transpose() * T_nav;
      const Vec3 err = T_pred - T_next;
      sum_sq += err.squaredNorm();
      error_sum += err;
      T = T_next;
      C = C_next;
    }
    out.per_trajectory_uT2.push_back(sum_sq / (3.0 * steps));
  }
  out.steps = static_cast<std::size_t>(steps) * s.trajectories;
  out.mean_error_uT = error_sum / static_cast<double>(out.steps);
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

}  // namespace magcone
