// Test fixture: a simulated run of a preset written as a generic-format recording (the
// core's convention, README "Recordings"), for the lab's replay tests.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "magcone/lab/lab.hpp"
#include "magcone/lab/presets.hpp"
#include "magcone/simulation.hpp"

namespace magcone::test {

namespace fs = std::filesystem;

inline fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("magcone-lab-rec-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// A simulated run of a preset written as a generic CSV (the core's convention, README
// "Recordings"): gyro, accelerometer, magnetometer and, optionally, the true attitude.
inline fs::path write_generic(const std::string& preset, const std::string& file, bool with_truth, double duration_s = 40.0) {
  lab::Lab tmp;
  EXPECT_TRUE(tmp.load_preset(preset)) << tmp.message();
  Scenario sc = tmp.running();
  sc.duration_s = duration_s;
  Simulation sim(sc);
  const fs::path path = temp_dir() / file;
  std::ofstream out(path);
  out << "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,mag_x_uT,mag_y_uT,mag_z_uT";
  if (with_truth) out << ",q_w,q_x,q_y,q_z";
  out << "\n";
  char buf[512];
  while (sim.step()) {
    const Snapshot& s = sim.snapshot();
    const SensorSample& m = s.sensors;
    std::snprintf(buf, sizeof buf, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", s.t_s, m.gyro_body_rad_s.x(), m.gyro_body_rad_s.y(),
                  m.gyro_body_rad_s.z(), m.accel_body_m_s2.x(), m.accel_body_m_s2.y(), m.accel_body_m_s2.z());
    out << buf;
    if (m.has_mag) {
      std::snprintf(buf, sizeof buf, ",%.9g,%.9g,%.9g", m.mag_body_uT.x(), m.mag_body_uT.y(), m.mag_body_uT.z());
      out << buf;
    } else {
      out << ",,,";
    }
    if (with_truth) {
      const Eigen::Quaterniond q(s.C_nav_body_true);
      std::snprintf(buf, sizeof buf, ",%.12g,%.12g,%.12g,%.12g", q.w(), q.x(), q.y(), q.z());
      out << buf;
    }
    out << "\n";
  }
  return path;
}

}  // namespace magcone::test
