// Replay helpers shared by the replay, VQF and real-data tests.
#pragma once

#include <stdexcept>
#include <string>

#include "magcone/replay.hpp"
#include "magcone/simulation.hpp"

namespace magcone::test {

// One simulation step into a recording: the gyro and accelerometer at every step, the
// magnetometer when it sampled, the true attitude when asked for.
inline void record_step(const Snapshot& s, Recording& rec, bool with_truth) {
  rec.imu.push_back({s.t_s, s.sensors.gyro_body_rad_s, s.sensors.accel_body_m_s2});
  if (s.sensors.has_mag) rec.mag.push_back({s.t_s, s.sensors.mag_body_uT});
  if (with_truth) rec.truth.push_back({s.t_s, s.C_nav_body_true, true});
}

inline Recording empty_recording(const Scenario& sc) {
  Recording rec;
  rec.source = "simulated " + sc.name;
  rec.format = "generic";
  return rec;
}

// A scenario's sensors (and its truth) as the generic layout's recording of them.
inline Recording record(const Scenario& sc, bool with_truth = true) {
  Recording rec = empty_recording(sc);
  Simulation sim(sc);
  while (sim.step()) record_step(sim.snapshot(), rec, with_truth);
  return rec;
}

// The summary of a whole replay.
inline ReplaySummary replay(const Recording& rec, const ReplaySettings& s) {
  Replay r(rec, s);
  r.run();
  return r.summary();
}

inline const BaselineResult& baseline(const ReplaySummary& s, const std::string& name) {
  for (const auto& b : s.baselines)
    if (b.name == name) return b;
  throw std::runtime_error("no baseline " + name);
}

}  // namespace magcone::test
