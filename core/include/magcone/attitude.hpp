// Attitude from the two body-frame vectors (paper's (1)-(3), restated in method.md):
//   pitch = atan2(-G_x, sqrt(G_y^2 + G_z^2)),  roll = atan2(G_y, G_z),
//   X_h = T_x cos(pitch) + T_y sin(roll) sin(pitch) + T_z cos(roll) sin(pitch),
//   Y_h = T_y cos(roll) - T_z sin(roll),
//   heading = atan2(-Y_h, X_h) + declination   (true heading, from true north).
// sin/cos of pitch and roll come from G directly, so the hot path has no sin/cos calls.
// The heading's own uncertainty from the covariances of T and of G (taken as independent:
// they come from different sensors, and their common gyro error, a rotation of both,
// moves the heading less than the two parts added, so the sum errs on the safe side):
//   sigma_psi^2 = J P_TT J^T + J_G P_GG J_G^T,
//   J = d(heading)/dT = (Y_h a - X_h b) / (X_h^2 + Y_h^2),
//   a = (cos(pitch), sin(roll) sin(pitch), cos(roll) sin(pitch)), b = (0, cos(roll), -sin(roll)),
//   J_G = d(heading)/dG = -(T . d / |G|) J,  d = G / |G| the down direction;
// while T's error along its own horizontal part reaches that part's length (3 sigma), the
// heading can be anything and sigma_psi is that of a uniform angle, pi / sqrt 3 (also its cap).
// (J_G: a tilt of the down direction by a small rotation eps, perpendicular to d, changes
// the heading as the opposite rotation of T would, and J is perpendicular to d.)
// The paper: the filter must not be used while it cannot separate T from dT; an invariant
// scheme is the fallback. So the fused heading is the filter's while the part of sigma_psi
// that comes from P_TT (what the filter adds; the tilt and the site's declination affect
// the uncompensated heading just as much) is under a threshold, else the uncompensated
// magnetometer's.
// The reported attitude is C_nav_body = Rz(heading) C_tilt_out. C_tilt_out = C_level =
// Ry(pitch) Rx(roll) of `tilt` unless the tilt is reported from another down direction d
// than the one that levels the field (report_tilt, GravityFilterSettings::tilt_lowpass_s):
// then C_tilt_out = R0 C_level with R0 the least rotation taking v = C_level d to e_z,
//   R0 = E + [k]x + [k]x^2 / (1 + v_z),  k = v x e_z  (horizontal),
// so C_tilt_out d = e_z and, since Rz(psi) R0 Rz(psi)^T is the least rotation for the
// attitude with heading psi, the heading is the levelled field's whatever psi is.
#pragma once

#include "magcone/conventions.hpp"

namespace magcone {

struct Tilt {
  double pitch_rad = 0.0, roll_rad = 0.0;
  double sin_pitch = 0.0, cos_pitch = 1.0, sin_roll = 0.0, cos_roll = 1.0;
};

Tilt tilt_from_gravity(const Vec3& gravity_body);
// The same without the two angles (pitch_rad, roll_rad stay 0): for rotations only.
Tilt tilt_sincos_from_gravity(const Vec3& gravity_body);

// Magnetic heading (from magnetic north) of a body-frame field reading levelled by the tilt.
double magnetic_heading(const Vec3& field_body, const Tilt& tilt);

// 1-sigma of magnetic_heading(field_body, tilt(gravity_body)) given the covariances of
// field_body and gravity_body (gravity_cov may be zero).
double heading_sigma(const Vec3& field_body, const Tilt& tilt, const Mat3& field_cov, const Vec3& gravity_body,
                     const Mat3& gravity_cov);

struct AttitudeEstimate {
  EulerZYX euler;                  // yaw is the true heading
  double heading_raw_rad = 0.0;    // same formula on the raw magnetometer (no hard-iron removal)
  double heading_sigma_rad = 0.0;        // the filter heading's 1-sigma: P_TT, P_GG and the site's declination sigma
  double heading_field_sigma_rad = 0.0;  // the part from P_TT alone (the fallback test)
  double heading_fallback_rad = 0.0;  // the fallback: heading_raw_rad, or the estimator's smoothed one
  double heading_fused_rad = 0.0;  // filter heading when trusted, else heading_fallback_rad
  bool fused_uses_filter = false;
  Tilt tilt;                       // the levelling tilt, from the gravity estimate G, with its sines and cosines
  Mat3 C_tilt_out = Mat3::Identity();  // the reported attitude is Rz(heading) C_tilt_out (see above)
  bool tilt_reported_apart = false;    // report_tilt gave C_tilt_out; euler is of Rz(yaw) C_tilt_out
};

// C_level = Ry(pitch) Rx(roll) from the tilt's sines and cosines.
Mat3 C_level_from(const Tilt& tilt);

// field_cov: covariance of field_body (P_TT); gravity_cov: of gravity_body;
// fallback_sigma_rad: trust threshold for heading_field_sigma_rad; declination_sigma_rad:
// the site's, added in quadrature to heading_sigma_rad.
AttitudeEstimate attitude_from_vectors(const Vec3& gravity_body, const Mat3& gravity_cov, const Vec3& field_body,
                                       const Mat3& field_cov, const Vec3& raw_mag_body, double declination_rad,
                                       double fallback_sigma_rad, double declination_sigma_rad = 0.0);

// Reports the tilt of down_body (a down direction in body axes, any length > 0) instead of
// the levelling one: C_tilt_out as above, euler.pitch, .roll from Rz(yaw) C_tilt_out (yaw
// and every heading stay those of the levelled field).
void report_tilt(AttitudeEstimate& a, const Vec3& down_body);

}  // namespace magcone
