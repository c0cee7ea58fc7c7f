// The innovation gate and the hard-iron change it detects (MagGateSettings), on the
// hard-iron-step preset: a magnet in the room for 2 s at 30 s, one attached at 60 s.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "magcone/simulation.hpp"
#include "test_support.hpp"

namespace magcone {
namespace {

using test::load_preset;

struct StepRun {
  double pass_max_heading_deg = 0.0;   // fused heading error, 29-40 s
  double step_max_heading_deg = 0.0;   // 60-70 s
  double hard_iron_err_65_uT = 0.0;    // 5 s after the step
  double hard_iron_err_end_uT = 0.0;
  std::size_t rejected = 0, changes = 0;
  double nis_late = 0.0;               // mean NIS over the last 40 s
};

StepRun run(bool gate, unsigned seed) {
  Scenario sc = load_preset("hard-iron-step");
  sc.seed = seed;
  sc.filter.gate.enabled = gate;
  Simulation sim(sc);
  StepRun r;
  double nis_sum = 0.0;
  std::size_t nis_n = 0;
  while (sim.step()) {
    const Snapshot& s = sim.snapshot();
    const double e = std::abs(deg(s.heading_fused_err_rad));
    if (s.t_s >= 29.0 && s.t_s < 40.0) r.pass_max_heading_deg = std::max(r.pass_max_heading_deg, e);
    if (s.t_s >= 60.0 && s.t_s < 70.0) r.step_max_heading_deg = std::max(r.step_max_heading_deg, e);
    if (std::abs(s.t_s - 65.0) < 1e-9) r.hard_iron_err_65_uT = s.hard_iron_err_uT;
    if (s.t_s >= 80.0 && s.sensors.has_mag) {
      nis_sum += sim.estimator().mag().nis();
      ++nis_n;
    }
  }
  r.hard_iron_err_end_uT = sim.summary().hard_iron_err_uT;
  r.rejected = sim.estimator().mag().rejected_updates();
  r.changes = sim.estimator().mag().hard_iron_changes();
  r.nis_late = nis_n ? nis_sum / static_cast<double>(nis_n) : 0.0;
  return r;
}

TEST(MagGate, PassingMagnetIsRejectedAndAnAttachedOneRelearnt) {
  // Three seeds. With the gate: the pass's readings are not used (the heading stays within
  // 0.5 deg), the attached magnet is declared a change once and learnt within 5 s (to 1 uT)
  // while the heading holds, and the filter is consistent again after (NIS near 3).
  // Without it (the dT walk alone): degrees off in both, the new hard iron still 10 uT off
  // after 5 s (measured: 5.3 and 13.7 deg, 16.8 uT).
  for (unsigned seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    const StepRun on = run(true, seed), off = run(false, seed);
    EXPECT_LT(on.pass_max_heading_deg, 0.5);
    EXPECT_LT(on.step_max_heading_deg, 0.5);
    EXPECT_LT(on.hard_iron_err_65_uT, 1.0);
    EXPECT_LT(on.hard_iron_err_end_uT, 0.5);
    EXPECT_GT(on.rejected, 100u);  // 2 s of the pass and 3 s before the change, at 100 Hz
    EXPECT_EQ(on.changes, 1u);
    EXPECT_GT(on.nis_late, 2.0);
    EXPECT_LT(on.nis_late, 4.0);
    EXPECT_GT(off.pass_max_heading_deg, 2.0);
    EXPECT_GT(off.step_max_heading_deg, 5.0);
    EXPECT_GT(off.hard_iron_err_65_uT, 10.0);
    EXPECT_EQ(off.rejected, 0u);
    EXPECT_EQ(off.changes, 0u);
  }
}

TEST(MagGate, TheGateLeavesAnUndisturbedRunAlone) {
  // The tumble without pass or step: at 99.9 % a reading is rejected now and then, never
  // for long enough to be taken for a change, and the estimate is the ungated one's.
  Scenario sc = load_preset("tumble");
  Simulation plain(sc);
  plain.run();
  sc.filter.gate.enabled = true;
  Simulation gated(sc);
  gated.run();
  EXPECT_EQ(gated.estimator().mag().hard_iron_changes(), 0u);
  EXPECT_LT(gated.estimator().mag().rejected_updates(), 60u);  // 0.1 % of 6000 readings, with room
  EXPECT_NEAR(gated.summary().heading_err_final_rms_deg, plain.summary().heading_err_final_rms_deg, 0.02);
  EXPECT_NEAR(gated.summary().hard_iron_err_uT, plain.summary().hard_iron_err_uT, 0.1);
}

}  // namespace
}  // namespace magcone
