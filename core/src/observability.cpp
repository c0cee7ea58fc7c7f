// Windowed observability of [T; dT] (observability.hpp).
#include "magcone/observability.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <limits>
#include <cstdio>
#include <stdexcept>

namespace magcone {

const char* case_name(ObservabilityCase c) {
  switch (c) {
    case ObservabilityCase::kNoRotation: return "no_rotation";
    case ObservabilityCase::kSingleAxis: return "single_axis";
    case ObservabilityCase::kChangingAxis: return "changing_axis";
  }
  return "?";
}

const char* case_description(ObservabilityCase c) {
  switch (c) {
    case ObservabilityCase::kNoRotation:
      return "no rotation: only the sum T + dT is seen; the filter cannot tell the Earth's field from the hard iron";
    case ObservabilityCase::kSingleAxis:
      return "rotation about one axis: along that axis only T + dT is seen; the other components separate";
    case ObservabilityCase::kChangingAxis:
      return "rotation about a changing axis: T and dT are both observable";
  }
  return "?";
}

ObservabilityCase case_from_rank(int rank) {
  if (rank >= 6) return ObservabilityCase::kChangingAxis;
  if (rank >= 4) return ObservabilityCase::kSingleAxis;
  return ObservabilityCase::kNoRotation;
}

ObservabilityMonitor::ObservabilityMonitor(const ObservabilitySettings& settings, double gyro_dt_s,
                                           double mag_rate_hz, double mag_noise_uT, const GyroErrorModel& gyro,
                                           double aid_weight)
    : settings_(settings), gyro_dt_s_(gyro_dt_s) {
  // The ring holds one 3x3 matrix per instant: its size comes from the input, so bound it.
  const double instants = settings.window_s * mag_rate_hz;
  if (!(instants <= kMaxObservabilityWindowInstants)) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "observability.window_s: %.4g s of measurements at %.4g Hz is more than the %d instants "
                  "the window holds", settings.window_s, mag_rate_hz, kMaxObservabilityWindowInstants);
    throw std::invalid_argument(buf);
  }
  capacity_ = std::max(2, static_cast<int>(std::lround(instants)));
  set_noise(mag_noise_uT, gyro, aid_weight);
  ring_.resize(capacity_);
  reset();
}

void ObservabilityMonitor::set_noise(double mag_noise_uT, const GyroErrorModel& gyro, double aid_weight) {
  mag_noise_uT_ = mag_noise_uT;
  aid_weight_ = aid_weight;
  gyro_ = gyro;
}

SpreadFloor ObservabilityMonitor::spread_floor() const {
  double span_s = settings_.window_s, turned_rad = 0.0;
  if (count_ >= 2) {
    const Instant& oldest = ring_[count_ == capacity_ ? head_ : 0];
    span_s = t_s_ - oldest.t_s;
    turned_rad = turned_rad_ - oldest.turned_rad;
  }
  const double gyro_steps = std::max(1.0, span_s / gyro_dt_s_);
  const double walk = rad(gyro_.bias_walk_deg_s_sqrt_s), bias = rad(gyro_.bias_deg_s);
  const double k = settings_.noise_factor;
  SpreadFloor f;
  f.window_span_s = span_s;
  f.noise_deg = deg(k * rad(gyro_.noise_deg_s) * gyro_dt_s_ * std::sqrt(gyro_steps));
  f.bias_deg = deg(k * std::sqrt(bias * bias + walk * walk * t_s_) * span_s);
  f.scale_misalignment_deg = deg(k * (gyro_.scale_factor + std::sqrt(2.0) * gyro_.misalignment_rad) * turned_rad);
  f.total_deg = std::max(settings_.min_spread_deg, f.noise_deg + f.bias_deg + f.scale_misalignment_deg);
  return f;
}

double ObservabilityMonitor::threshold_sv(int n) const {
  const double from_resolution = mag_noise_uT_ / (std::sqrt(static_cast<double>(n)) * settings_.resolution_uT);
  const double floor_rad = std::min(kPi, rad(spread_floor_deg()));
  const double from_spread = std::sqrt(1.0 - std::cos(floor_rad));
  return std::max(from_resolution, from_spread);
}

void ObservabilityMonitor::reset() {
  head_ = 0;
  count_ = 0;
  sum_.setZero();
  Pi_.setIdentity();
  t_s_ = turned_rad_ = 0.0;
  next_eval_s_ = 0.0;
}

void ObservabilityMonitor::push_gyro(const Vec3& gyro_body_rad_s, double dt_s) {
  Pi_ = (rotation_from_rotvec(-gyro_body_rad_s * dt_s) * Pi_).eval();
  t_s_ += dt_s;
  turned_rad_ += gyro_body_rad_s.norm() * dt_s;
}

void ObservabilityMonitor::push_measurement() {
  if (count_ == capacity_) sum_ -= ring_[head_].Pi;
  ring_[head_] = Instant{Pi_, t_s_, turned_rad_};
  sum_ += Pi_;
  count_ = std::min(count_ + 1, capacity_);
  if (++head_ == capacity_) {
    head_ = 0;
    // Once per window: re-orthonormalise Pi and rebuild the running sum from scratch, so
    // neither drifts however long the run.
    Pi_ = Eigen::Quaterniond(Pi_).normalized().toRotationMatrix();
    sum_.setZero();
    for (int k = 0; k < count_; ++k) sum_ += ring_[k].Pi;
  }
}

