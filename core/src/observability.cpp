// Windowed observability of [T; dT] (observability.hpp).
#include "magcone/observability.hpp"

#include <Eigen/Eigenvalues>

#include "magcone/small_products.hpp"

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
                                           double aid_weight, double mag_model_error)
    : settings_(settings), gyro_dt_s_(gyro_dt_s) {
  if (!(mag_rate_hz > 0.0 && std::isfinite(mag_rate_hz))) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "observability: the magnetometer rate %.4g Hz is not a positive finite rate", mag_rate_hz);
    throw std::invalid_argument(buf);
  }
  set_noise(mag_noise_uT, gyro, aid_weight, mag_model_error);
  reset();
}

void ObservabilityMonitor::set_noise(double mag_noise_uT, const GyroErrorModel& gyro, double aid_weight,
                                     double mag_model_error, double field_uT) {
  systematic_uT_ = mag_model_error * field_uT;
  mag_noise_uT_ = mag_noise_uT;
  aid_weight_ = aid_weight;
  mag_model_error_ = mag_model_error;
  gyro_ = gyro;
}

SpreadFloor ObservabilityMonitor::floor_of(const Accumulation& a) const {
  const double walk = rad(gyro_.bias_walk_deg_s_sqrt_s), bias = rad(gyro_.bias_deg_s);
  const double k = settings_.noise_factor;
  SpreadFloor f;
  f.window_span_s = a.mean_age_s;
  f.noise_deg = deg(k * rad(gyro_.noise_deg_s) * gyro_dt_s_ * std::sqrt(std::max(1.0, a.mean_steps)));
  f.bias_deg = deg(k * std::sqrt(bias * bias + walk * walk * t_s_) * a.mean_age_s);
  f.scale_misalignment_deg = deg(k * (gyro_.scale_factor + std::sqrt(2.0) * gyro_.misalignment_rad) * a.mean_turn_rad);
  f.magnetometer_deg = deg(k * mag_model_error_);
  f.total_deg = std::max(settings_.min_spread_deg,
                         f.noise_deg + f.bias_deg + f.scale_misalignment_deg + f.magnetometer_deg);
  return f;
}

SpreadFloor ObservabilityMonitor::spread_floor() const { return floor_of(total_); }

double ObservabilityMonitor::threshold_sv(double w) const {
  const double from_resolution = mag_noise_uT_ / (std::sqrt(std::max(w, 1e-12)) * settings_.resolution_uT);
  const double floor_rad = std::min(kPi, rad(spread_floor_deg()));
  const double from_spread = std::sqrt(1.0 - std::cos(floor_rad));
  return std::max(from_resolution, from_spread);
}

void ObservabilityMonitor::reset() {
  recent_ = total_ = Accumulation{};
  t_last_instant_s_ = t_s_;
  next_eval_s_ = 0.0;
}

void ObservabilityMonitor::Accumulation::turn(const Mat3& At, double dt_s, double angle_rad) {
  M = mul3(M, At);
  mean_steps += 1.0;
  mean_age_s += dt_s;
  mean_turn_rad += angle_rad;
}

void ObservabilityMonitor::Accumulation::join(double fade) {
  const double older = fade * weight;
  // Entry by entry, as the products read it (small_products.hpp); the same sums as
  // fade * M + E.
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) M(r, c) = fade * M(r, c) + (r == c ? 1.0 : 0.0);
  weight = older + 1.0;
  // The new instant has seen nothing since itself: the weighted means take a zero.
  const double keep = older / weight;
  mean_steps *= keep;
  mean_age_s *= keep;
  mean_turn_rad *= keep;
}

void ObservabilityMonitor::push_gyro(const Vec3& gyro_body_rad_s, double dt_s) {
  // R_k = Pi_k Pi_e^T becomes R_k A^T when the body turns by A = exp(-[w x] dt).
  push_gyro(gyro_body_rad_s, dt_s, rotation_from_rotvec(gyro_body_rad_s * dt_s));
}

void ObservabilityMonitor::push_gyro(const Vec3& gyro_body_rad_s, double dt_s, const Mat3& At) {
  const double angle = gyro_body_rad_s.norm() * dt_s;
  recent_.turn(At, dt_s, angle);
  total_.turn(At, dt_s, angle);
  t_s_ += dt_s;
}

