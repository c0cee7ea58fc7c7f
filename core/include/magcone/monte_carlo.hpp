// Monte Carlo over seeds: the same scenario run with seeds s0, s0 + 1, ..., s0 + n - 1 (the
// noise differs, the settings do not), and the run summaries' consistency figures pooled:
//   NEES mean = mean over runs of each run's mean NEES over [consistency_from_s, end];
//   one run's samples are correlated in time, so the spread of the run means (nees_run_std)
//   and not a chi-square band of independent samples says how well the mean is known:
//   mean +- 1.96 std / sqrt(n) holds it with 95 %; a consistent filter's is the dof (6);
//   NIS mean likewise (3 dof); the share of samples outside 3 heading sigmas; RMS errors.
#pragma once

#include <cstdint>
#include <vector>

#include "magcone/simulation.hpp"

namespace magcone {

struct MonteCarloSummary {
  int runs = 0;
  std::uint64_t first_seed = 0;
  double consistency_from_s = 0.0;
  double nees_mean = 0.0;                      // over runs
  double nees_run_min = 0.0, nees_run_max = 0.0;
  double nees_run_std = 0.0;                   // of the runs' means (their samples are correlated)
  double nis_mean = 0.0;
  double nis_run_std = 0.0;
  double heading_outside_3sigma_share = 0.0;   // mean over runs
  double heading_nees_mean = 0.0;              // 1 dof
  double heading_rms_deg = 0.0;                // final window, RMS over runs
  double heading_fused_rms_deg = 0.0;
  double heading_raw_rms_deg = 0.0;
  double hard_iron_err_rms_uT = 0.0;           // at the end, RMS over runs
  std::vector<Summary> summaries;
};

MonteCarloSummary run_seeds(const Scenario& scenario, int runs, std::uint64_t first_seed);

}  // namespace magcone
