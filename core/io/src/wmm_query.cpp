// Place and date of a WMM2025 query from text (wmm_query.hpp).
#include "magcone/io/wmm_query.hpp"

#include "magcone/io/text.hpp"

namespace magcone::io {

namespace {

double number(const std::string& flag, const std::string& text) {
  double v = 0.0;
  if (!parse_decimal(text, v)) throw FlagError(flag, "'" + excerpt(text) + "' is not a decimal number");
  if (!std::isfinite(v)) throw FlagError(flag, "'" + excerpt(text) + "' is too large");
  return v;
}

bool digits(const std::string& s, std::size_t from, std::size_t count) {
  for (std::size_t i = from; i < from + count; ++i)
    if (i >= s.size() || s[i] < '0' || s[i] > '9') return false;
  return true;
}

}  // namespace

double parse_iso_date(const std::string& flag, const std::string& text) {
  if (!(text.size() == 10 && digits(text, 0, 4) && text[4] == '-' && digits(text, 5, 2) && text[7] == '-' &&
        digits(text, 8, 2)))
    throw FlagError(flag, "expected a date YYYY-MM-DD (e.g. 2026-07-01), got '" + excerpt(text) + "'");
  const int y = std::stoi(text.substr(0, 4)), m = std::stoi(text.substr(5, 2)), d = std::stoi(text.substr(8, 2));
  try {
    return decimal_year(y, m, d);
  } catch (const std::invalid_argument&) {
    throw FlagError(flag, "'" + text + "' is not a day of the calendar");
  }
}

WmmQuery evaluate_wmm_query(const WmmQueryText& t) {
  if (!t.latitude_deg || !t.longitude_deg) throw FlagError(t.latitude_deg ? "--lon" : "--lat", "needed (wmm needs --lat and --lon)");
  if (t.year && t.date) throw FlagError("--date", "give --year or --date, not both");
  WmmQuery q;
  q.latitude_deg = number("--lat", *t.latitude_deg);
  q.longitude_deg = number("--lon", *t.longitude_deg);
  if (t.altitude_m) q.altitude_m = number("--alt-m", *t.altitude_m);
  if (t.year) q.decimal_year = number("--year", *t.year);
  if (t.date) q.decimal_year = parse_iso_date("--date", *t.date);
  q.field = wmm2025(q.latitude_deg, q.longitude_deg, q.altitude_m, q.decimal_year);
  return q;
}

}  // namespace magcone::io
