// Fuzz target: --set overrides. Each line of the input is one KEY=VALUE assignment, applied
// in order to a scenario (io::apply_override) and to replay settings; whatever is accepted
// must validate, write as JSON and read back equal.
#include "fuzz_support.hpp"
#include "magcone/io/replay_io.hpp"
#include "magcone/io/scenario_io.hpp"

using namespace magcone;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto lines = fuzz::split(fuzz::text(data, size), "\n", 16);
  Scenario s;
  ReplaySettings r;
  for (const std::string& line : lines) {
    try {
      s = io::apply_override(s, line);
    } catch (const io::SettingsError&) {
    }
    try {
      r = io::apply_override(r, line);
    } catch (const io::SettingsError&) {
    }
  }
  fuzz::require(validate(s).empty(), "an accepted override leaves an invalid scenario", validate(s).empty() ? "" : validate(s)[0]);
  const std::string written = io::scenario_to_string(s);
  fuzz::require(io::scenario_to_string(io::parse_scenario(written, "written")) == written, "a scenario does not read back");
  const io::Json rj = io::to_json(r);
  fuzz::require(io::to_json(io::from_json<ReplaySettings>(io::parse_json_text(rj.dump(), "written"))) == rj,
                "replay settings do not read back");
  return 0;
}
