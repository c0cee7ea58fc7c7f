// Conventions used everywhere in magcone (stated once, here):
//   navigation frame "nav" = NED (x north, y east, z down);
//   body frame "body"      = FRD (x forward/nose, y right wing, z down);
//   attitude C_nav_body rotates body vectors into nav: v_nav = C_nav_body * v_body;
//   Euler angles ZYX: C_nav_body = Rz(yaw) * Ry(pitch) * Rx(roll), yaw = heading from north
//   towards east, pitch positive nose up, roll positive right wing down.
//   Units: magnetic field in microtesla (uT), angles in radians unless a name ends in _deg,
//   rates in rad/s, time in seconds, specific force and gravity in m/s^2.
//   Gravity in body axes G_body = C_nav_body^T * (0, 0, g); an accelerometer measures the
//   specific force f_body = -G_body at rest.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>

namespace magcone {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;
constexpr double kRadPerDeg = kPi / 180.0;
constexpr double kStandardGravity_m_s2 = 9.80665;

inline double deg(double rad) { return rad * kDegPerRad; }
inline double rad(double deg_value) { return deg_value * kRadPerDeg; }

// sin and cos of one angle. GCC turns std::sin and std::cos of one argument into one sincos
// call by itself; Clang for Wasm does not, and there musl's sincos (bit for bit its sin and
// cos) reduces the argument once for both.
struct SinCos {
  double sin, cos;
};
inline SinCos sin_cos(double angle_rad) {
#ifdef __EMSCRIPTEN__
  SinCos r;
  ::sincos(angle_rad, &r.sin, &r.cos);
  return r;
#else
  return {std::sin(angle_rad), std::cos(angle_rad)};
#endif
}

// Wraps an angle to (-pi, pi]. Angles within one turn of the range (sums of atan2 results,
// the common case) take two compares instead of a remainder() call.
inline double wrap_pi(double angle_rad) {
  double a = angle_rad;
  if (a > 3.0 * kPi || a < -3.0 * kPi) a = std::remainder(a, 2.0 * kPi);
  if (a > kPi) a -= 2.0 * kPi;
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

// Euler angles, ZYX order, radians.
struct EulerZYX {
  double yaw_rad = 0.0;
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
};

// [v x]: the matrix with skew(v) * u == v.cross(u).
inline Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

// Inverse of a symmetric 3x3 matrix by its adjugate: one division and no square roots,
// where a Cholesky factor would chain three of each. Innovation covariances S >= R = r^2 E
// keep it well posed.
inline Mat3 symmetric_inverse3(const Mat3& S) {
  const double c00 = S(1, 1) * S(2, 2) - S(1, 2) * S(1, 2);
  const double c01 = S(0, 2) * S(1, 2) - S(0, 1) * S(2, 2);
  const double c02 = S(0, 1) * S(1, 2) - S(0, 2) * S(1, 1);
  const double c11 = S(0, 0) * S(2, 2) - S(0, 2) * S(0, 2);
  const double c12 = S(0, 1) * S(0, 2) - S(0, 0) * S(1, 2);
  const double c22 = S(0, 0) * S(1, 1) - S(0, 1) * S(0, 1);
  const double inv_det = 1.0 / (S(0, 0) * c00 + S(0, 1) * c01 + S(0, 2) * c02);
  // Entry by entry: scalar stores read back as one vector stall the pipeline's store
  // forwarding (the same products as scaling the adjugate as a whole).
  const double i00 = c00 * inv_det, i01 = c01 * inv_det, i02 = c02 * inv_det;
  const double i11 = c11 * inv_det, i12 = c12 * inv_det, i22 = c22 * inv_det;
  Mat3 inv;
  inv << i00, i01, i02, i01, i11, i12, i02, i12, i22;
  return inv;
}

// Rotation by angle |rotvec| about rotvec (Rodrigues), exact for any angle:
//   R = E + a [v x] + b [v x]^2,  a = sin(t)/t, b = (1 - cos(t))/t^2,  t = |v|,
// with [v x]^2 = v v^T - t^2 E. Below t = 0.05 rad (every step of a gyro at 100 Hz under
// 2.9 rad/s) a and b come from their Taylor series, whose truncation error there is under
// 1e-20: no sin/cos on the hot path, and no division (each series term's constant is a
// product by its reciprocal, a few cycles where a division takes fifteen).
inline Mat3 rotation_from_rotvec(const Vec3& rotvec) {
  const double t2 = rotvec.squaredNorm();
  double a, b;
  if (t2 < 0.05 * 0.05) {
    a = 1.0 - t2 * (1.0 / 6.0) * (1.0 - t2 * (1.0 / 20.0) * (1.0 - t2 * (1.0 / 42.0) * (1.0 - t2 * (1.0 / 72.0))));
    b = 0.5 * (1.0 - t2 * (1.0 / 12.0) * (1.0 - t2 * (1.0 / 30.0) * (1.0 - t2 * (1.0 / 56.0) * (1.0 - t2 * (1.0 / 90.0)))));
  } else {
    const double t = std::sqrt(t2);
    const SinCos sc = sin_cos(t);
    a = sc.sin / t;
    b = (1.0 - sc.cos) / t2;
  }
  const double x = rotvec.x(), y = rotvec.y(), z = rotvec.z();
  Mat3 R;
  R << 1.0 - b * (y * y + z * z), b * x * y - a * z, b * x * z + a * y,
       b * x * y + a * z, 1.0 - b * (x * x + z * z), b * y * z - a * x,
       b * x * z - a * y, b * y * z + a * x, 1.0 - b * (x * x + y * y);
  return R;
}

// Unit quaternion of the same rotation, q = (cos(t/2), sin(t/2) v / t). Below t = 0.05 rad
// cos(t/2) and sin(t/2)/t come from their series (error under 1e-17): no sin/cos per step.
inline Eigen::Quaterniond quaternion_from_rotvec(const Vec3& v) {
  const double t2 = v.squaredNorm();
  double c, s;  // cos(t/2), sin(t/2) / t
  if (t2 < 0.05 * 0.05) {
    c = 1.0 - t2 * 0.125 * (1.0 - t2 * (1.0 / 48.0) * (1.0 - t2 * (1.0 / 120.0)));
    s = 0.5 * (1.0 - t2 * (1.0 / 24.0) * (1.0 - t2 * (1.0 / 80.0) * (1.0 - t2 * (1.0 / 168.0))));
  } else {
    const double t = std::sqrt(t2);
    const SinCos sc = sin_cos(0.5 * t);
    c = sc.cos;
    s = sc.sin / t;
  }
  return Eigen::Quaterniond(c, s * v.x(), s * v.y(), s * v.z());
}

// Inverse of rotation_from_rotvec for a proper rotation matrix (angle in [0, pi]).
inline Vec3 rotvec_from_rotation(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

inline Mat3 C_nav_body_from_euler(const EulerZYX& e) {
  const SinCos y = sin_cos(e.yaw_rad), p = sin_cos(e.pitch_rad), r = sin_cos(e.roll_rad);
  const double cy = y.cos, sy = y.sin, cp = p.cos, sp = p.sin, cr = r.cos, sr = r.sin;
  Mat3 C;
  C << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
       sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
       -sp, cp * sr, cp * cr;
  return C;
}

inline EulerZYX euler_from_C_nav_body(const Mat3& C) {
  EulerZYX e;
  e.pitch_rad = std::asin(std::max(-1.0, std::min(1.0, -C(2, 0))));
  e.roll_rad = std::atan2(C(2, 1), C(2, 2));
  e.yaw_rad = std::atan2(C(1, 0), C(0, 0));
  return e;
}

// Field vector in nav (NED) from magnitude, inclination (dip, positive down) and declination
// (positive east of true north).
inline Vec3 field_nav_from_angles(double magnitude_uT, double inclination_rad, double declination_rad) {
  const SinCos i = sin_cos(inclination_rad), d = sin_cos(declination_rad);
  const double h = magnitude_uT * i.cos;
  return Vec3(h * d.cos, h * d.sin, magnitude_uT * i.sin);
}

// Rotation angle about the nav down axis contained in C_err (its "twist" about z_nav in a
// swing-twist split), in (-pi, pi]. For C_err = C_est * C_true^T this is the heading error.
inline double twist_about_nav_down(const Mat3& C_err) {
  const Eigen::Quaterniond q(C_err);
  return wrap_pi(2.0 * std::atan2(q.z(), q.w()));
}

// Angle between two non-zero vectors, in [0, pi].
inline double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace magcone
