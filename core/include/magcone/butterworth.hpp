// Second-order Butterworth low-pass by the bilinear transform (VQF's filterCoeffs), for a
// time constant tau (cut-off f_c = sqrt(2) / (2 pi tau)) at the sample interval dt, a0 = 1:
//   C = tan(pi f_c dt),  D = C^2 + sqrt(2) C + 1,
//   b0 = b2 = C^2 / D,  b1 = 2 b0,  a1 = 2 (C^2 - 1) / D,  a2 = (1 - sqrt(2) C + C^2) / D;
// one sample in transposed direct form II (scipy.signal.lfilter), delays z0, z1:
//   y = b0 x + z0,  z0 <- b1 x - a1 y + z1,  z1 <- b2 x - a2 y.
// Shared by VQF's low-passes (vqf.cpp) and the gravity channel's reported tilt.
#pragma once

#include <cmath>

#include "magcone/conventions.hpp"

namespace magcone {

struct Butterworth2 {
  double b0 = 0.0, b1 = 0.0, b2 = 0.0, a1 = 0.0, a2 = 0.0;

  Butterworth2() = default;
  Butterworth2(double tau_s, double dt_s) {
    const double fc = (std::sqrt(2.0) / (2.0 * kPi)) / tau_s;
    const double C = std::tan(kPi * fc * dt_s);
    const double D = C * C + std::sqrt(2.0) * C + 1.0;
    b0 = C * C / D;
    b1 = 2.0 * b0;
    b2 = b0;
    a1 = 2.0 * (C * C - 1.0) / D;
    a2 = (1.0 - std::sqrt(2.0) * C + C * C) / D;
  }
  // The delays of the steady state for a constant input x (scipy's lfilter_zi).
  template <class T>
  void steady_state(const T& x, T& z0, T& z1) const {
    z0 = x * (1.0 - b0);
    z1 = x * (b2 - a2);
  }
  // One sample: the output, the delays moved on.
  template <class T>
  T step(const T& x, T& z0, T& z1) const {
    const T y = b0 * x + z0;
    z0 = b1 * x - a1 * y + z1;
    z1 = b2 * x - a2 * y;
    return y;
  }
};

}  // namespace magcone
