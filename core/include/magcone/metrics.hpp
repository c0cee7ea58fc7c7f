// Error metrics against truth:
//   heading error = rotation about the nav down axis contained in C_est C_true^T (its twist
//   in a swing-twist split: equal to yaw_est - yaw_true when the tilts agree, and defined at
//   any pitch); pitch and roll errors are Euler differences (wrapped); tilt error is the
//   angle between estimated and true gravity; NEES = e^T P^-1 e for e = x_est - x_true.
// RMS over a window and the convergence time (after which |heading error| stays below a
// threshold) are accumulated online, so a run of any length needs no stored history.
#pragma once

#include <cstddef>
#include <limits>

#include "magcone/conventions.hpp"
#include "magcone/mag_filter.hpp"

namespace magcone {

struct AttitudeErrors {
  double heading_rad = 0.0;
  double heading_raw_rad = 0.0;  // uncompensated magnetometer heading, same tilt
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
  double tilt_rad = 0.0;
};

double heading_error(const EulerZYX& est, const Mat3& C_nav_body_true);

AttitudeErrors attitude_errors(const EulerZYX& est, double heading_raw_rad, const Vec3& gravity_est_body,
                               const Mat3& C_nav_body_true);

// e^T P^-1 e; NaN when P is not positive definite.
double nees(const StateVec& error, const StateMat& P);

class RunningRms {
 public:
  void add(double v) {
    sum_sq_ += v * v;
    ++n_;
  }
  double rms() const { return n_ ? std::sqrt(sum_sq_ / static_cast<double>(n_)) : std::numeric_limits<double>::quiet_NaN(); }
  std::size_t count() const { return n_; }

 private:
  double sum_sq_ = 0.0;
  std::size_t n_ = 0;
};

class RunningMean {
 public:
  void add(double v) {
    sum_ += v;
    ++n_;
  }
  double mean() const { return n_ ? sum_ / static_cast<double>(n_) : std::numeric_limits<double>::quiet_NaN(); }
  std::size_t count() const { return n_; }

 private:
  double sum_ = 0.0;
  std::size_t n_ = 0;
};

// Time from which |error| stayed below the threshold up to the last sample.
class ConvergenceTracker {
 public:
  explicit ConvergenceTracker(double threshold) : threshold_(threshold) {}
  void add(double t_s, double abs_error) {
    if (!(abs_error < threshold_)) {
      converged_from_s_ = std::numeric_limits<double>::quiet_NaN();
      pending_ = true;
    } else if (pending_ || n_ == 0) {
      converged_from_s_ = t_s;
      pending_ = false;
    }
    ++n_;
  }
  bool converged() const { return n_ > 0 && !std::isnan(converged_from_s_); }
  double time_s() const { return converged_from_s_; }

 private:
  double threshold_;
  double converged_from_s_ = std::numeric_limits<double>::quiet_NaN();
  bool pending_ = false;
  std::size_t n_ = 0;
};

}  // namespace magcone
