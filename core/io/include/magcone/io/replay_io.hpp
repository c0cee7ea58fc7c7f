// Replay settings files and reports: ReplaySettings <-> JSON (with --set overrides), the
// replay summary as JSON, and the replay time series as CSV.
#pragma once

#include <iosfwd>
#include <string>

#include "magcone/io/json_settings.hpp"
#include "magcone/replay.hpp"

namespace magcone::io {

// A settings file read over base (a missing key keeps base's value: replay_defaults(format)
// for the command line).
ReplaySettings load_replay_settings(const std::string& path, const ReplaySettings& base = ReplaySettings{});
ReplaySettings apply_override(const ReplaySettings& s, const std::string& assignment);

Json replay_summary_to_json(const ReplaySummary& s);

void write_replay_csv_header(std::ostream& os);
void write_replay_csv_row(std::ostream& os, const ReplaySnapshot& s, const ObservabilityResult& obs);

}  // namespace magcone::io
