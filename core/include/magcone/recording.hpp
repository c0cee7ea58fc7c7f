// A sensor recording in the core's convention, whatever file it came from:
//   imu:   t_s, gyro_body_rad_s (FRD), accel_body_m_s2 (specific force, FRD; -G_body at rest)
//   mag:   t_s, mag_body_uT (FRD), only new magnetometer samples (held repeats removed)
//   truth: t_s, C_nav_body (NED), valid = false where the reference was lost, movement =
//          the log's own motion-phase flag where it has one (has_movement)
// Times strictly increase within each stream. The file formats and their axis, sign and
// unit mappings live in core/io (recording_io.hpp).
#pragma once

#include <string>
#include <vector>

#include "magcone/conventions.hpp"

namespace magcone {

struct ImuRecord {
  double t_s = 0.0;
  Vec3 gyro_body_rad_s = Vec3::Zero();
  Vec3 accel_body_m_s2 = Vec3::Zero();
};

struct MagRecord {
  double t_s = 0.0;
  Vec3 mag_body_uT = Vec3::Zero();
};

struct TruthRecord {
  double t_s = 0.0;
  Mat3 C_nav_body = Mat3::Identity();
  bool valid = false;
  bool movement = false;  // the log's motion-phase flag (BROAD's movement == 1)
};

struct Recording {
  std::string source;                 // file name(s), for messages and reports
  std::string format;                 // broad, sunsided, xio, generic
  std::vector<ImuRecord> imu;
  std::vector<MagRecord> mag;
  std::vector<TruthRecord> truth;     // empty when the recording has no reference
  bool has_movement = false;          // the log marks its motion phase (truth[i].movement)
  std::size_t mag_repeats_dropped = 0;  // held magnetometer values that were not new samples
};

}  // namespace magcone
