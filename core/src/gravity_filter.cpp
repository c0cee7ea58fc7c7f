// Gravity channel with a full 3x3 covariance (gravity_filter.hpp).
#include "magcone/gravity_filter.hpp"

#include <algorithm>
#include <cmath>

#include "magcone/process_noise.hpp"
#include "magcone/small_products.hpp"

namespace magcone {

GravityFilter::GravityFilter(const GravityFilterSettings& settings, const MagFilterSettings& filter)
    : settings_(settings), process_model_(filter.process_model) {
  set_filter_settings(filter);
  reset();
}

void GravityFilter::set_filter_settings(const MagFilterSettings& filter) {
  process_model_ = filter.process_model;
  gyro_model_ = filter.gyro_model;
}

void GravityFilter::reset() {
  G_.setZero();
  P_ = Mat3::Identity() * (settings_.p0_range_m_s2 * settings_.p0_range_m_s2);
  elapsed_s_ = since_update_s_ = update_interval_s_ = 0.0;
  tau_root_ = 0.0;
  accel_var_m2_s4_ = 0.0;
  r_used_m_s2_ = settings_.r_m_s2;
  F_.setZero();
  lowpass_started_ = false;
  tilt_L_.setZero();
  tilt_z0_.setZero();
  tilt_z1_.setZero();
  tilt_sum_.setZero();
  tilt_count_ = tilt_mean_s_ = 0.0;
  tilt_running_ = tilt_seen_ = false;
}

Vec3 GravityFilter::tilt_gravity_body_m_s2() const {
  const double n = tilt_L_.norm();
  if (!tilt_seen_ || !(n > 0.0)) return G_;
  return tilt_L_ * (-kStandardGravity_m_s2 / n);
}

void GravityFilter::tilt_lowpass(const Vec3& a, double dt_s) {
  const double tau = settings_.tilt_lowpass_s;
  tilt_seen_ = true;
  if (!tilt_running_) {
    // The mean of the first tau seconds, then the filter starts in its steady state for it.
    tilt_sum_ += a;
    tilt_count_ += 1.0;
    tilt_mean_s_ += dt_s;
    tilt_L_ = tilt_sum_ / tilt_count_;
    if (tilt_mean_s_ < tau || !(dt_s > 0.0)) return;
    tilt_running_ = true;
    tilt_dt_s_ = 0.0;
  }
  // Butterworth by the bilinear transform (VQF's filterCoeffs), for this interval; recomputed
  // only when the interval moves by more than 0.1 %.
  if (std::abs(dt_s - tilt_dt_s_) > 1e-3 * tilt_dt_s_ || tilt_dt_s_ == 0.0) {
    tilt_filter_ = Butterworth2(tau, dt_s);
    if (tilt_dt_s_ == 0.0) tilt_filter_.steady_state(tilt_L_, tilt_z0_, tilt_z1_);
    tilt_dt_s_ = dt_s;
  }
  tilt_L_ = tilt_filter_.step(a, tilt_z0_, tilt_z1_);
}

void GravityFilter::predict(const Mat3& A, const Vec3& gyro_body_rad_s, double dt_s) {
  elapsed_s_ += dt_s;
  since_update_s_ += dt_s;
  Mat3 Q;
  if (process_model_ == ProcessModel::kConstant) {
    Q = settings_.q_m_s2_sq * Mat3::Identity();
  } else {
    const GyroErrorRates rates = gyro_error_rates(gyro_model_, gyro_body_rad_s, elapsed_s_);
    const double dt_meas = update_interval_s_ > 0.0 ? update_interval_s_ : dt_s;
    // The memory over which correlated gyro errors add up is set by the R the updates use
    // (r itself, unless accel_adaptive has raised it).
    const double tau = correlation_horizon_s(G_, rates.correlated_rad2_s2, r_used_m_s2_, dt_meas, dt_s,
                                             kMaxCorrelationHorizon_s, tau_root_);
    Q = vector_process_noise(G_, P_, rotation_error_variance(rates, dt_s, tau));
  }
  G_ = mul3(A, G_);
  if (settings_.accel_lowpass_s > 0.0) F_ = mul3(A, F_);
  if (settings_.tilt_lowpass_s > 0.0) {
    tilt_L_ = mul3(A, tilt_L_);
    if (tilt_running_) {
      tilt_z0_ = mul3(A, tilt_z0_);
      tilt_z1_ = mul3(A, tilt_z1_);
    } else {
      tilt_sum_ = mul3(A, tilt_sum_);
    }
  }
  P_ = symmetrised_plus(mul3_a_p_at(A, P_), Q);
}

void GravityFilter::update(const Vec3& accel_body_m_s2) {
  const double since = since_update_s_;
  if (since_update_s_ > 0.0)
    update_interval_s_ = update_interval_s_ > 0.0 ? 0.9 * update_interval_s_ + 0.1 * since_update_s_ : since_update_s_;
  since_update_s_ = 0.0;
  if (settings_.tilt_lowpass_s > 0.0) tilt_lowpass(accel_body_m_s2, since > 0.0 ? since : update_interval_s_);
  // The reading low-passed in the gyro-propagated (nearly inertial) frame: F follows G's
  // transition in predict, so gravity passes unchanged and only what moves in nav is
  // smoothed.
  Vec3 z = accel_body_m_s2;
  if (settings_.accel_lowpass_s > 0.0) {
    if (lowpass_started_ && since > 0.0) {
      if (since != lowpass_since_s_) {
        lowpass_since_s_ = since;
        lowpass_gain_ = 1.0 - std::exp(-since / settings_.accel_lowpass_s);
      }
      F_ += lowpass_gain_ * (accel_body_m_s2 - F_);
    }
    else if (!lowpass_started_)
      F_ = accel_body_m_s2;
    lowpass_started_ = true;
    z = F_;
  }
  const double r2 = settings_.r_m_s2 * settings_.r_m_s2;
  double R = r2;
  if (settings_.accel_adaptive) {
    // The body's own acceleration as far as the reading shows it beyond what R and P
    // already explain: its size along G (| |a| - g |) and the innovation across G; held
    // (taps are short) and forgotten over accel_release_s. Per sample it counts 2 tau / dt
    // times: a correlated push is not averaged away as if every sample were new.
    const double noise = 3.0 * settings_.r_m_s2;
    double seen = std::abs(accel_body_m_s2.norm() - kStandardGravity_m_s2) - noise;
    if (G_.norm() > 0.0) {
      const Vec3 nu = -z - G_;
      const Vec3 d = G_.normalized();
      const Vec3 across = nu - d * d.dot(nu);
      seen = std::max(seen, across.norm() - std::sqrt(std::max(0.0, P_.trace() - d.dot(P_ * d))) - noise);
    }
    seen = std::max(seen, 0.0);
    if (since > 0.0) accel_var_m2_s4_ *= std::exp(-since / settings_.accel_release_s);
    accel_var_m2_s4_ = std::max(accel_var_m2_s4_, seen * seen);
    const double dt_meas = update_interval_s_ > 0.0 ? update_interval_s_ : since;
    const double weight = dt_meas > 0.0 ? std::max(1.0, 2.0 * settings_.accel_correlation_s / dt_meas) : 1.0;
    R += weight * accel_var_m2_s4_;
  }
  r_used_m_s2_ = std::sqrt(R);
  Mat3 S = P_;
  S.diagonal().array() += R;
  const Mat3 K = P_ * symmetric_inverse3(S);
  G_ += K * (-z - G_);
  const Mat3 P = P_ - K * P_;
  P_ = 0.5 * (P + P.transpose());
  // Gravity's magnitude is known; only its direction is estimated (the derived Q acts
  // across G, so nothing else would hold |G| when the accelerometer carries more than g).
  const double n = G_.norm();
  if (process_model_ == ProcessModel::kGyroErrors && n > 0.0) G_ *= kStandardGravity_m_s2 / n;
}

}  // namespace magcone
