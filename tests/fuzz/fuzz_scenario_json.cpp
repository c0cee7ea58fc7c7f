// Fuzz target: scenario JSON. Parse (io::parse_scenario); a scenario that parses must write
// (io::scenario_to_string), read back to the same scenario, construct a Simulation (it
// validated, so it must) and run a few hundred steps with finite estimates, written as CSV
// rows, and its summary must write as JSON.
#include <cmath>
#include <sstream>

#include "fuzz_support.hpp"
#include "magcone/io/scenario_io.hpp"
#include "magcone/simulation.hpp"

using namespace magcone;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Scenario s;
  try {
    s = io::parse_scenario(fuzz::text(data, size), "fuzz.json");
  } catch (const io::SettingsError&) {
    return 0;
  }
  const std::string written = io::scenario_to_string(s);
  Scenario back;
  try {
    back = io::parse_scenario(written, "written");
  } catch (const io::SettingsError& e) {
    fuzz::broken("a scenario that parsed does not read back:", e.what());
  }
  fuzz::require(io::scenario_to_string(back) == written, "a scenario does not read back equal");
  try {
    Simulation sim(s);
    std::ostringstream csv;
    io::write_csv_header(csv);
    for (int i = 0; i < 300 && sim.step(); ++i) {
      const Snapshot& snap = sim.snapshot();
      io::write_csv_row(csv, snap, sim.observability());
      fuzz::require(snap.hard_iron_body_est_uT.allFinite() && snap.field_body_est_uT.allFinite(),
                    "a non-finite estimate at step", std::to_string(i));
    }
    fuzz::require(sim.summary().hard_iron_est_uT.allFinite(), "a non-finite hard iron in the summary");
    (void)io::summary_to_json(sim.summary()).dump();
  } catch (const std::invalid_argument& e) {
    fuzz::broken("a scenario that validated does not run:", e.what());
  }
  return 0;
}
