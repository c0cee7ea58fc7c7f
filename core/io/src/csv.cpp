// Strict numeric CSV (csv.hpp).
#include "magcone/io/csv.hpp"

#include "magcone/io/text.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

namespace magcone::io {

int CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

namespace {

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\"");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\"");
  return s.substr(b, e - b + 1);
}

// Calls f(index, cell) for each comma-separated, trimmed cell; returns the cell count.
template <class F>
std::size_t for_each_cell(std::string_view line, F&& f) {
  std::size_t n = 0, start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::string_view cell = line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    f(n++, trim(cell));
    if (comma == std::string_view::npos) return n;
    start = comma + 1;
  }
}

// The whole cell must be a number. std::from_chars where the library has it for double
// (several times faster than strtod), strtod on a terminated copy elsewhere (Emscripten's
// libc++).
bool parse_number(std::string_view cell, double& v) {
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L && !defined(__EMSCRIPTEN__)
  const char* first = cell.data();
  if (*first == '+' && (cell.size() < 2 || cell[1] != '-')) ++first;  // from_chars does not take a leading '+' ("+-1" is no number)
  const auto [end, ec] = std::from_chars(first, cell.data() + cell.size(), v);
  if (ec == std::errc::result_out_of_range) {
    // Overflow or underflow: strtod gives the rounded value, +-inf (reported as not finite)
    // or +-0 / a denormal (a number), as on the strtod path below.
    v = std::strtod(std::string(cell).c_str(), nullptr);
    return end == cell.data() + cell.size();
  }
  return ec == std::errc() && end == cell.data() + cell.size();
#else
  // strtod would also take hex: the decimal form, and the spellings of infinity that
  // from_chars reads (then reported as not finite), as on the path above.
  if (parse_decimal(cell, v)) return true;
  std::string_view w = cell;
  const bool negative = !w.empty() && w.front() == '-';
  if (!w.empty() && (w.front() == '-' || w.front() == '+')) w.remove_prefix(1);
  std::string lower(w);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower != "inf" && lower != "infinity") return false;
  v = negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  return true;
#endif
}

}  // namespace

// Scans the text in place (no per-cell allocation): recordings of tens of megabytes parse
// at the speed of strtod.
CsvTable parse_csv(const std::string& text, const std::string& source, bool allow_nan,
                   const std::vector<std::string>& columns) {
  CsvTable t;
  std::vector<bool> wanted;
  t.source = source;
  std::string_view all(text);
  // A UTF-8 byte order mark (spreadsheets write one) is not part of the first column's name.
  if (all.substr(0, 3) == "\xEF\xBB\xBF") all.remove_prefix(3);
  t.rows.reserve(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')));
  t.line_of_row.reserve(t.rows.capacity());
  std::size_t pos = 0, line_no = 0;
  while (pos < all.size()) {
    std::size_t eol = all.find('\n', pos);
    if (eol == std::string_view::npos) eol = all.size();
    const std::string_view line = all.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    if (trim(line).empty()) continue;
    if (t.header.empty()) {
      for_each_cell(line, [&](std::size_t, std::string_view cell) { t.header.emplace_back(cell); });
      for (std::size_t c = 0; c < t.header.size(); ++c)
        if (t.header[c].empty())
          throw CsvError(source + ":" + std::to_string(line_no) + ": column " + std::to_string(c + 1) + " has an empty name");
      wanted.assign(t.header.size(), columns.empty());
      for (const auto& entry : columns) {
        const bool optional = !entry.empty() && entry.back() == '?';
        const std::string name = optional ? entry.substr(0, entry.size() - 1) : entry;
        const int c = t.column(name);
        if (c < 0 && optional) continue;
        if (c < 0) throw CsvError(source + ": missing column '" + excerpt(name) + "'");
        wanted[static_cast<std::size_t>(c)] = true;
      }
      continue;
    }
    std::vector<double> row(t.header.size(), std::nan(""));
    const std::size_t cells = for_each_cell(line, [&](std::size_t c, std::string_view cell) {
      if (c >= row.size() || !wanted[c]) return;
      auto where = [&] {
        return source + ":" + std::to_string(line_no) + ": column " + std::to_string(c + 1) + " (" + excerpt(t.header[c]) + ")";
      };
      if (cell.empty() || cell == "nan" || cell == "NaN" || cell == "NAN") {
        if (!allow_nan) throw CsvError(where() + ": " + (cell.empty() ? "empty value" : "NaN value"));
        return;
      }
      double v = 0.0;
      if (!parse_number(cell, v)) throw CsvError(where() + ": cannot parse '" + excerpt(cell) + "' as a number");
      if (!std::isfinite(v)) throw CsvError(where() + ": value '" + excerpt(cell) + "' is not finite");
      row[c] = v;
    });
    if (cells != t.header.size())
      throw CsvError(source + ":" + std::to_string(line_no) + ": expected " + std::to_string(t.header.size()) +
                     " columns, found " + std::to_string(cells));
    t.rows.push_back(std::move(row));
    t.line_of_row.push_back(line_no);
  }
  if (t.header.empty()) throw CsvError(source + ": empty file (no header row)");
  if (t.rows.empty()) throw CsvError(source + ": no data rows after the header");
  return t;
}

CsvTable read_csv(const std::string& path, bool allow_nan, const std::vector<std::string>& columns) {
  std::string text;
  const std::string problem = read_file(path, kMaxCsvFileBytes, text);
  if (!problem.empty()) throw CsvError(path + ": cannot open file (" + problem + ")");
  return parse_csv(text, path, allow_nan, columns);
}

}  // namespace magcone::io
