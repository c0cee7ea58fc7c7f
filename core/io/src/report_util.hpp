// Helpers shared by the report writers of core/io (internal): JSON numbers that may be NaN,
// 3-vectors as arrays, and a CSV row written field by field.
#pragma once

#include <cmath>
#include <cstdio>
#include <ostream>

#include "magcone/conventions.hpp"
#include "magcone/io/json_settings.hpp"

namespace magcone::io::detail {

inline Json vec_json(const Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); }

// JSON has no NaN: a missing figure is null.
inline Json nullable(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

// Numbers with 9 significant digits, fields separated by commas, end() closes the row.
class CsvRow {
 public:
  explicit CsvRow(std::ostream& os) : os_(os) {}
  CsvRow& num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return field(buf);
  }
  CsvRow& vec(const Vec3& v) { return num(v.x()).num(v.y()).num(v.z()); }
  CsvRow& integer(long v) { return field(std::to_string(v).c_str()); }
  CsvRow& text(const char* s) { return field(s); }
  void end() { os_ << '\n'; }

 private:
  CsvRow& field(const char* s) {
    if (!first_) os_ << ',';
    first_ = false;
    os_ << s;
    return *this;
  }
  std::ostream& os_;
  bool first_ = true;
};

}  // namespace magcone::io::detail
