// Seeds pooled into consistency figures (monte_carlo.hpp).
#include "magcone/monte_carlo.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace magcone {

MonteCarloSummary run_seeds(const Scenario& scenario, int runs, std::uint64_t first_seed) {
  if (runs < 1) throw std::invalid_argument("runs: must be at least 1");
  MonteCarloSummary m;
  m.runs = runs;
  m.first_seed = first_seed;
  m.consistency_from_s = scenario.metrics.consistency_from_s;
  double h2 = 0.0, hf2 = 0.0, hr2 = 0.0, d2 = 0.0, nees2 = 0.0, nis2 = 0.0;
  for (int k = 0; k < runs; ++k) {
    Scenario s = scenario;
    s.seed = first_seed + static_cast<std::uint64_t>(k);
    Simulation sim(s);
    sim.run();
    const Summary r = sim.summary();
    m.nees_mean += r.nees_mean / runs;
    m.nees_run_min = k == 0 ? r.nees_mean : std::min(m.nees_run_min, r.nees_mean);
    m.nees_run_max = k == 0 ? r.nees_mean : std::max(m.nees_run_max, r.nees_mean);
    m.nis_mean += r.nis_mean / runs;
    nees2 += r.nees_mean * r.nees_mean;
    nis2 += r.nis_mean * r.nis_mean;
    m.heading_outside_3sigma_share += r.heading_outside_3sigma_share / runs;
    m.heading_nees_mean += r.heading_nees_mean / runs;
    h2 += r.heading_err_final_rms_deg * r.heading_err_final_rms_deg / runs;
    hf2 += r.heading_err_fused_final_rms_deg * r.heading_err_fused_final_rms_deg / runs;
    hr2 += r.heading_err_raw_final_rms_deg * r.heading_err_raw_final_rms_deg / runs;
    d2 += r.hard_iron_err_uT * r.hard_iron_err_uT / runs;
    m.summaries.push_back(r);
  }
  if (runs > 1) {
    m.nees_run_std = std::sqrt(std::max(0.0, (nees2 - runs * m.nees_mean * m.nees_mean) / (runs - 1)));
    m.nis_run_std = std::sqrt(std::max(0.0, (nis2 - runs * m.nis_mean * m.nis_mean) / (runs - 1)));
  }
  m.heading_rms_deg = std::sqrt(h2);
  m.heading_fused_rms_deg = std::sqrt(hf2);
  m.heading_raw_rms_deg = std::sqrt(hr2);
  m.hard_iron_err_rms_uT = std::sqrt(d2);
  return m;
}

}  // namespace magcone
