// The uncertainty cone (paper's Fig. 1). A body-frame field reading m_body fixes only the
// angle between the nose x_body and the field: every attitude
//   C(beta) = Rot(t_nav, beta) * C_0,   C_0 m_hat = t_nav  (t_nav = unit field in nav),
// gives the same reading, so the nose n(beta) = C(beta) e_x sweeps a cone of axis t_nav and
// half-angle alpha = acos(m_hat_x). A known pitch (nose elevation, n_z = -sin(pitch))
// cuts the cone in at most two points: two candidate attitudes, each with its own heading
// and roll. The full gravity direction leaves one attitude (TRIAD: gravity exact, field in
// its vertical plane). Hard iron tilts m_body, which moves the cone and its cut points.
#pragma once

#include <array>
#include <vector>

#include "magcone/conventions.hpp"

namespace magcone {

struct UncertaintyCone {
  Vec3 axis_nav = Vec3::UnitX();   // unit field direction in nav (the cone's axis)
  double half_angle_rad = 0.0;     // angle between the nose and the field
  std::vector<double> beta_rad;    // sample parameters
  std::vector<Mat3> attitudes;     // C_nav_body at each sample; all reproduce the reading
  std::vector<Vec3> nose_nav;      // nose direction of each sample (on the cone)
};

// samples >= 1 attitudes evenly spaced in beta.
UncertaintyCone uncertainty_cone(const Vec3& field_body, const Vec3& field_nav, int samples);

// Rot(t_nav, beta) * C_0 for one beta.
Mat3 cone_attitude(const Vec3& field_body, const Vec3& field_nav, double beta_rad);

struct PitchCandidates {
  int count = 0;                    // 0 (pitch not reachable on this cone), 1 or 2
  std::array<double, 2> beta_rad{};
  std::array<Mat3, 2> C_nav_body{Mat3::Identity(), Mat3::Identity()};
  std::array<EulerZYX, 2> euler{};
};

PitchCandidates candidates_with_pitch(const Vec3& field_body, const Vec3& field_nav, double pitch_rad);

// The unique attitude once the gravity direction is known (TRIAD, gravity as primary).
Mat3 attitude_with_gravity(const Vec3& field_body, const Vec3& gravity_body, const Vec3& field_nav);

// Everything the 3D view needs from one reading: cone, pitch cut, unique attitude.
struct ConeAnalysis {
  UncertaintyCone cone;
  PitchCandidates candidates;
  Mat3 unique_C_nav_body = Mat3::Identity();
  EulerZYX unique_euler;
};

ConeAnalysis analyse_cone(const Vec3& field_body, const Vec3& gravity_body, const Vec3& field_nav, int samples);

}  // namespace magcone