ObservabilityResult ObservabilityMonitor::evaluate(double t_s, const Vec3& field_body_estimate_uT) {
  next_eval_s_ = t_s + settings_.eval_interval_s;
  ObservabilityResult r;
  r.window_samples = count_;
  r.valid = count_ >= 2;
  if (!r.valid) {
    r.singular_values = {1, 1, 1, 0, 0, 0};
    r.singular_values_aided = r.singular_values;
    return r;
  }
  const double s_threshold = threshold_sv(count_);
  r.threshold_sv = s_threshold;
  r.floor = spread_floor();
  // The turn alone, whatever the magnetometer noise: below this the gyro's errors could
  // have made it up (the filter must not learn there); above it, however weak, the
  // information is real and the filter's own covariance weighs it.
  const double s_excited = std::sqrt(1.0 - std::cos(std::min(kPi, rad(r.floor.total_deg))));
  r.spread_floor_deg = r.floor.total_deg;
  {
    const Instant& oldest = ring_[count_ == capacity_ ? head_ : 0];
    r.turned_deg = deg(turned_rad_ - oldest.turned_rad);
  }
  r.threshold_deg = deg(std::acos(std::max(-1.0, 1.0 - s_threshold * s_threshold)));
  // Sbar = (1/N) sum_k Pi_k Pi_e^T: attitude changes seen from the current body axes.
  const Mat3 Sbar = (sum_ / count_) * Pi_.transpose();
  // Its SVD from the eigenvectors V of Sbar^T Sbar (closed form for 3x3: a few hundred
  // operations where a Jacobi SVD takes thousands): c = sqrt(eigenvalue), u = Sbar v / c.
  // Only the weak directions' u are used, and there c is near 1.
  Eigen::SelfAdjointEigenSolver<Mat3> eig3;
  eig3.computeDirect(Sbar.transpose() * Sbar);  // ascending
  Vec3 c;
  Mat3 V, U;
  for (int i = 0; i < 3; ++i) {
    c[i] = std::min(1.0, std::sqrt(std::max(0.0, eig3.eigenvalues()[2 - i])));  // descending
    V.col(i) = eig3.eigenvectors().col(2 - i);
    const Vec3 Sv = Sbar * V.col(i);
    U.col(i) = Sv.norm() > 1e-9 ? Vec3(Sv.normalized()) : Vec3(V.col(i));
  }
  const double sqrt_n = std::sqrt(static_cast<double>(count_));
  r.rank = 3;
  for (int i = 0; i < 3; ++i) r.singular_values[i] = std::sqrt(1.0 + c[i]);
  for (int j = 0; j < 3; ++j) {
    const int i = 2 - j;  // j-th strongest weak direction: c ascending
    const double s_weak = std::sqrt(std::max(0.0, 1.0 - c[i]));
    r.singular_values[3 + j] = s_weak;
    r.spread_deg[j] = deg(std::acos(c[i]));
    r.resolution_uT[j] = s_weak > 0.0 ? mag_noise_uT_ / (sqrt_n * s_weak) : std::numeric_limits<double>::infinity();
    StateVec d;
    d << V.col(i), -U.col(i);
    d /= std::sqrt(2.0);
    if (s_weak > s_threshold)
      ++r.rank;
    else
      r.unobservable_directions.push_back(d);
    if (!(s_weak > s_excited)) r.unexcited_directions.push_back(d);
  }
  r.observability_case = case_from_rank(r.rank);

  // With the aid: add w^2 t t^T to the T block of the normalised Gramian. Without one
  // (w = 0) that is the Gramian above: no need to decompose it again.
  const double field_norm = field_body_estimate_uT.norm();
  if (!(aid_weight_ > 0.0 && field_norm > 0.0)) {
    r.rank_aided = r.rank;
    r.singular_values_aided = r.singular_values;
    r.unobservable_directions_aided = r.unobservable_directions;
    r.unexcited_directions_aided = r.unexcited_directions;
    return r;
  }
  StateMat W = StateMat::Identity();
  W.block<3, 3>(state::kHardIron, state::kEarthField) = Sbar;
  W.block<3, 3>(state::kEarthField, state::kHardIron) = Sbar.transpose();
  const Vec3 t = field_body_estimate_uT / field_norm;
  W.block<3, 3>(state::kEarthField, state::kEarthField) += aid_weight_ * aid_weight_ * t * t.transpose();
  const Eigen::SelfAdjointEigenSolver<StateMat> eig(W);  // ascending eigenvalues
  r.rank_aided = 0;
  for (int i = 0; i < 6; ++i) {
    const double s = std::sqrt(std::max(0.0, eig.eigenvalues()[i]));
    r.singular_values_aided[5 - i] = s;
    if (s > s_threshold)
      ++r.rank_aided;
    else
      r.unobservable_directions_aided.push_back(eig.eigenvectors().col(i).normalized());
    if (!(s > s_excited)) r.unexcited_directions_aided.push_back(eig.eigenvectors().col(i).normalized());
  }
  return r;
}

}  // namespace magcone
