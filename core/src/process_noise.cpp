// Q of a gyro-propagated body-frame vector from the gyro error model (process_noise.hpp; the
// per-step functions are inline there, so that both filters' predicts inline them).
#include "magcone/process_noise.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace magcone {

double correlation_horizon_s(const Vec3& v, const Vec3& C, double r_meas, double dt_meas_s, double dt_s,
                             double max_s) {
  double root = 0.0;
  return correlation_horizon_s(v, C, r_meas, dt_meas_s, dt_s, max_s, root);
}

}  // namespace magcone
