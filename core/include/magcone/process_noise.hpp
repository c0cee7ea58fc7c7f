// Process noise of a body-frame vector v fixed in nav (T or G), from the gyro error model
// (settings.hpp, GyroErrorModel). One gyro step propagates v_{i+1} = A(w_meas dt) v_i while
// the truth is A(w dt) v_i; to first order the difference is
//   e_i = [v x] dtheta_i,   dtheta_i = (w_meas - w) dt = (n_i + b(t) + (S + M) w) dt,
// so it lies perpendicular to v and grows with |v| and with the turn.
// dtheta is treated as a white sequence with, per body axis k,
//   Sigma_kk = noise^2 dt^2                                           white noise (exact)
//            + [ bias^2 + walk^2 t  +  scale^2 w_k^2  +  mis^2 (|w|^2 - w_k^2) ] tau dt.
// The bracket (the "correlated" rate variance C_kk) comes from errors that are constant or
// slowly varying, which add up coherently: n steps give n e dt, variance n^2 C dt^2, where a
// white sequence gives n Sigma. The two agree at n dt = tau, so tau is the time over which
// the filter accumulates them before its measurements pull v back: its memory. For a
// vector measured with noise r every dt_meas (r_c = r^2 dt_meas) and drifting at
// u^2 = (|v|^2 tr C - v^T C v) / 2 on each of the two axes across v, a random-walk tracker
// with q_c = u^2 tau has P = sqrt(q_c r_c) and memory sqrt(r_c / q_c); its actual error
// is the noise it passes, P / 2, plus the lag behind the drift, (u memory)^2. That sum
// equals P when
//   tau = cbrt(4 r_c / u^2)
// (the balance of a Kalman tracker following a ramp, tested by Monte Carlo). The estimate v_hat is uncertain (covariance P_v), so Q is the
// expectation over v = v_hat + e:
//   Q = E[[v x] Sigma [v x]^T] = [v_hat x] Sigma [v_hat x]^T
//       + (tr P tr Sigma - tr(P Sigma)) E - tr(P) Sigma - tr(Sigma) P + P Sigma + Sigma P.
// Both formulas are checked by Monte Carlo in tests/unit/test_process_noise.cpp.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "magcone/conventions.hpp"
#include "magcone/settings.hpp"

