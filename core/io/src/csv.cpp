// Strict numeric CSV (csv.hpp).
#include "magcone/io/csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace magcone::io {

int CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\"");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\"");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream is(line);
  while (std::getline(is, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

}  // namespace

CsvTable parse_csv(const std::string& text, const std::string& source, bool allow_nan,
                   const std::vector<std::string>& columns) {
  CsvTable t;
  std::vector<bool> wanted;
  t.source = source;
  std::istringstream in(text);
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    if (t.header.empty()) {
      t.header = split(line);
      for (std::size_t c = 0; c < t.header.size(); ++c)
        if (t.header[c].empty())
          throw CsvError(source + ":" + std::to_string(line_no) + ": column " + std::to_string(c + 1) + " has an empty name");
      wanted.assign(t.header.size(), columns.empty());
      for (const auto& name : columns) {
        const int c = t.column(name);
        if (c < 0) throw CsvError(source + ": missing column '" + name + "'");
        wanted[static_cast<std::size_t>(c)] = true;
      }
      continue;
    }
    const auto cells = split(line);
    if (cells.size() != t.header.size())
      throw CsvError(source + ":" + std::to_string(line_no) + ": expected " + std::to_string(t.header.size()) +
                     " columns, found " + std::to_string(cells.size()));
    std::vector<double> row(cells.size(), std::nan(""));
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (!wanted[c]) continue;
      const std::string& cell = cells[c];
      const std::string where = source + ":" + std::to_string(line_no) + ": column " + std::to_string(c + 1) + " (" + t.header[c] + ")";
      if (cell.empty() || cell == "nan" || cell == "NaN" || cell == "NAN") {
        if (!allow_nan) throw CsvError(where + ": " + (cell.empty() ? "empty value" : "NaN value"));
        row[c] = std::nan("");
        continue;
      }
      errno = 0;
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str() || *end != '\0') throw CsvError(where + ": cannot parse '" + cell + "' as a number");
      if (!std::isfinite(v)) throw CsvError(where + ": value '" + cell + "' is not finite");
      row[c] = v;
    }
    t.rows.push_back(std::move(row));
    t.line_of_row.push_back(line_no);
  }
  if (t.header.empty()) throw CsvError(source + ": empty file (no header row)");
  if (t.rows.empty()) throw CsvError(source + ": no data rows after the header");
  return t;
}

CsvTable read_csv(const std::string& path, bool allow_nan, const std::vector<std::string>& columns) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw CsvError(path + ": cannot open file (no such file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CsvError(path + ": cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_csv(ss.str(), path, allow_nan, columns);
}

}  // namespace magcone::io
