// atan2 without the library call, to within 4e-16 rad of std::atan2 (test_metrics.cpp):
//   t = min(|y|, |x|) / max(|y|, |x|) in [0, 1]; above 0.66, atan t = pi/4 + atan u with
//   u = (t - 1) / (t + 1), so |u| <= 0.66; atan u = u + u z P(z) / Q(z), z = u^2, with
//   Cephes' rational minimax coefficients (atan.c, S. L. Moshier: relative error 1e-16 on
//   that range); then the octant from the swap and the signs.
// The replay scores every estimator at every truth sample and the lab levels two fields a
// step: glibc's atan2 (which rounds correctly, at several times the cost) was a sixth of
// the replay's time.
#pragma once

#include <cmath>

#include "magcone/conventions.hpp"

namespace magcone {

inline double fast_atan2(double y, double x) {
  const double ay = std::abs(y), ax = std::abs(x);
  const bool swap = ay > ax;
  const double hi = swap ? ay : ax, lo = swap ? ax : ay;
  if (!(hi > 0.0) || std::isinf(hi)) return std::atan2(y, x);  // zero, NaN, infinity: the library's conventions
  double t = lo / hi;
  double base = 0.0, more = 0.0;
  if (t > 0.66) {
    t = (t - 1.0) / (t + 1.0);
    base = 0.25 * kPi;
    more = 0.5 * 6.123233995736765886130e-17;  // pi/4 - double(pi/4)
  }
  const double z = t * t;
  const double p = (((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z - 7.500855792314704667340e1) * z -
                    1.228866684490136173410e2) * z - 6.485021904942025371773e1;
  const double q = ((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z + 4.328810604912902668951e2) * z +
                    4.853903996359136964868e2) * z + 1.945506571482613964425e2;
  double a = base + (t + (t * z * p / q + more));  // atan(lo / hi) in [0, pi/4]
  if (swap) a = 0.5 * kPi - a;                     // atan(|y| / |x|) in [0, pi/2]
  if (x < 0.0) a = kPi - a;
  return std::signbit(y) ? -a : a;
}

}  // namespace magcone
