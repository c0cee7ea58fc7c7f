// 3x3 products written out entry by entry, each summed in the order Eigen 3.4's fixed-size
// product sums it on SSE2 where the code had it (rows 0-1 as one two-lane vector:
// (a0 + a1) + a2; row 2 coefficient-wise: a0 + (a1 + a2)), so the results are Eigen's bit
// for bit (test_conventions.cpp checks it). Why: Eigen stores a 3x3 result as two-lane
// vectors and single lanes, and the next product's vector loads straddle those stores,
// which stalls store forwarding at every step of the predictions.
#pragma once

#include "magcone/conventions.hpp"

namespace magcone {

// a * b, as (a * b).eval().
inline Mat3 mul3(const Mat3& a, const Mat3& b) {
  Mat3 r;
  for (int j = 0; j < 3; ++j) {
    const double b0 = b(0, j), b1 = b(1, j), b2 = b(2, j);
    r(0, j) = (a(0, 0) * b0 + a(0, 1) * b1) + a(0, 2) * b2;
    r(1, j) = (a(1, 0) * b0 + a(1, 1) * b1) + a(1, 2) * b2;
    r(2, j) = a(2, 0) * b0 + (a(2, 1) * b1 + a(2, 2) * b2);
  }
  return r;
}

// a * v, as (a * v).eval().
inline Vec3 mul3(const Mat3& a, const Vec3& v) {
  const double v0 = v(0), v1 = v(1), v2 = v(2);
  return Vec3((a(0, 0) * v0 + a(0, 1) * v1) + a(0, 2) * v2, (a(1, 0) * v0 + a(1, 1) * v1) + a(1, 2) * v2,
              a(2, 0) * v0 + (a(2, 1) * v1 + a(2, 2) * v2));
}

// (p + p^T) / 2 + q entry by entry, as 0.5 * (p + p.transpose()) + q.
inline Mat3 symmetrised_plus(const Mat3& p, const Mat3& q) {
  Mat3 r;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) r(i, j) = 0.5 * (p(i, j) + p(j, i)) + q(i, j);
  return r;
}

// a * p * a^T, as const Mat3 r = a * p * a.transpose() (both products as above).
inline Mat3 mul3_a_p_at(const Mat3& a, const Mat3& p) { return mul3(mul3(a, p), Mat3(a.transpose())); }

}  // namespace magcone