void ObservabilityMonitor::push_measurement() {
  const double since = t_s_ - t_last_instant_s_;
  t_last_instant_s_ = t_s_;
  // The same interval at every instant of a steady rate: its fades are computed once.
  if (since != fade_since_s_ || settings_.window_s != fade_window_s_ || settings_.memory_s != fade_memory_s_) {
    fade_since_s_ = since;
    fade_window_s_ = settings_.window_s;
    fade_memory_s_ = settings_.memory_s;
    fade_recent_ = settings_.window_s > 0.0 ? std::exp(-since / settings_.window_s) : 0.0;
    fade_total_ = settings_.memory_s > 0.0 ? std::exp(-since / settings_.memory_s) : 1.0;
  }
  recent_.join(fade_recent_);
  total_.join(fade_total_);
}

namespace {

// Sbar = M / W = U diag(c) V^T from the eigenvectors V of Sbar^T Sbar (closed form for 3x3: a
// few hundred operations where a Jacobi SVD takes thousands): c = sqrt(eigenvalue), u = Sbar
// v / c. Only the weak directions' u are used, and there c is near 1. Weak direction j
// (strongest first): s_j = sqrt(1 - c), d_j = [v; -u] / sqrt 2.
struct WeakDirections {
  std::array<double, 3> c{}, s{};
  std::array<StateVec, 3> d{};
};

WeakDirections weak_directions_of(const Mat3& Sbar) {
  Eigen::SelfAdjointEigenSolver<Mat3> eig3;
  eig3.computeDirect(Sbar.transpose() * Sbar);  // ascending
  WeakDirections w;
  for (int j = 0; j < 3; ++j) {
    const int e = j;  // ascending eigenvalue: the j-th strongest weak direction has the j-th smallest c
    const double c = std::min(1.0, std::sqrt(std::max(0.0, eig3.eigenvalues()[e])));
    const Vec3 v = eig3.eigenvectors().col(e);
    const Vec3 Sv = Sbar * v;
    const Vec3 u = Sv.norm() > 1e-9 ? Vec3(Sv.normalized()) : v;
    w.c[static_cast<std::size_t>(j)] = c;
    w.s[static_cast<std::size_t>(j)] = std::sqrt(std::max(0.0, 1.0 - c));
    StateVec d;
    d << v, -u;
    w.d[static_cast<std::size_t>(j)] = d / std::sqrt(2.0);
  }
  return w;
}

}  // namespace

ObservabilityResult ObservabilityMonitor::evaluate(double t_s, const Vec3& field_body_estimate_uT) {
  PendingVerdict verdict;
  ObservabilityResult r = evaluate(t_s, field_body_estimate_uT, verdict);
  complete(r, verdict);
  return r;
}

void ObservabilityMonitor::complete(ObservabilityResult& r, PendingVerdict& verdict) {
  if (!verdict.pending) return;
  verdict.pending = false;
  // threshold_sv(W) with the floor of the evaluation; its spread term is s_spread.
  r.s_spread = std::sqrt(1.0 - std::cos(std::min(kPi, rad(verdict.floor_deg))));
  const double s_threshold =
      std::max(verdict.mag_noise_uT / (std::sqrt(std::max(verdict.weight, 1e-12)) * verdict.resolution_uT), r.s_spread);
  r.threshold_sv = s_threshold;
  r.threshold_deg = deg(std::acos(std::max(-1.0, 1.0 - s_threshold * s_threshold)));
  const double sqrt_w = std::sqrt(verdict.weight);
  const WeakDirections all = weak_directions_of(verdict.Sbar);
  r.rank = 3;
  for (std::size_t j = 0; j < 3; ++j) {
    const double s = all.s[j];
    r.singular_values[2 - j] = std::sqrt(1.0 + all.c[j]);
    r.singular_values[3 + j] = s;
    r.spread_deg[j] = deg(std::acos(all.c[j]));
    r.resolution_uT[j] = s > 0.0 ? verdict.mag_noise_uT / (sqrt_w * s) : std::numeric_limits<double>::infinity();
    r.weak_directions[j] = all.d[j];
    r.weak_sv[j] = s;
    if (s > s_threshold)
      ++r.rank;
    else
      r.unobservable_directions.push_back(all.d[j]);
  }
  r.observability_case = case_from_rank(r.rank);
  if (verdict.aided_is_verdict) {
    r.rank_aided = r.rank;
    r.singular_values_aided = r.singular_values;
    r.unobservable_directions_aided = r.unobservable_directions;
    r.unexcited_directions_aided = r.unexcited_directions;
  }
}

