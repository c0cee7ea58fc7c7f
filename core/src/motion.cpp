// Motion profiles: closed-form attitude and body rate for every segment type (motion.hpp).
#include "magcone/motion.hpp"

#include <algorithm>
#include <stdexcept>

namespace magcone {

Vec3 euler_rates_to_body_rate(const EulerZYX& e, const EulerZYX& r) {
  const SinCos pitch = sin_cos(e.pitch_rad), roll = sin_cos(e.roll_rad);
  const double sp = pitch.sin, cp = pitch.cos, sr = roll.sin, cr = roll.cos;
  return Vec3(r.roll_rad - r.yaw_rad * sp,
              r.pitch_rad * cr + r.yaw_rad * cp * sr,
              -r.pitch_rad * sr + r.yaw_rad * cp * cr);
}

namespace {

struct AngleLaw {
  double value, rate;
};

AngleLaw harmonic(const HarmonicAngle& h, double start_rad, double tau) {
  const double w = 2.0 * kPi * h.frequency_hz;
  const double ph = rad(h.phase_deg);
  const double amp = rad(h.amplitude_deg);
  const SinCos now = sin_cos(w * tau + ph);
  return {start_rad + rad(h.rate_deg_s) * tau + amp * (now.sin - std::sin(ph)), rad(h.rate_deg_s) + amp * w * now.cos};
}

}  // namespace

MotionProfile::MotionProfile(const MotionSettings& settings) : segments_(settings.segments) {
  if (segments_.empty()) throw std::invalid_argument("motion.segments: at least one segment is needed");
  for (auto& s : segments_) {
    if (s.type == SegmentType::kSpin || s.type == SegmentType::kTumble) {
      if (s.axis_body.norm() < 1e-12) throw std::invalid_argument("motion.segments: axis_body must not be zero");
      s.axis_body.normalize();
    }
    if (s.type == SegmentType::kTumble) {
      if (s.axis2_body.norm() < 1e-12) throw std::invalid_argument("motion.segments: axis2_body must not be zero");
      s.axis2_body.normalize();
    }
  }
  const Vec3& e0 = settings.initial_euler_deg;
  Mat3 C = C_nav_body_from_euler({rad(e0.x()), rad(e0.y()), rad(e0.z())});
  double t = 0.0;
  for (int k = 0; k < segment_count(); ++k) {
    starts_s_.push_back(t);
    start_C_.push_back(C);
    start_euler_.push_back(euler_from_C_nav_body(C));
    if (k + 1 < segment_count()) {
      C = in_segment(k, segments_[k].duration_s).C_nav_body;
      t += segments_[k].duration_s;
    }
  }
}

int MotionProfile::segment_index(double t_s) const {
  // Time mostly moves forward: the segment found last time, or the next, is checked first
  // (constant time per step however many segments); anything else is a binary search.
  const int n = segment_count();
  const int h = hint_;
  auto holds = [&](int k) { return (k == 0 || t_s >= starts_s_[k]) && (k + 1 == n || t_s < starts_s_[k + 1]); };
  if (holds(h)) return h;
  if (h + 1 < n && holds(h + 1)) return hint_ = h + 1;
  const auto it = std::upper_bound(starts_s_.begin() + 1, starts_s_.end(), t_s);
  return hint_ = static_cast<int>(it - starts_s_.begin()) - 1;
}

MotionState MotionProfile::at(double t_s) const {
  const int k = segment_index(t_s);
  return in_segment(k, t_s - starts_s_[k]);
}

MotionState MotionProfile::in_segment(int k, double tau) const {
  const MotionSegment& s = segments_[k];
  const Mat3& C0 = start_C_[k];
  MotionState m;
  switch (s.type) {
    case SegmentType::kStatic:
      m.C_nav_body = C0;
      break;
    case SegmentType::kSpin: {
      const double w = rad(s.rate_deg_s);
      m.C_nav_body = C0 * rotation_from_rotvec(s.axis_body * (w * tau));
      m.rate_body_rad_s = s.axis_body * w;
      break;
    }
    case SegmentType::kTumble: {
      const double w1 = rad(s.rate_deg_s), w2 = rad(s.rate2_deg_s);
      const Mat3 A = rotation_from_rotvec(s.axis_body * (w1 * tau));
      const Mat3 B = rotation_from_rotvec(s.axis2_body * (w2 * tau));
      m.C_nav_body = C0 * A * B;
      m.rate_body_rad_s = B.transpose() * (s.axis_body * w1) + s.axis2_body * w2;
      break;
    }
    case SegmentType::kHarmonic: {
      const EulerZYX& e0 = start_euler_[k];
      const AngleLaw y = harmonic(s.yaw, e0.yaw_rad, tau);
      const AngleLaw p = harmonic(s.pitch, e0.pitch_rad, tau);
      const AngleLaw r = harmonic(s.roll, e0.roll_rad, tau);
      const EulerZYX e{y.value, p.value, r.value};
      m.C_nav_body = C_nav_body_from_euler(e);
      m.rate_body_rad_s = euler_rates_to_body_rate(e, {y.rate, p.rate, r.rate});
      break;
    }
  }
  return m;
}

}  // namespace magcone
