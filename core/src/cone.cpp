// Uncertainty cone, pitch cut and TRIAD attitude (cone.hpp).
#include "magcone/cone.hpp"

#include "magcone/attitude.hpp"

namespace magcone {

namespace {

// The smallest rotation taking m_hat to t_hat: about n = m x t by the angle between them.
// (Eigen's Quaterniond::FromTwoVectors loses ~eps / (1 + m.t) as the two approach opposite,
// up to 1e-3 off orthonormal, and its exactly-opposite branch is off by the residual angle.)
// Here the axis is made exactly normal to m_hat; its direction error (~eps / |m x t|) enters
// R m_hat multiplied by sin(angle) = |m x t|, so R m_hat = t_hat to round-off at any angle.
Mat3 base_attitude(const Vec3& m_hat, const Vec3& t_hat) {
  const Vec3 cross = m_hat.cross(t_hat);
  Vec3 axis = cross - m_hat * m_hat.dot(cross);
  axis = axis.norm() > 0.0 ? axis.normalized() : m_hat.unitOrthogonal();
  return rotation_from_rotvec(axis * std::atan2(cross.norm(), m_hat.dot(t_hat)));
}

}  // namespace

Mat3 cone_attitude(const Vec3& field_body, const Vec3& field_nav, double beta_rad) {
  const Vec3 t_hat = field_nav.normalized();
  return Eigen::AngleAxisd(beta_rad, t_hat).toRotationMatrix() * base_attitude(field_body.normalized(), t_hat);
}

UncertaintyCone uncertainty_cone(const Vec3& field_body, const Vec3& field_nav, int samples) {
  UncertaintyCone c;
  const Vec3 m_hat = field_body.normalized();
  c.axis_nav = field_nav.normalized();
  c.half_angle_rad = std::acos(std::max(-1.0, std::min(1.0, m_hat.x())));
  const Mat3 C0 = base_attitude(m_hat, c.axis_nav);
  for (int i = 0; i < samples; ++i) {
    const double beta = 2.0 * kPi * i / samples;
    const Mat3 C = Eigen::AngleAxisd(beta, c.axis_nav).toRotationMatrix() * C0;
    c.beta_rad.push_back(beta);
    c.attitudes.push_back(C);
    c.nose_nav.push_back(C.col(0));
  }
  return c;
}

PitchCandidates candidates_with_pitch(const Vec3& field_body, const Vec3& field_nav, double pitch_rad) {
  // n(beta) = n0 cos(beta) + (t x n0) sin(beta) + t (t . n0)(1 - cos(beta)); solve
  // n_z(beta) = a cos(beta) + b sin(beta) + c = -sin(pitch).
  const Vec3 t = field_nav.normalized();
  const Mat3 C0 = base_attitude(field_body.normalized(), t);
  const Vec3 n0 = C0.col(0);
  const double a = n0.z() - t.z() * t.dot(n0);
  const double b = t.cross(n0).z();
  const double c = t.z() * t.dot(n0);
  const double d = -std::sin(pitch_rad) - c;
  const double r = std::hypot(a, b);
  PitchCandidates out;
  if (r < 1e-12 || std::abs(d) > r) return out;
  const double phi0 = std::atan2(b, a);
  const double delta = std::acos(std::max(-1.0, std::min(1.0, d / r)));
  const double betas[2] = {phi0 + delta, phi0 - delta};
  out.count = delta < 1e-12 ? 1 : 2;
  for (int i = 0; i < out.count; ++i) {
    out.beta_rad[i] = wrap_pi(betas[i]);
    out.C_nav_body[i] = Eigen::AngleAxisd(out.beta_rad[i], t).toRotationMatrix() * C0;
    out.euler[i] = euler_from_C_nav_body(out.C_nav_body[i]);
  }
  return out;
}

Mat3 attitude_with_gravity(const Vec3& field_body, const Vec3& gravity_body, const Vec3& field_nav) {
  const Vec3 b1 = gravity_body.normalized();
  const Vec3 b2 = b1.cross(field_body).normalized();
  const Vec3 b3 = b1.cross(b2);
  const Vec3 n1 = Vec3::UnitZ();
  const Vec3 n2 = n1.cross(field_nav).normalized();
  const Vec3 n3 = n1.cross(n2);
  Mat3 B, N;
  B << b1, b2, b3;
  N << n1, n2, n3;
  return N * B.transpose();
}

ConeAnalysis analyse_cone(const Vec3& field_body, const Vec3& gravity_body, const Vec3& field_nav, int samples) {
  ConeAnalysis a;
  a.cone = uncertainty_cone(field_body, field_nav, samples);
  a.candidates = candidates_with_pitch(field_body, field_nav, tilt_from_gravity(gravity_body).pitch_rad);
  a.unique_C_nav_body = attitude_with_gravity(field_body, gravity_body, field_nav);
  a.unique_euler = euler_from_C_nav_body(a.unique_C_nav_body);
  return a;
}

}  // namespace magcone
