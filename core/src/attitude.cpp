// Tilt-compensated heading and pitch/roll from gravity (attitude.hpp).
#include "magcone/attitude.hpp"

#include "magcone/fast_atan2.hpp"

namespace magcone {

Tilt tilt_sincos_from_gravity(const Vec3& G) {
  Tilt t;
  const double yz = std::sqrt(G.y() * G.y() + G.z() * G.z());
  const double n = std::sqrt(yz * yz + G.x() * G.x());
  if (n > 0.0) {
    t.sin_pitch = -G.x() / n;
    t.cos_pitch = yz / n;
  }
  if (yz > 0.0) {
    t.sin_roll = G.y() / yz;
    t.cos_roll = G.z() / yz;
  }
  return t;
}

Tilt tilt_from_gravity(const Vec3& G) {
  Tilt t = tilt_sincos_from_gravity(G);
  t.pitch_rad = fast_atan2(-G.x(), std::sqrt(G.y() * G.y() + G.z() * G.z()));
  t.roll_rad = fast_atan2(G.y(), G.z());
  return t;
}

double magnetic_heading(const Vec3& T, const Tilt& t) {
  const double X_h = T.x() * t.cos_pitch + T.y() * t.sin_roll * t.sin_pitch + T.z() * t.cos_roll * t.sin_pitch;
  const double Y_h = T.y() * t.cos_roll - T.z() * t.sin_roll;
  return fast_atan2(-Y_h, X_h);
}

namespace {

struct HeadingSigmas {
  double field_rad;  // from T's covariance alone
  double total_rad;  // and the tilt's
};

HeadingSigmas heading_sigmas(const Vec3& T, const Tilt& t, const Mat3& cov, const Vec3& G, const Mat3& G_cov) {
  const double uniform = kPi / std::sqrt(3.0);
  const Vec3 a(t.cos_pitch, t.sin_roll * t.sin_pitch, t.cos_roll * t.sin_pitch);
  const Vec3 b(0.0, t.cos_roll, -t.sin_roll);
  const double X_h = a.dot(T), Y_h = b.dot(T);
  const double h2 = X_h * X_h + Y_h * Y_h;
  if (!(h2 > 0.0)) return {uniform, uniform};
  const Vec3 J = (Y_h * a - X_h * b) / h2;
  // Linear only while the horizontal field is known to better than its own length: with an
  // error along T_h as large as |T_h| the horizontal part can vanish or flip, and the heading
  // is anywhere (1-sigma of a uniform angle, pi / sqrt 3).
  const Vec3 radial = (X_h * a + Y_h * b) / std::sqrt(h2);
  if (9.0 * std::max(0.0, radial.dot(cov * radial)) >= h2) return {uniform, uniform};
  const double var_field = std::max(0.0, J.dot(cov * J));
  double var_tilt = 0.0;
  const double g2 = G.squaredNorm();
  if (g2 > 0.0) {
    // d = G/|G|: J_G = -(T . d / |G|) J, so its variance is (T . G / |G|^2)^2 J^T P_GG J.
    const double k = T.dot(G) / g2;
    var_tilt = k * k * std::max(0.0, J.dot(G_cov * J));
  }
  return {std::min(uniform, std::sqrt(var_field)), std::min(uniform, std::sqrt(var_field + var_tilt))};
}

}  // namespace

double heading_sigma(const Vec3& T, const Tilt& t, const Mat3& cov, const Vec3& G, const Mat3& G_cov) {
  return heading_sigmas(T, t, cov, G, G_cov).total_rad;
}

Mat3 C_level_from(const Tilt& t) {
  Mat3 C;
  C << t.cos_pitch, t.sin_pitch * t.sin_roll, t.sin_pitch * t.cos_roll,
       0.0, t.cos_roll, -t.sin_roll,
       -t.sin_pitch, t.cos_pitch * t.sin_roll, t.cos_pitch * t.cos_roll;
  return C;
}

void report_tilt(AttitudeEstimate& a, const Vec3& down_body) {
  const double n = down_body.norm();
  if (!(n > 0.0)) return;
  const Mat3 C_level = C_level_from(a.tilt);
  const Vec3 v = C_level * (down_body / n);
  // k = v x e_z = (v_y, -v_x, 0); for v near -e_z (upside down against G) no least rotation
  // is defined: keep the levelling tilt.
  const double c = 1.0 + v.z();
  if (!(c > 1e-9)) return;
  // E + [k]x + [k]x^2 / c written out ([k]x^2's last diagonal entry is -(1 - v_z^2), so
  // that of R0 is v_z).
  const double x = v.x(), y = v.y(), xy = -x * y / c;
  Mat3 R0;
  R0 << 1.0 - x * x / c, xy, -x,
        xy, 1.0 - y * y / c, -y,
        x, y, v.z();
  a.C_tilt_out = R0 * C_level;
  a.tilt_reported_apart = true;
  // Rows of Rz(yaw) C_tilt_out: its third row is C_tilt_out's, so pitch and roll are read off
  // it directly; yaw is the field's heading by construction.
  const Mat3& T = a.C_tilt_out;
  const double s = std::max(-1.0, std::min(1.0, -T(2, 0)));
  a.euler.pitch_rad = fast_atan2(s, std::sqrt(1.0 - s * s));
  a.euler.roll_rad = fast_atan2(T(2, 1), T(2, 2));
}

AttitudeEstimate attitude_from_vectors(const Vec3& gravity_body, const Mat3& gravity_cov, const Vec3& field_body,
                                       const Mat3& field_cov, const Vec3& raw_mag_body, double declination_rad,
                                       double fallback_sigma_rad, double declination_sigma_rad) {
  const Tilt t = tilt_from_gravity(gravity_body);
  AttitudeEstimate a;
  a.tilt = t;
  a.C_tilt_out = C_level_from(t);
  a.euler.pitch_rad = t.pitch_rad;
  a.euler.roll_rad = t.roll_rad;
  a.euler.yaw_rad = wrap_pi(magnetic_heading(field_body, t) + declination_rad);
  a.heading_raw_rad = wrap_pi(magnetic_heading(raw_mag_body, t) + declination_rad);
  const HeadingSigmas sig = heading_sigmas(field_body, t, field_cov, gravity_body, gravity_cov);
  a.heading_field_sigma_rad = sig.field_rad;
  a.heading_sigma_rad = declination_sigma_rad > 0.0
                            ? std::sqrt(sig.total_rad * sig.total_rad + declination_sigma_rad * declination_sigma_rad)
                            : sig.total_rad;
  a.fused_uses_filter = a.heading_field_sigma_rad <= fallback_sigma_rad;
  a.heading_fallback_rad = a.heading_raw_rad;
  a.heading_fused_rad = a.fused_uses_filter ? a.euler.yaw_rad : a.heading_raw_rad;
  return a;
}

}  // namespace magcone