namespace magcone {

// Per-axis variances of the gyro's rate error (rad^2/s^2): white (per sample) and the
// correlated part C, at elapsed time t_s since the bias was last known.
struct GyroErrorRates {
  Vec3 white_rad2_s2 = Vec3::Zero();
  Vec3 correlated_rad2_s2 = Vec3::Zero();
};
inline GyroErrorRates gyro_error_rates(const GyroErrorModel& m, const Vec3& w, double elapsed_s) {
  GyroErrorRates r;
  const double n = rad(m.noise_deg_s);
  r.white_rad2_s2.setConstant(n * n);
  const double b = rad(m.bias_deg_s), walk = rad(m.bias_walk_deg_s_sqrt_s);
  const double bias_var = b * b + walk * walk * std::max(0.0, elapsed_s);
  const Vec3 w2 = w.cwiseAbs2();
  const double w2_sum = w2.sum();
  const double s2 = m.scale_factor * m.scale_factor, m2 = m.misalignment_rad * m.misalignment_rad;
  for (int k = 0; k < 3; ++k) r.correlated_rad2_s2[k] = bias_var + s2 * w2[k] + m2 * (w2_sum - w2[k]);
  return r;
}

// tau = cbrt(4 r_c / u^2) for a vector v_hat measured with per-sample sigma r_meas every
// dt_meas_s, clamped to [dt_s, max_s]; max_s when nothing correlated drifts.
constexpr double kMaxCorrelationHorizon_s = 60.0;
double correlation_horizon_s(const Vec3& v_hat, const Vec3& correlated_rad2_s2, double r_meas,
                             double dt_meas_s, double dt_s, double max_s = kMaxCorrelationHorizon_s);
// The same, started from `root`: the unclamped cube root this channel's last call left
// (0 for none; updated). Within 3e-5 of the new root, two Newton steps reach it (as close
// as the cold start's four); further off, the cold start.
namespace detail {

// a^(-1/3) for a > 0 without a library call or a division: a first guess from the
// exponent's bits (within 4 %), then four Newton steps y <- y (4 - a y^3) / 3 (each squares
// the relative error): a few ulp, where tau only sizes Q. Each step is grouped as
// (y / 3) (4 - (a y) y^2), whose three products run side by side: four dependent
// operations a step instead of six.
inline double inverse_cube_root(double a) {
  std::uint64_t bits;
  std::memcpy(&bits, &a, sizeof bits);
  bits = 0x553EF0FF289DD796ull - bits / 3;
  double y;
  std::memcpy(&y, &bits, sizeof y);
  for (int i = 0; i < 4; ++i) {
    const double ay = a * y, y2 = y * y, y_3 = y * (1.0 / 3.0);
    y = y_3 * (4.0 - ay * y2);
  }
  return y;
}

// a^(-1/3) from y = root when a y^3 is within 1e-4 of 1 (y within 3.4e-5 of the root: the
// first step leaves 2.3e-9, the second a few ulp); else the cold start. root <- the result.
inline double inverse_cube_root(double a, double& root) {
  double y = root;
  if (y > 0.0) {
    const double t = (a * y) * (y * y);
    if (std::abs(t - 1.0) < 1e-4) {
      y = y * (1.0 / 3.0) * (4.0 - t);
      const double ay = a * y, y2 = y * y, y_3 = y * (1.0 / 3.0);
      y = y_3 * (4.0 - ay * y2);
      root = y;
      return y;
    }
  }
  root = detail::inverse_cube_root(a);
  return root;
}

}  // namespace detail

inline double correlation_horizon_s(const Vec3& v, const Vec3& C, double r_meas, double dt_meas_s, double dt_s,
                                    double max_s, double& root) {
  // Drift speed per axis of v under a rate error of covariance diag(C): |[v x] e|^2 shared
  // by the two axes across v.
  const double c_sum = C.sum();
  if (!(c_sum > 0.0)) return max_s;  // nothing correlated (the common case: skip the cube root)
  const double u2 = (v.squaredNorm() * c_sum - v.cwiseAbs2().dot(C)) / 2.0;
  const double r_c = r_meas * r_meas * dt_meas_s;
  if (!(u2 > 0.0) || !(r_c > 0.0)) return max_s;
  return std::clamp(detail::inverse_cube_root(u2 / (4.0 * r_c), root), dt_s, max_s);
}

// Sigma: per-axis variance of one step's rotation-vector error (rad^2), diagonal.
inline Vec3 rotation_error_variance(const GyroErrorRates& rates, double dt_s, double tau_s) {
  return rates.white_rad2_s2 * (dt_s * dt_s) + rates.correlated_rad2_s2 * (tau_s * dt_s);
}

// Q = E[[v x] diag(sigma) [v x]^T] over v ~ N(v_hat, P_v).
inline Mat3 vector_process_noise(const Vec3& v, const Mat3& P, const Vec3& s) {
  // [v x] diag(s) [v x]^T, written out (symmetric), plus the expectation over the estimate's
  // error e ~ N(0, P) entry by entry (P symmetric): with S = diag(s),
  //   (tr P tr S - tr(P S)) E - tr(P) S - tr(S) P + P S + S P
  // is, off the diagonal (k the third index), -s_k P_ij, and on it
  //   tr P tr S - tr(P S) - tr(P) s_i - tr(S) P_ii + 2 s_i P_ii.
  const double x = v.x(), y = v.y(), z = v.z();
  const double trP = P(0, 0) + P(1, 1) + P(2, 2), trS = s[0] + s[1] + s[2];
  const double common = trP * trS - (P(0, 0) * s[0] + P(1, 1) * s[1] + P(2, 2) * s[2]);
  auto diag = [&](int i) { return common - trP * s[i] + (2.0 * s[i] - trS) * P(i, i); };
  Mat3 Q;
  Q(0, 0) = s[1] * z * z + s[2] * y * y + diag(0);
  Q(1, 1) = s[0] * z * z + s[2] * x * x + diag(1);
  Q(2, 2) = s[0] * y * y + s[1] * x * x + diag(2);
  Q(0, 1) = Q(1, 0) = -s[2] * (x * y + P(0, 1));
  Q(0, 2) = Q(2, 0) = -s[1] * (x * z + P(0, 2));
  Q(1, 2) = Q(2, 1) = -s[0] * (y * z + P(1, 2));
  return Q;
}

}  // namespace magcone
