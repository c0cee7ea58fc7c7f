// Replay helpers shared by the replay, VQF and real-data tests.
#pragma once

#include <stdexcept>
#include <string>

#include "magcone/replay.hpp"

namespace magcone::test {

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
