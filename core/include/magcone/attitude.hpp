// Attitude from the two body-frame vectors (paper's (1)-(3), restated in method.md):
//   pitch = atan2(-G_x, sqrt(G_y^2 + G_z^2)),  roll = atan2(G_y, G_z),
//   X_h = T_x cos(pitch) + T_y sin(roll) sin(pitch) + T_z cos(roll) sin(pitch),
//   Y_h = T_y cos(roll) - T_z sin(roll),
//   heading = atan2(-Y_h, X_h) + declination   (true heading, from true north).
// sin/cos of pitch and roll come from G directly, so the hot path has no sin/cos calls.
#pragma once

#include "magcone/conventions.hpp"

namespace magcone {

struct Tilt {
  double pitch_rad = 0.0, roll_rad = 0.0;
  double sin_pitch = 0.0, cos_pitch = 1.0, sin_roll = 0.0, cos_roll = 1.0;
};

Tilt tilt_from_gravity(const Vec3& gravity_body);

// Magnetic heading (from magnetic north) of a body-frame field reading levelled by the tilt.
double magnetic_heading(const Vec3& field_body, const Tilt& tilt);

struct AttitudeEstimate {
  EulerZYX euler;                  // yaw is the true heading
  double heading_raw_rad = 0.0;    // same formula on the raw magnetometer (no hard-iron removal)
};

AttitudeEstimate attitude_from_vectors(const Vec3& gravity_body, const Vec3& field_body,
                                       const Vec3& raw_mag_body, double declination_rad);

}  // namespace magcone
