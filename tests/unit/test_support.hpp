// Helpers shared by the unit tests: preset loading and common assertions.
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "magcone/io/scenario_io.hpp"
#include "magcone/simulation.hpp"

namespace magcone::test {

inline std::string preset_path(const std::string& name) {
  return std::string(MAGCONE_ASSETS_DIR) + "/scenarios/" + name + ".json";
}

inline Scenario load_preset(const std::string& name) { return io::load_scenario(preset_path(name)); }

inline Summary run_to_end(const Scenario& s) {
  Simulation sim(s);
  sim.run();
  return sim.summary();
}

// |a - b| up to the sign of b (directions are defined up to sign).
inline double distance_up_to_sign(const StateVec& a, const StateVec& b) {
  return std::min((a - b).norm(), (a + b).norm());
}

}  // namespace magcone::test
