// atan2 for error scoring, to within 1e-10 rad of std::atan2 (tests/unit/test_metrics.cpp):
//   t = min(|y|, |x|) / max(|y|, |x|) in [0, 1]; above tan(pi/8) atan t = pi/4 + atan u,
//   u = (t - 1) / (t + 1), so |u| <= tan(pi/8) and the odd Taylor series to u^21 leaves
//   |u|^23 / 23 < 7e-11; then the octant is restored from the signs and the swap.
// The replay scores every estimator at every truth sample (heading and inclination, ten
// angles a sample): glibc's atan2 was a sixth of its time.
#pragma once

#include <cmath>

#include "magcone/conventions.hpp"

namespace magcone {

inline double fast_atan2(double y, double x) {
  const double ay = std::abs(y), ax = std::abs(x);
  const bool swap = ay > ax;
  const double hi = swap ? ay : ax, lo = swap ? ax : ay;
  if (!(hi > 0.0)) return std::atan2(y, x);  // zero, NaN: the library's conventions
  if (std::isinf(hi)) return std::atan2(y, x);
  double t = lo / hi;
  double base = 0.0;
  if (t > 0.41421356237309503) {
    t = (t - 1.0) / (t + 1.0);
    base = 0.25 * kPi;
  }
  const double t2 = t * t;
  double p = 1.0 / 21.0;
  p = p * t2 - 1.0 / 19.0;
  p = p * t2 + 1.0 / 17.0;
  p = p * t2 - 1.0 / 15.0;
  p = p * t2 + 1.0 / 13.0;
  p = p * t2 - 1.0 / 11.0;
  p = p * t2 + 1.0 / 9.0;
  p = p * t2 - 1.0 / 7.0;
  p = p * t2 + 1.0 / 5.0;
  p = p * t2 - 1.0 / 3.0;
  p = p * t2 + 1.0;
  double a = base + t * p;          // atan(lo / hi) in [0, pi/4]
  if (swap) a = 0.5 * kPi - a;      // atan(|y| / |x|) in [0, pi/2]
  if (x < 0.0) a = kPi - a;
  return std::signbit(y) ? -a : a;
}

}  // namespace magcone
