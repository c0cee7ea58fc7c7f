// Fuzz target: the WMM date and place parser (io::evaluate_wmm_query, magcone-cli wmm).
// Input lines: latitude, longitude, altitude, year, date; an empty line leaves that value
// out. Whatever is accepted must give a finite field of Earth's size (1 to 100 uT).
#include <cmath>

#include "fuzz_support.hpp"
#include "magcone/io/wmm_query.hpp"

using namespace magcone;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto lines = fuzz::split(fuzz::text(data, size), "\n", 5);
  io::WmmQueryText t;
  std::optional<std::string>* fields[5] = {&t.latitude_deg, &t.longitude_deg, &t.altitude_m, &t.year, &t.date};
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (!lines[i].empty()) *fields[i] = lines[i];
  io::WmmQuery q;
  try {
    q = io::evaluate_wmm_query(t);
  } catch (const std::invalid_argument&) {  // FlagError, or outside the model's range
    return 0;
  }
  const GeomagneticField& f = q.field;
  fuzz::require(f.field_ned_uT.allFinite() && std::isfinite(f.declination_deg) && std::isfinite(f.inclination_deg),
                "a non-finite field");
  fuzz::require(f.magnitude_uT > 1.0 && f.magnitude_uT < 100.0, "a field not of Earth's size",
                std::to_string(f.magnitude_uT));
  return 0;
}