ObservabilityResult ObservabilityMonitor::evaluate(double t_s, const Vec3& field_body_estimate_uT,
                                                   PendingVerdict& verdict) {
  verdict = PendingVerdict{};
  next_eval_s_ = t_s + settings_.eval_interval_s;
  ObservabilityResult r;
  r.window_samples = static_cast<int>(std::lround(total_.weight));
  r.weight = total_.weight;
  r.valid = total_.weight >= 2.0 - 1e-9 && recent_.weight >= 2.0 - 1e-9;
  if (!r.valid) {
    r.singular_values = {1, 1, 1, 0, 0, 0};
    r.singular_values_aided = r.singular_values;
    return r;
  }
  r.floor = floor_of(total_);
  r.spread_floor_deg = r.floor.total_deg;
  r.turned_deg = deg(total_.mean_turn_rad);
  r.systematic_uT = systematic_uT_;

  // The verdict: every attitude since the hard iron last changed (memory_s); its threshold
  // and decomposition are left to complete().
  verdict.Sbar = total_.M / total_.weight;
  verdict.weight = total_.weight;
  verdict.floor_deg = r.floor.total_deg;
  verdict.mag_noise_uT = mag_noise_uT_;
  verdict.resolution_uT = settings_.resolution_uT;
  verdict.pending = true;

  // What the filter may learn from: the recent attitudes (window_s), as far as their spread
  // beats what the model's errors fake, and the model's errors that do not average out
  // (eps B, not the white noise the filter weighs itself) let them reach resolution_uT.
  const SpreadFloor recent_floor = floor_of(recent_);
  r.recent_s_spread = std::sqrt(1.0 - std::cos(std::min(kPi, rad(recent_floor.total_deg))));
  const double s_excited = std::max(r.recent_s_spread, systematic_uT_ / settings_.resolution_uT);
  const Mat3 Sbar_recent = recent_.M / recent_.weight;
  const WeakDirections now = weak_directions_of(Sbar_recent);
  r.recent_rank = 3;
  for (std::size_t j = 0; j < 3; ++j) {
    r.recent_weak_directions[j] = now.d[j];
    r.recent_weak_sv[j] = now.s[j];
    if (now.s[j] > r.recent_s_spread) ++r.recent_turned;
    if (now.s[j] > s_excited)
      ++r.recent_rank;
    else
      r.unexcited_directions.push_back(now.d[j]);
  }

  // With the aid: add w^2 t t^T to the T block of the normalised Gramian. Without one
  // (w = 0) that is the Gramian above: no need to decompose it again.
  const double field_norm = field_body_estimate_uT.norm();
  if (!(aid_weight_ > 0.0 && field_norm > 0.0)) {
    verdict.aided_is_verdict = true;  // complete() copies rank, singular values, directions
    return r;
  }
  const Vec3 t = field_body_estimate_uT / field_norm;
  auto aided = [&](const Mat3& S) {
    StateMat W = StateMat::Identity();
    W.block<3, 3>(state::kHardIron, state::kEarthField) = S;
    W.block<3, 3>(state::kEarthField, state::kHardIron) = S.transpose();
    W.block<3, 3>(state::kEarthField, state::kEarthField) += aid_weight_ * aid_weight_ * t * t.transpose();
    return Eigen::SelfAdjointEigenSolver<StateMat>(W);  // ascending eigenvalues
  };
  // The aid's row does not age with the gyro's errors, while the older attitudes do: its
  // verdict is read on the recent attitudes, against their floor.
  const auto eig = aided(Sbar_recent);
  // (The magnetometer's model error bends turns, not the aid's magnitude row, whose own
  // sigma weighs it: its floor here is the gyro's alone.)
  const double gyro_floor_rad =
      std::min(kPi, rad(std::max(settings_.min_spread_deg, recent_floor.total_deg - recent_floor.magnetometer_deg)));
  const double s_threshold_recent = std::max(mag_noise_uT_ / (std::sqrt(recent_.weight) * settings_.resolution_uT),
                                             std::sqrt(1.0 - std::cos(gyro_floor_rad)));
  r.rank_aided = 0;
  for (int i = 0; i < 6; ++i) {
    const double s = std::sqrt(std::max(0.0, eig.eigenvalues()[i]));
    r.singular_values_aided[5 - i] = s;
    if (s > s_threshold_recent)
      ++r.rank_aided;
    else
      r.unobservable_directions_aided.push_back(eig.eigenvectors().col(i).normalized());
    if (!(s > s_excited)) r.unexcited_directions_aided.push_back(eig.eigenvectors().col(i).normalized());
  }
  return r;
}

}  // namespace magcone
