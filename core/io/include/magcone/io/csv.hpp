// Small strict CSV reader for numeric tables with a header row: every problem (missing
// file, empty file, ragged row, unparseable or non-finite number) is a CsvError naming the
// file, the line and the column, quoting at most the start of a long cell. Numbers are
// decimal (text.hpp); a UTF-8 byte order mark before the header is skipped. read_csv reads
// a file or a pipe (/dev/stdin) of at most kMaxCsvFileBytes.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace magcone::io {

// The largest recording read (the BROAD trials are 8 MB; the rows take up to 4 times the text).
constexpr std::size_t kMaxCsvFileBytes = std::size_t{256} << 20;

class CsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CsvTable {
  std::string source;
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<std::size_t> line_of_row;  // 1-based line numbers, for messages

  // Index of the column named exactly name, or -1.
  int column(const std::string& name) const;
};

// allow_nan: accept "nan"/"NaN" and empty cells as NaN (for recordings with gaps).
// columns: when not empty, only these columns are parsed (a missing one is an error) and
// every other cell is left NaN unread, so text columns elsewhere in the file do no harm; a
// name ending in '?' is parsed when present and may be absent.
CsvTable read_csv(const std::string& path, bool allow_nan = false, const std::vector<std::string>& columns = {});
CsvTable parse_csv(const std::string& text, const std::string& source, bool allow_nan = false,
                   const std::vector<std::string>& columns = {});

}  // namespace magcone::io
