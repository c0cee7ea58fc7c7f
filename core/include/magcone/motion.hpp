// True motion: attitude C_nav_body(t) and body rate w_body(t) from MotionSettings.
// Segment k starts at t_k with attitude C_k (the end of segment k-1) and, for tau = t - t_k:
//   static:   C(t) = C_k,                              w = 0
//   spin:     C(t) = C_k exp([a x] w tau),             w = w a
//   tumble:   C(t) = C_k exp([a1 x] w1 tau) exp([a2 x] w2 tau),
//             w = exp([a2 x] w2 tau)^T w1 a1 + w2 a2   (the axis of w keeps changing)
//   harmonic: Euler(t) = Euler(C_k) + rate tau + A (sin(2 pi f tau + phase) - sin(phase)),
//             w from the ZYX kinematics (euler_rates_to_body_rate).
#pragma once

#include <vector>

#include "magcone/conventions.hpp"
#include "magcone/settings.hpp"

namespace magcone {

struct MotionState {
  Mat3 C_nav_body = Mat3::Identity();
  Vec3 rate_body_rad_s = Vec3::Zero();
};

// Body rate from Euler angles and their rates (ZYX):
//   w_x = roll' - yaw' sin(pitch)
//   w_y = pitch' cos(roll) + yaw' cos(pitch) sin(roll)
//   w_z = -pitch' sin(roll) + yaw' cos(pitch) cos(roll)
Vec3 euler_rates_to_body_rate(const EulerZYX& e, const EulerZYX& e_rate);

class MotionProfile {
 public:
  explicit MotionProfile(const MotionSettings& settings);

  MotionState at(double t_s) const;

  // Index of the segment active at t_s (the last one runs on forever), in constant time when
  // t_s is in the segment of the previous call or the next one, else in log(segments).
  int segment_index(double t_s) const;
  double segment_start_s(int index) const { return starts_s_[index]; }
  int segment_count() const { return static_cast<int>(segments_.size()); }
  const MotionSegment& segment(int index) const { return segments_[index]; }

 private:
  MotionState in_segment(int index, double tau_s) const;

  std::vector<MotionSegment> segments_;  // axes already normalised
  std::vector<double> starts_s_;
  std::vector<Mat3> start_C_;
  std::vector<EulerZYX> start_euler_;
  mutable int hint_ = 0;  // the segment of the last lookup: a cache, not state
};

}  // namespace magcone
