// magcone-wmm-dump: the core's WMM2025 for the oracle test (compare.js). Reads lines
// "lat_deg lon_deg alt_m decimal_year" from stdin; prints for each
// "declination_deg inclination_deg magnitude_uT X_uT Y_uT Z_uT" with 17 significant digits.
// Blank lines and lines starting with '#' are skipped. Exit 1 on a bad line (named on stderr).
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "magcone/wmm.hpp"

int main() {
  std::string line;
  int line_no = 0;
  while (std::getline(std::cin, line)) {
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream in(line);
    double lat, lon, alt_m, year;
    std::string rest;
    if (!(in >> lat >> lon >> alt_m >> year) || (in >> rest)) {
      std::fprintf(stderr, "magcone-wmm-dump: stdin:%d: expected \"lat lon alt_m decimal_year\", got \"%s\"\n",
                   line_no, line.c_str());
      return 1;
    }
    try {
      const magcone::GeomagneticField f = magcone::wmm2025(lat, lon, alt_m, year);
      std::printf("%.17g %.17g %.17g %.17g %.17g %.17g\n", f.declination_deg, f.inclination_deg, f.magnitude_uT,
                  f.field_ned_uT.x(), f.field_ned_uT.y(), f.field_ned_uT.z());
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "magcone-wmm-dump: stdin:%d: %s\n", line_no, e.what());
      return 1;
    }
  }
  return 0;
}
