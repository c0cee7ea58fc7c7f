// Scenario files and run reports: parse and validate a scenario (text or file), write it
// back, and turn a run's Summary and Snapshots into JSON and CSV.
#pragma once

#include <iosfwd>
#include <string>

#include "magcone/io/json_settings.hpp"
#include "magcone/simulation.hpp"

namespace magcone::io {

// Settings trees are a few levels deep; deeper JSON is refused (its recursive copies would
// exhaust the stack long before memory).
constexpr int kMaxJsonDepth = 32;
// A scenario or settings file is a few kilobytes.
constexpr std::size_t kMaxSettingsFileBytes = std::size_t{16} << 20;

class MalformedJsonError : public SettingsError {
 public:
  using SettingsError::SettingsError;
};
class NonFiniteJsonError : public SettingsError {
 public:
  using SettingsError::SettingsError;
};

// Parses JSON text strictly: a SettingsError naming source (and the key path where there is
// one) for malformed text (MalformedJsonError), a number too large for a double
// (NonFiniteJsonError), a duplicate key, nesting deeper than kMaxJsonDepth or a NUL byte.
Json parse_json_text(const std::string& text, const std::string& source);

// Parses JSON text (parse_json_text) into a Scenario and runs validate(); throws
// SettingsError whose message starts with source (a file name or "<string>") and names the
// key path. load_scenario reads a file or a pipe (/dev/stdin) of at most
// kMaxSettingsFileBytes.
Scenario parse_scenario(const std::string& text, const std::string& source);
Scenario load_scenario(const std::string& path);
std::string scenario_to_string(const Scenario& s);  // pretty JSON, 2-space indent
void save_scenario(const Scenario& s, const std::string& path);

// Applies "key.path=value" overrides (value as JSON; a bare word, valid UTF-8, is taken as
// a string).
Scenario apply_override(const Scenario& s, const std::string& assignment);
// The same on any settings tree (the key must exist); the caller reads the result back.
Json apply_override_json(Json root, const std::string& assignment);

Json observability_to_json(const ObservabilityResult& r);
Json summary_to_json(const Summary& s);

// CSV time series: one header, one row per snapshot.
void write_csv_header(std::ostream& os);
void write_csv_row(std::ostream& os, const Snapshot& s, const ObservabilityResult& obs);

}  // namespace magcone::io
