// Golden outputs: every preset's summary and 1 Hz time series must match the files in
// tests/golden (made by scripts/golden) within 1e-6 relative (2e-4 in the Wasm build). A deliberate change of the
// numbers means regenerating them with scripts/golden and saying why in the commit.
#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_support.hpp"

namespace magcone {
namespace {

using io::Json;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << "missing golden file " << path << " (run scripts/golden)";
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The goldens come from the native build. The Wasm build (Clang, musl's libm) rounds a few
// last bits differently, and at rest the filter's unobservable T/dT split amplifies them to
// ~1e-4 uT (tests/web/native_vs_wasm.py measures it), hence its wider tolerance.
#ifdef __EMSCRIPTEN__
constexpr double kTolerance = 2e-4;
#else
constexpr double kTolerance = 1e-6;
#endif

bool close(double a, double b) { return std::abs(a - b) <= kTolerance * std::max(1.0, std::abs(b)); }

// Numbers within tolerance, everything else equal. Unobservable directions are skipped:
// in a null space of dimension > 1 any basis is right (test_observability checks them).
void compare_json(const Json& got, const Json& want, const std::string& path) {
  if (want.is_number() && got.is_number()) {
    EXPECT_TRUE(close(got.get<double>(), want.get<double>())) << path << ": got " << got << ", golden " << want;
  } else if (want.is_object() && got.is_object()) {
    for (auto it = want.begin(); it != want.end(); ++it) {
      if (it.key().rfind("unobservable_directions", 0) == 0) continue;
      ASSERT_TRUE(got.contains(it.key())) << path << "." << it.key() << " missing";
      compare_json(got[it.key()], it.value(), path + "." + it.key());
    }
  } else if (want.is_array() && got.is_array()) {
    ASSERT_EQ(got.size(), want.size()) << path;
    for (std::size_t i = 0; i < want.size(); ++i) compare_json(got[i], want[i], path + "[" + std::to_string(i) + "]");
  } else {
    EXPECT_EQ(got, want) << path;
  }
}

std::vector<std::vector<std::string>> split_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

class Golden : public ::testing::TestWithParam<std::string> {};

TEST_P(Golden, SummaryAndSeriesMatch) {
  const std::string name = GetParam();
  Simulation sim(test::load_preset(name));
  std::ostringstream csv;
  io::write_csv_header(csv);
  while (sim.step())
    if (sim.snapshot().index % 100 == 0 || sim.done()) io::write_csv_row(csv, sim.snapshot(), sim.observability());

  const std::string dir = MAGCONE_GOLDEN_DIR;
  compare_json(io::summary_to_json(sim.summary()), Json::parse(read_file(dir + "/" + name + ".summary.json")), name);

  const auto got = split_csv(csv.str());
  const auto want = split_csv(read_file(dir + "/" + name + ".csv"));
  ASSERT_EQ(got.size(), want.size()) << name << ".csv rows";
  ASSERT_EQ(got[0], want[0]) << name << ".csv header";
  for (std::size_t r = 1; r < want.size(); ++r) {
    ASSERT_EQ(got[r].size(), want[r].size());
    for (std::size_t c = 0; c < want[r].size(); ++c) {
      char* end_g = nullptr;
      char* end_w = nullptr;
      const double g = std::strtod(got[r][c].c_str(), &end_g);
      const double w = std::strtod(want[r][c].c_str(), &end_w);
      if (*end_w == '\0' && *end_g == '\0')
        EXPECT_TRUE(close(g, w)) << name << ".csv row " << r << " column " << want[0][c] << ": got " << g << ", golden " << w;
      else
        EXPECT_EQ(got[r][c], want[r][c]) << name << ".csv row " << r << " column " << want[0][c];
    }
  }
}

std::vector<std::string> presets() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(std::string(MAGCONE_ASSETS_DIR) + "/scenarios"))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

INSTANTIATE_TEST_SUITE_P(Presets, Golden, ::testing::ValuesIn(presets()),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                           std::string n = param.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST(GoldenFiles, EveryPresetHasOne) {
  for (const auto& name : presets()) {
    EXPECT_TRUE(std::filesystem::exists(std::string(MAGCONE_GOLDEN_DIR) + "/" + name + ".summary.json")) << name;
    EXPECT_TRUE(std::filesystem::exists(std::string(MAGCONE_GOLDEN_DIR) + "/" + name + ".csv")) << name;
  }
}

}  // namespace
}  // namespace magcone
