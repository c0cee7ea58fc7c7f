// The settings reference: settings_rows() covers every JSON key of a scenario exactly once, and the README table matches settings_markdown().
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "magcone/io/json_settings.hpp"
#include "magcone/settings.hpp"
#include "magcone/settings_table.hpp"

namespace magcone {
namespace {

using io::Json;

// A leaf is a value that is not an object and not an array of objects (numbers, strings,
// bools, vectors and matrices). Array-of-object elements are written "[]".
void collect_leaves(const Json& j, const std::string& path, std::set<std::string>& out) {
  if (j.is_object()) {
    for (const auto& item : j.items()) collect_leaves(item.value(), path.empty() ? item.key() : path + "." + item.key(), out);
    return;
  }
  if (j.is_array() && !j.empty() && j.front().is_object()) {
    for (const Json& e : j) collect_leaves(e, path + "[]", out);
    return;
  }
  out.insert(path);
}

// Key paths of a default scenario whose segment list holds one segment of every type.
std::set<std::string> json_key_paths() {
  Scenario s;
  s.motion.segments.clear();
  for (const auto& item : segment_type_choices().items) {
    MotionSegment seg;
    seg.type = item.first;
    s.motion.segments.push_back(seg);
  }
  std::set<std::string> out;
  collect_leaves(io::to_json(s), "", out);
  return out;
}

TEST(SettingsTable, OneRowPerJsonLeafKey) {
  const auto rows = settings_rows();
  std::set<std::string> row_paths;
  for (const auto& r : rows) row_paths.insert(r.path);
  const std::set<std::string> keys = json_key_paths();
  for (const auto& k : keys) EXPECT_TRUE(row_paths.count(k)) << "no settings row for JSON key " << k;
  for (const auto& p : row_paths) EXPECT_TRUE(keys.count(p)) << "settings row " << p << " is not a JSON key";
  EXPECT_EQ(rows.size(), keys.size());
  // The list is not trivially small: all the sections and all segment types are there.
  for (const char* k : {"name", "seed", "earth_field.magnitude_uT", "motion.initial_euler_deg", "motion.segments[].type",
                        "motion.segments[].rate2_deg_s", "motion.segments[].yaw.phase_deg", "gyro.range_deg_s",
                        "accelerometer.noise_m_s2", "magnetometer.soft_iron", "filter.propagation",
                        "filter.field_aid.gate_uT", "gravity_filter.r_m_s2", "observability.eval_interval_s",
                        "metrics.final_window_s", "tuning.seed"})
    EXPECT_TRUE(row_paths.count(k)) << k;
}

TEST(SettingsTable, NoDuplicatesAndEveryRowDocumented) {
  std::set<std::string> seen;
  for (const auto& r : settings_rows()) {
    EXPECT_TRUE(seen.insert(r.path).second) << "duplicate row " << r.path;
    EXPECT_FALSE(r.doc.empty()) << r.path << " has no doc";
    EXPECT_FALSE(r.default_value.empty()) << r.path << " has no default";
    EXPECT_EQ(r.path.find('|'), std::string::npos) << r.path;
  }
}

TEST(SettingsTable, RowsShowDefaultsUnitsAndRanges) {
  std::map<std::string, SettingRow> by_path;
  for (const auto& r : settings_rows()) by_path[r.path] = r;
  const SettingRow& rate = by_path.at("gyro.rate_hz");
  EXPECT_EQ(rate.unit, "Hz");
  EXPECT_EQ(rate.default_value, "100");
  EXPECT_EQ(rate.range, "[1, 10000]");
  EXPECT_EQ(by_path.at("magnetometer.hard_iron_uT").default_value, "[15, -10, 25]");
  EXPECT_EQ(by_path.at("magnetometer.soft_iron").default_value, "identity");
  EXPECT_EQ(by_path.at("filter.field_aid.enabled").default_value, "false");
  EXPECT_EQ(by_path.at("filter.propagation").default_value, "exact");
  EXPECT_EQ(by_path.at("motion.segments[].type").default_value, "spin");
  EXPECT_EQ(by_path.at("name").default_value, "\"custom\"");
  // Type-specific segment keys say which type uses them.
  EXPECT_EQ(by_path.at("motion.segments[].rate2_deg_s").doc.rfind("(tumble) ", 0), 0u);
  EXPECT_EQ(by_path.at("motion.segments[].yaw.amplitude_deg").doc.rfind("(harmonic) ", 0), 0u);
}

TEST(SettingsTable, MarkdownHasAHeaderAndOneLinePerRow) {
  const std::string md = settings_markdown();
  std::istringstream is(md);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(is, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), settings_rows().size() + 2);
  EXPECT_EQ(lines[0], "| key | unit | default | range | meaning |");
  EXPECT_EQ(lines[1], "|---|---|---|---|---|");
  EXPECT_EQ(lines[2].rfind("| `name` |", 0), 0u) << lines[2];
  for (const auto& l : lines) {
    EXPECT_EQ(l.front(), '|');
    EXPECT_EQ(l.back(), '|');
  }
}

// The text between "<!-- NAME:begin -->" and "<!-- NAME:end -->" in the README must equal
// the generated table.
void expect_readme_table(const std::string& name, const std::string& command, const std::string& generated,
                         const std::string& file = "README.md") {
  const std::string kFix = "run scripts/readme-tables (it pastes the output of `build/release/app/magcone-cli " +
                           command + "` between the lines \"<!-- " + name + ":begin -->\" and \"<!-- " + name +
                           ":end -->\" in " + file + ")";
  const std::string path = std::string(MAGCONE_SOURCE_DIR) + "/" + file;
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in) << path << " cannot be read; " << kFix;
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  std::size_t begin = lines.size(), end = lines.size();
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i] == "<!-- " + name + ":begin -->" && begin == lines.size()) begin = i;
    else if (lines[i] == "<!-- " + name + ":end -->" && begin != lines.size() && end == lines.size()) end = i;
  }
  ASSERT_TRUE(begin != lines.size() && end != lines.size())
      << path << " has no " << name << " markers (or the end marker comes first); " << kFix;
  std::string table;
  for (std::size_t i = begin + 1; i < end; ++i) table += lines[i] + "\n";
  EXPECT_EQ(table, generated) << "the README table " << name << " is out of date; " << kFix;
}

TEST(SettingsTable, ReadmeTableMatchesSettingsMarkdown) {
  expect_readme_table("settings-table", "settings --markdown", settings_markdown());
}

TEST(SettingsTable, ReadmeReplayTableMatchesReplaySettingsMarkdown) {
  expect_readme_table("replay-settings-table", "replay-settings --markdown", replay_settings_markdown());
  EXPECT_FALSE(replay_settings_rows().empty());
}

TEST(SettingsTable, TheDeviceProfileSchemaInDocsMatchesTheCode) {
  expect_readme_table("device-profile-table", "devices --markdown", device_profile_markdown(), "docs/device-profiles.md");
  EXPECT_EQ(device_profile_rows().size(), 14u);
}

}  // namespace
}  // namespace magcone
