// The place and date of a WMM2025 query as text (magcone-cli wmm's --lat, --lon, --alt-m,
// --year, --date): decimal numbers only (text.hpp), a date as YYYY-MM-DD (four-digit year, a
// day that exists), then WMM2025's own ranges (wmm.hpp). A problem with the form of a value
// is a FlagError naming the flag; a value outside the model's range is the
// std::invalid_argument of wmm2025(), naming the parameter, its value and the range.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

#include "magcone/wmm.hpp"

namespace magcone::io {

class FlagError : public std::invalid_argument {
 public:
  FlagError(const std::string& flag, const std::string& problem)
      : std::invalid_argument(flag + ": " + problem), flag_(flag) {}
  const std::string& flag() const { return flag_; }

 private:
  std::string flag_;
};

struct WmmQueryText {
  std::optional<std::string> latitude_deg, longitude_deg, altitude_m, year, date;
};

struct WmmQuery {
  double latitude_deg = 0.0, longitude_deg = 0.0, altitude_m = 0.0;
  double decimal_year = 2026.5;  // when neither year nor date is given
  GeomagneticField field;
};

// Reads the text (latitude and longitude required, altitude 0 m by default, year or date,
// not both) and evaluates WMM2025 there.
WmmQuery evaluate_wmm_query(const WmmQueryText& text);

// "YYYY-MM-DD" to a decimal year (decimal_year()); throws FlagError(flag, ...) otherwise.
double parse_iso_date(const std::string& flag, const std::string& text);

}  // namespace magcone::io
