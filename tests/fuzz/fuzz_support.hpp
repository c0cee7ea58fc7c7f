// Shared by the libFuzzer targets (tests/fuzz): the input as text, split into parts, a
// private temporary folder for inputs that the project reads from files, and require(),
// which turns a broken invariant into a crash libFuzzer keeps as a reproducer.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include <unistd.h>

namespace magcone::fuzz {

inline std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Splits s at each occurrence of sep (at most max_parts parts, the last one takes the rest).
inline std::vector<std::string> split(const std::string& s, const std::string& sep, std::size_t max_parts) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (out.size() + 1 < max_parts) {
    const std::size_t at = s.find(sep, start);
    if (at == std::string::npos) break;
    out.push_back(s.substr(start, at - start));
    start = at + sep.size();
  }
  out.push_back(s.substr(start));
  return out;
}

[[noreturn]] inline void broken(const char* what, const std::string& detail = "") {
  std::fprintf(stderr, "fuzz invariant broken: %s %s\n", what, detail.c_str());
  std::abort();
}

inline void require(bool ok, const char* what, const std::string& detail = "") {
  if (!ok) broken(what, detail);
}

// A folder of this process under the temporary folder, removed at exit.
inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    const auto p = std::filesystem::temp_directory_path() / ("magcone-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(std::filesystem::temp_directory_path() / ("magcone-fuzz-" + std::to_string(::getpid())), ec);
    });
    return p;
  }();
  return dir;
}

inline std::string write_file(const std::string& name, const std::string& content) {
  const auto p = scratch() / name;
  std::ofstream(p, std::ios::binary | std::ios::trunc) << content;
  return p.string();
}

}  // namespace magcone::fuzz
