// Scenario JSON I/O: round trips of every settings struct, presets, every reader error path, --set overrides, the CSV reader, summary JSON and the CSV writer.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "magcone/io/csv.hpp"
#include "magcone/io/json_settings.hpp"
#include "magcone/io/scenario_io.hpp"
#include "magcone/settings.hpp"
#include "magcone/simulation.hpp"

namespace fs = std::filesystem;

namespace magcone {
namespace {

using io::Json;

// ---------------------------------------------------------------------------------------
// Visitors over describe(): a perturber that moves every field to another value inside its
// Meta range, and a flattener that lists every leaf (path, kind, value) for field-by-field
// comparison without going through the JSON code under test.

class Perturber {
 public:
  std::vector<std::string> problems;  // fields the perturber could not move

  void field(const char* name, double& v, const Meta& m) { v = pick(v, m, name); }
  void field(const char* name, int& v, const Meta& m) {
    for (int k = 0; k < kFracs; ++k) {
      const int c = static_cast<int>(std::llround(m.min + (m.max - m.min) * frac(k)));
      if (c != v && c >= m.min && c <= m.max) {
        ++counter_;
        v = c;
        return;
      }
    }
    problems.push_back(prefix_ + name);
  }
  void field(const char* name, std::uint64_t& v, const Meta& m) {
    for (int k = 0; k < kFracs; ++k) {
      const auto c = static_cast<std::uint64_t>(std::llround(m.min + (m.max - m.min) * frac(k)));
      if (c != v && static_cast<double>(c) >= m.min && static_cast<double>(c) <= m.max) {
        ++counter_;
        v = c;
        return;
      }
    }
    problems.push_back(prefix_ + name);
  }
  void field(const char*, bool& v, const Meta&) { v = !v; }
  void field(const char* name, std::string& v, const Meta&) { v += " perturbed \"" + std::string(name) + "\" \xC2\xB5T"; }
  void field(const char* name, Vec3& v, const Meta& m) {
    for (int i = 0; i < 3; ++i) v[i] = pick(v[i], m, name);
  }
  void field(const char* name, Mat3& v, const Meta& m) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) v(r, c) = pick(v(r, c), m, name);
  }
  // A segment's type is chosen by the caller (each type is tested); other enums move on.
  void choice(const char*, SegmentType&, const Choices<SegmentType>&, const Meta&) {}
  template <class E>
  void choice(const char*, E& v, const Choices<E>& c, const Meta&) {
    for (std::size_t i = 0; i < c.items.size(); ++i) {
      if (c.items[i].first == v) {
        v = c.items[(i + 1) % c.items.size()].first;
        return;
      }
    }
  }
  template <class S>
  void object(const char* name, S& sub, const Meta&) {
    const std::string saved = prefix_;
    prefix_ += std::string(name) + ".";
    describe(*this, sub);
    prefix_ = saved;
  }
  // Segments: one of every type, each perturbed.
  void list(const char* name, std::vector<MotionSegment>& items, const Meta&) {
    items.clear();
    for (const auto& [type, type_name] : segment_type_choices().items) {
      MotionSegment s;
      s.type = type;
      const std::string saved = prefix_;
      prefix_ += std::string(name) + "[" + type_name + "].";
      describe(*this, s);
      prefix_ = saved;
      items.push_back(s);
    }
  }
  template <class S>
  void list(const char* name, std::vector<S>& items, const Meta&) {
    if (items.empty()) items.emplace_back();
    for (S& item : items) object(name, item, Meta{"", 0, 0, ""});
  }

 private:
  static constexpr int kFracs = 7;
  double frac(int k) const {
    static const double f[kFracs] = {0.3137, 0.7071, 0.1234, 0.5813, 0.9021, 0.4242, 0.2718};
    return f[(counter_ + k) % kFracs];
  }
  double pick(double current, const Meta& m, const char* name) {
    for (int k = 0; k < kFracs; ++k) {
      const double c = m.min + (m.max - m.min) * frac(k);
      if (c != current && c >= m.min && c <= m.max) {
        ++counter_;
        return c;
      }
    }
    problems.push_back(prefix_ + name);
    return current;
  }
  int counter_ = 0;
  std::string prefix_;
};

template <class S>
S perturbed(S s) {
  Perturber p;
  describe(p, s);
  EXPECT_TRUE(p.problems.empty()) << "could not perturb " << p.problems.front();
  return s;
}

MotionSegment perturbed_segment(SegmentType type) {
  MotionSegment s;
  s.type = type;
  return perturbed(s);
}

struct Leaf {
  std::string path;
  std::string kind;
  std::vector<double> nums;
  std::string text;
};

class Flattener {
 public:
  std::vector<Leaf> leaves;

  void field(const char* name, double& v, const Meta&) { add(name, "double", {v}, ""); }
  void field(const char* name, int& v, const Meta&) { add(name, "int", {}, std::to_string(v)); }
  void field(const char* name, std::uint64_t& v, const Meta&) { add(name, "uint64", {}, std::to_string(v)); }
  void field(const char* name, bool& v, const Meta&) { add(name, "bool", {}, v ? "true" : "false"); }
  void field(const char* name, std::string& v, const Meta&) { add(name, "string", {}, v); }
  void field(const char* name, Vec3& v, const Meta&) { add(name, "vec3", {v.x(), v.y(), v.z()}, ""); }
  void field(const char* name, Mat3& v, const Meta&) {
    std::vector<double> n;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) n.push_back(v(r, c));
    add(name, "mat3", n, "");
  }
  template <class E>
  void choice(const char* name, E& v, const Choices<E>& c, const Meta&) {
    add(name, "choice", {static_cast<double>(static_cast<int>(v))}, c.name_of(v));
  }
  template <class S>
  void object(const char* name, S& sub, const Meta&) {
    const std::string saved = prefix_;
    prefix_ += std::string(name) + ".";
    describe(*this, sub);
    prefix_ = saved;
  }
  template <class S>
  void list(const char* name, std::vector<S>& items, const Meta&) {
    add(name, "list-size", {static_cast<double>(items.size())}, "");
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string saved = prefix_;
      prefix_ += std::string(name) + "[" + std::to_string(i) + "].";
      describe(*this, items[i]);
      prefix_ = saved;
    }
  }

 private:
  void add(const char* name, const char* kind, std::vector<double> nums, std::string text) {
    leaves.push_back({prefix_ + name, kind, std::move(nums), std::move(text)});
  }
  std::string prefix_;
};

template <class S>
std::vector<Leaf> flatten(S s) {
  Flattener f;
  describe(f, s);
  return f.leaves;
}

bool same_leaf(const Leaf& a, const Leaf& b) {
  return a.path == b.path && a.kind == b.kind && a.nums == b.nums && a.text == b.text;
}

std::string show(const Leaf& l) {
  std::ostringstream os;
  os.precision(17);
  os << l.path << " (" << l.kind << ") = ";
  for (double d : l.nums) os << d << " ";
  os << l.text;
  return os.str();
}

// Field-by-field equality, exact.
template <class S>
void expect_equal_fields(const S& a, const S& b) {
  const auto fa = flatten(a), fb = flatten(b);
  ASSERT_EQ(fa.size(), fb.size()) << "different number of fields";
  for (std::size_t i = 0; i < fa.size(); ++i)
    EXPECT_TRUE(same_leaf(fa[i], fb[i])) << "field differs:\n  " << show(fa[i]) << "\n  " << show(fb[i]);
}

// Every field of s differs from the same-path field of reference (every component, for
// vectors and matrices).
template <class S>
void expect_every_field_differs(const S& s, const S& reference, const std::set<std::string>& except = {}) {
  const auto fs_ = flatten(s);
  std::map<std::string, Leaf> ref;
  for (const auto& l : flatten(reference)) ref[l.path] = l;
  int compared = 0;
  for (const auto& l : fs_) {
    const auto it = ref.find(l.path);
    if (it == ref.end() || l.kind == "list-size" || except.count(l.path)) continue;
    ++compared;
    const Leaf& r = it->second;
    if (l.kind == "vec3" || l.kind == "mat3" || l.kind == "double") {
      for (std::size_t k = 0; k < l.nums.size(); ++k)
        EXPECT_NE(l.nums[k], r.nums[k]) << l.path << " component " << k << " not perturbed";
    } else {
      EXPECT_NE(l.text, r.text) << l.path << " not perturbed";
    }
  }
  EXPECT_GT(compared, 0);
}

// Every field of s lies within its Meta range.
class RangeChecker {
 public:
  std::vector<std::string> out_of_range;
  void field(const char* name, double& v, const Meta& m) { check(name, v, m); }
  void field(const char* name, int& v, const Meta& m) { check(name, v, m); }
  void field(const char* name, std::uint64_t& v, const Meta& m) { check(name, static_cast<double>(v), m); }
  void field(const char*, bool&, const Meta&) {}
  void field(const char*, std::string&, const Meta&) {}
  void field(const char* name, Vec3& v, const Meta& m) {
    for (int i = 0; i < 3; ++i) check(name, v[i], m);
  }
  void field(const char* name, Mat3& v, const Meta& m) {
    for (int i = 0; i < 9; ++i) check(name, v(i / 3, i % 3), m);
  }
  template <class E>
  void choice(const char*, E&, const Choices<E>&, const Meta&) {}
  template <class S>
  void object(const char*, S& sub, const Meta&) { describe(*this, sub); }
  template <class S>
  void list(const char*, std::vector<S>& items, const Meta&) {
    for (S& s : items) describe(*this, s);
  }

 private:
  void check(const char* name, double v, const Meta& m) {
    if (!(v >= m.min && v <= m.max)) out_of_range.push_back(name);
  }
};

template <class S>
void expect_round_trip(const S& original) {
  const Json j = io::to_json(original);
  const S back = io::from_json<S>(j);
  expect_equal_fields(original, back);
  EXPECT_EQ(io::to_json(back), j) << j.dump(2);
  // And through JSON text (number formatting must be exact).
  const S from_text = io::from_json<S>(Json::parse(j.dump()));
  expect_equal_fields(original, from_text);
  EXPECT_EQ(io::to_json(from_text), j);
}

// ---------------------------------------------------------------------------------------
// Round trips.

template <class S>
class SettingsRoundTrip : public ::testing::Test {};

using SettingsTypes =
    ::testing::Types<EarthFieldSettings, HarmonicAngle, MotionSettings, GyroSettings, AccelerometerSettings,
                     MagnetometerSettings, FieldAidSettings, MagFilterSettings, GravityFilterSettings,
                     ObservabilitySettings, MetricsSettings, QTuningSettings, Scenario>;
TYPED_TEST_SUITE(SettingsRoundTrip, SettingsTypes);

TYPED_TEST(SettingsRoundTrip, PerturberMovesEveryFieldWithinItsRange) {
  const TypeParam def{};
  const TypeParam p = perturbed(def);
  expect_every_field_differs(p, def);
  RangeChecker rc;
  TypeParam copy = p;
  describe(rc, copy);
  EXPECT_TRUE(rc.out_of_range.empty()) << rc.out_of_range.front();
}

TYPED_TEST(SettingsRoundTrip, PerturbedValuesSurviveJson) { expect_round_trip(perturbed(TypeParam{})); }

TYPED_TEST(SettingsRoundTrip, DefaultsSurviveJson) { expect_round_trip(TypeParam{}); }

TYPED_TEST(SettingsRoundTrip, JsonSurvivesStruct) {
  // to_json(from_json(j)) == j for a document that sets every key.
  const Json j = io::to_json(perturbed(TypeParam{}));
  EXPECT_EQ(io::to_json(io::from_json<TypeParam>(j)), j);
  EXPECT_NE(j, io::to_json(TypeParam{}));
}

TEST(SegmentRoundTrip, EveryTypeWithEveryFieldPerturbed) {
  ASSERT_EQ(segment_type_choices().items.size(), 4u);
  for (const auto& [type, name] : segment_type_choices().items) {
    SCOPED_TRACE(name);
    MotionSegment def;
    def.type = type;
    const MotionSegment p = perturbed_segment(type);
    expect_every_field_differs(p, def, {"type"});  // the type is the one under test
    EXPECT_EQ(p.type, type);
    expect_round_trip(p);
    const Json j = io::to_json(p);
    EXPECT_EQ(j.at("type"), name);
    EXPECT_EQ(io::to_json(io::from_json<MotionSegment>(j)), j);
  }
}

TEST(SegmentRoundTrip, EachTypeWritesOnlyItsOwnKeys) {
  auto keys = [](SegmentType t) {
    MotionSegment s;
    s.type = t;
    const Json j = io::to_json(s);
    std::set<std::string> k;
    for (const auto& item : j.items()) k.insert(item.key());
    return k;
  };
  EXPECT_EQ(keys(SegmentType::kStatic), (std::set<std::string>{"type", "duration_s"}));
  EXPECT_EQ(keys(SegmentType::kSpin), (std::set<std::string>{"type", "duration_s", "axis_body", "rate_deg_s"}));
  EXPECT_EQ(keys(SegmentType::kTumble),
            (std::set<std::string>{"type", "duration_s", "axis_body", "rate_deg_s", "axis2_body", "rate2_deg_s"}));
  EXPECT_EQ(keys(SegmentType::kHarmonic), (std::set<std::string>{"type", "duration_s", "yaw", "pitch", "roll"}));
}

TEST(ScenarioRoundTrip, PerturbedScenarioHasOneSegmentOfEachTypeAndSurvivesText) {
  const Scenario p = perturbed(Scenario{});
  ASSERT_EQ(p.motion.segments.size(), 4u);
  const std::string text = io::scenario_to_string(p);
  EXPECT_EQ(text.back(), '\n');
  const Scenario back = io::from_json<Scenario>(Json::parse(text));
  expect_equal_fields(p, back);
  EXPECT_EQ(io::scenario_to_string(back), text);
}

// ---------------------------------------------------------------------------------------
// Presets.

std::vector<fs::path> preset_files() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(MAGCONE_ASSETS_DIR) / "scenarios"))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(Presets, TheSixPresetsExist) {
  std::set<std::string> names;
  for (const auto& f : preset_files()) names.insert(f.stem().string());
  for (const char* n : {"static", "spin-x", "spin-x-field-aid", "spin-z-level", "tumble", "rest-spin-tumble"})
    EXPECT_TRUE(names.count(n)) << "missing preset " << n;
}

TEST(Presets, EveryPresetLoadsValidatesAndRoundTrips) {
  const auto files = preset_files();
  ASSERT_GE(files.size(), 6u);
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    Scenario s;
    ASSERT_NO_THROW(s = io::load_scenario(f.string()));
    EXPECT_TRUE(validate(s).empty()) << validate(s).front();
    EXPECT_EQ(s.name, f.stem().string());
    EXPECT_FALSE(s.description.empty());
    EXPECT_FALSE(s.lesson.empty());
    EXPECT_FALSE(s.motion.segments.empty());
    const std::string text = io::scenario_to_string(s);
    const Scenario back = io::parse_scenario(text, "round-trip");
    expect_equal_fields(s, back);
    EXPECT_EQ(io::scenario_to_string(back), text);
  }
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("magcone-json-" + std::string(info->test_suite_name()) + "-" + info->name() + "-" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  fs::path dir_;
};

using SaveLoad = TempDir;

TEST_F(SaveLoad, SaveThenLoadGivesTheSameScenario) {
  Scenario s = io::load_scenario(std::string(MAGCONE_ASSETS_DIR) + "/scenarios/rest-spin-tumble.json");
  s.magnetometer.hard_iron_uT = Vec3(1.25, -2.5, 3.125);
  const std::string path = (dir_ / "saved.json").string();
  io::save_scenario(s, path);
  expect_equal_fields(s, io::load_scenario(path));
}

TEST_F(SaveLoad, SaveToAnUnwritablePathThrowsNamingIt) {
  const std::string path = (dir_ / "no-such-dir" / "x.json").string();
  try {
    io::save_scenario(Scenario{}, path);
    FAIL() << "no exception";
  } catch (const io::SettingsError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":", 0), 0u) << e.what();
  }
}

// ---------------------------------------------------------------------------------------
// Error paths. Each expects io::SettingsError and checks the message.

// Runs f; returns the SettingsError message, or records a failure.
std::string settings_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const io::SettingsError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
    return "<wrong exception type>";
  }
  ADD_FAILURE() << "no exception";
  return "<no exception>";
}

std::string parse_error(const std::string& text) {
  return settings_error([&] { io::parse_scenario(text, "test.json"); });
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// parse_scenario's message is "test.json: <key path>: <problem>".
void expect_key_error(const std::string& text, const std::string& key_path, const std::string& problem) {
  const std::string msg = parse_error(text);
  EXPECT_TRUE(starts_with(msg, "test.json: " + key_path + ": ")) << "text: " << text << "\nmessage: " << msg;
  EXPECT_TRUE(contains(msg, problem)) << "expected '" << problem << "' in: " << msg;
}

TEST(ScenarioErrors, UnknownKeys) {
  expect_key_error(R"({"bogus": 1})", "bogus", "unknown key");
  expect_key_error(R"({"filter": {"field_aid": {"bogus": true}}})", "filter.field_aid.bogus", "unknown key");
  // A key of another segment type is not used by this one.
  expect_key_error(R"({"motion": {"segments": [{"type": "spin", "rate2_deg_s": 5}]}})", "motion.segments[0].rate2_deg_s",
                   "unknown key");
  expect_key_error(R"({"motion": {"segments": [{"type": "static"}, {"type": "static", "axis_body": [1, 0, 0]}]}})",
                   "motion.segments[1].axis_body", "unknown key");
  expect_key_error(R"({"motion": {"segments": [{"type": "harmonic", "yaw": {"amp": 1}}]}})",
                   "motion.segments[0].yaw.amp", "unknown key");
  // Keys are case sensitive.
  expect_key_error(R"({"Gyro": {}})", "Gyro", "unknown key");
}

TEST(ScenarioErrors, WrongTypes) {
  expect_key_error(R"({"gyro": {"rate_hz": "100"}})", "gyro.rate_hz", "must be a number");
  expect_key_error(R"({"gyro": {"rate_hz": true}})", "gyro.rate_hz", "must be a number");
  expect_key_error(R"({"filter": {"field_aid": {"enabled": 1}}})", "filter.field_aid.enabled", "must be true or false");
  expect_key_error(R"({"name": 5})", "name", "must be a string");
  expect_key_error(R"({"magnetometer": {"hard_iron_uT": [1, 2]}})", "magnetometer.hard_iron_uT", "array of 3 numbers");
  expect_key_error(R"({"magnetometer": {"hard_iron_uT": 3}})", "magnetometer.hard_iron_uT", "array of 3 numbers");
  expect_key_error(R"({"magnetometer": {"hard_iron_uT": [1, "2", 3]}})", "magnetometer.hard_iron_uT[1]", "must be a number");
  expect_key_error(R"({"magnetometer": {"soft_iron": [[1, 0], [0, 1], [0, 0]]}})", "magnetometer.soft_iron[0]",
                   "array of 3 numbers");
  expect_key_error(R"({"magnetometer": {"soft_iron": [[1, 0, 0], [0, 1, 0]]}})", "magnetometer.soft_iron",
                   "3 rows of 3 numbers");
  expect_key_error(R"({"magnetometer": {"soft_iron": [1, 0, 0, 0, 1, 0, 0, 0, 1]}})", "magnetometer.soft_iron",
                   "3 rows of 3 numbers");
  expect_key_error(R"({"motion": {"segments": {"type": "static"}}})", "motion.segments", "must be an array");
  expect_key_error(R"({"tuning": {"trajectories": 2.5}})", "tuning.trajectories", "must be an integer");
  expect_key_error(R"({"filter": {"propagation": 1}})", "filter.propagation", "must be one of \"exact\", \"first_order\"");
}

TEST(ScenarioErrors, NonObjectsWhereObjectsBelong) {
  for (const char* text : {"[1, 2]", "5", "\"scenario\"", "null"}) {
    const std::string msg = parse_error(text);
    EXPECT_TRUE(starts_with(msg, "test.json: (top level): must be a JSON object")) << text << " -> " << msg;
  }
  expect_key_error(R"({"gyro": 5})", "gyro", "must be a JSON object");
  expect_key_error(R"({"filter": {"field_aid": []}})", "filter.field_aid", "must be a JSON object");
  expect_key_error(R"({"motion": {"segments": [{"type": "static"}, 7]}})", "motion.segments[1]", "must be a JSON object");
}

TEST(ScenarioErrors, NonFiniteNumbers) {
  // 1e999 is valid JSON text but overflows a double: nlohmann either parses it to infinity
  // (older versions) or rejects it itself (out_of_range 406); either way the scenario reader
  // must reject it with the key path.
  expect_key_error(R"({"gyro": {"rate_hz": 1e999}})", "gyro.rate_hz", "must be finite");
  expect_key_error(R"({"earth_field": {"magnitude_uT": -1e999}})", "earth_field.magnitude_uT", "must be finite");
  expect_key_error(R"({"gyro": {"bias_deg_s": [0, 0, 1e999]}})", "gyro.bias_deg_s[2]", "must be finite");
  expect_key_error(R"({"magnetometer": {"soft_iron": [[1, 0, 0], [0, 1e999, 0], [0, 0, 1]]}})",
                   "magnetometer.soft_iron[1][1]", "must be finite");
  expect_key_error(R"({"motion": {"segments": [{"type": "static"}, {"type": "spin", "rate_deg_s": 1e999}]}})",
                   "motion.segments[1].rate_deg_s", "must be finite");
  // NaN is not JSON at all.
  EXPECT_TRUE(starts_with(parse_error(R"({"gyro": {"rate_hz": NaN}})"), "test.json: malformed JSON"));
  // Infinity and NaN in a JSON value built in memory reach the reader's own check.
  for (const double bad : {HUGE_VAL, -HUGE_VAL, std::nan("")}) {
    Json j;
    j["gyro"]["rate_hz"] = bad;
    EXPECT_EQ(settings_error([&] { io::from_json<Scenario>(j); }), "gyro.rate_hz: must be finite");
    Json v;
    v["magnetometer"]["hard_iron_uT"] = Json::array({0.0, bad, 0.0});
    EXPECT_EQ(settings_error([&] { io::from_json<Scenario>(v); }), "magnetometer.hard_iron_uT[1]: must be finite");
  }
}

TEST(ScenarioErrors, Null) {
  expect_key_error(R"({"gyro": {"noise_deg_s": null}})", "gyro.noise_deg_s", "must be a number (null is not one");
  expect_key_error(R"({"gyro": {"bias_deg_s": [0, null, 0]}})", "gyro.bias_deg_s[1]", "must be a number");
  expect_key_error(R"({"filter": {"field_aid": {"enabled": null}}})", "filter.field_aid.enabled", "must be true or false");
  expect_key_error(R"({"description": null})", "description", "must be a string");
  expect_key_error(R"({"motion": {"segments": null}})", "motion.segments", "must be an array");
  expect_key_error(R"({"metrics": null})", "metrics", "must be a JSON object");
  expect_key_error(R"({"seed": null})", "seed", "must be a non-negative integer");
  expect_key_error(R"({"filter": {"propagation": null}})", "filter.propagation", "must be one of");
}

TEST(ScenarioErrors, OutOfRangeNamesRangeAndUnit) {
  expect_key_error(R"({"gyro": {"rate_hz": 0.5}})", "gyro.rate_hz", "must be in [1, 10000] Hz, got 0.5");
  expect_key_error(R"({"gyro": {"rate_hz": 20000}})", "gyro.rate_hz", "must be in [1, 10000] Hz, got 20000");
  expect_key_error(R"({"filter": {"r_uT": 0}})", "filter.r_uT", "must be in [0.0001, 1000] uT, got 0");
  expect_key_error(R"({"filter": {"field_aid": {"sigma_uT": 1000}}})", "filter.field_aid.sigma_uT",
                   "must be in [0.001, 100] uT, got 1000");
  expect_key_error(R"({"earth_field": {"inclination_deg": -91}})", "earth_field.inclination_deg",
                   "must be in [-90, 90] deg, got -91");
  expect_key_error(R"({"magnetometer": {"hard_iron_uT": [0, 0, 2000]}})", "magnetometer.hard_iron_uT[2]",
                   "must be in [-1000, 1000] uT, got 2000");
  expect_key_error(R"({"magnetometer": {"soft_iron": [[1, 0, 0], [0, 1, 11], [0, 0, 1]]}})",
                   "magnetometer.soft_iron[1][2]", "must be in [-10, 10] 1, got 11");
  expect_key_error(R"({"motion": {"segments": [{"type": "static"}, {"type": "spin", "rate_deg_s": 5000}]}})",
                   "motion.segments[1].rate_deg_s", "must be in [-3600, 3600] deg/s, got 5000");
  expect_key_error(R"({"motion": {"segments": [{"type": "harmonic", "pitch": {"frequency_hz": -1}}]}})",
                   "motion.segments[0].pitch.frequency_hz", "must be in [0, 50] Hz, got -1");
  expect_key_error(R"({"duration_s": -1})", "duration_s", "must be in [0, 10000000] s, got -1");
  expect_key_error(R"({"tuning": {"trajectories": 0}})", "tuning.trajectories", "must be in [1, 100000], got 0");
  expect_key_error(R"({"tuning": {"trajectories": 100001}})", "tuning.trajectories", "must be in [1, 100000], got 100001");
}

TEST(ScenarioErrors, SeedMustBeANonNegativeInteger) {
  expect_key_error(R"({"seed": -1})", "seed", "must be a non-negative integer");
  expect_key_error(R"({"seed": 1.5})", "seed", "must be a non-negative integer");
  expect_key_error(R"({"seed": 2.0})", "seed", "must be a non-negative integer");
  expect_key_error(R"({"seed": "7"})", "seed", "must be a non-negative integer");
  expect_key_error(R"({"tuning": {"seed": -3}})", "tuning.seed", "must be a non-negative integer");
  expect_key_error(R"({"seed": 18446744073709551615})", "seed", "must be in [0, 9.00719925474e+15]");
  // The largest allowed seed is kept exactly.
  EXPECT_EQ(io::parse_scenario(R"({"seed": 9007199254740992})", "s").seed, 9007199254740992ull);
  EXPECT_EQ(io::parse_scenario(R"({"seed": 0})", "s").seed, 0u);
}

TEST(ScenarioErrors, UnknownEnumNameListsTheAllowedNames) {
  expect_key_error(R"({"filter": {"propagation": "rk4"}})", "filter.propagation",
                   "\"rk4\" is not one of \"exact\", \"first_order\"");
  expect_key_error(R"({"motion": {"segments": [{"type": "wobble"}]}})", "motion.segments[0].type",
                   "\"wobble\" is not one of \"static\", \"spin\", \"tumble\", \"harmonic\"");
  expect_key_error(R"({"filter": {"propagation": "Exact"}})", "filter.propagation", "is not one of");
}

TEST(ScenarioErrors, MalformedJsonStartsWithTheSource) {
  for (const char* text : {R"({"gyro": {"rate_hz": 100)", R"({"gyro": {}} trailing)", R"({} {})", "", R"({"a": 1,})",
                           R"({'gyro': {}})"}) {
    const std::string msg = parse_error(text);
    EXPECT_TRUE(starts_with(msg, "test.json: malformed JSON")) << "text: " << text << "\nmessage: " << msg;
  }
}

using ScenarioFileErrors = TempDir;

TEST_F(ScenarioFileErrors, MissingFileNamesThePath) {
  const std::string path = (dir_ / "missing.json").string();
  const std::string msg = settings_error([&] { io::load_scenario(path); });
  EXPECT_TRUE(starts_with(msg, path + ": cannot open")) << msg;
}

TEST_F(ScenarioFileErrors, ErrorsInAFileNameTheFileAndTheKey) {
  const std::string bad = write("bad.json", R"({"gyro": {"noise_deg_s": -1}})");
  EXPECT_TRUE(starts_with(settings_error([&] { io::load_scenario(bad); }), bad + ": gyro.noise_deg_s: must be in"));
  const std::string truncated = write("truncated.json", R"({"gyro": )");
  EXPECT_TRUE(starts_with(settings_error([&] { io::load_scenario(truncated); }), truncated + ": malformed JSON"));
  const std::string dir = dir_.string();  // a directory is not a scenario
  EXPECT_TRUE(starts_with(settings_error([&] { io::load_scenario(dir); }), dir + ": "));
}

TEST(ScenarioErrors, CrossFieldProblemsFromValidate) {
  expect_key_error(R"({"gyro": {"rate_hz": 100}, "magnetometer": {"rate_hz": 200}})", "magnetometer.rate_hz",
                   "must not exceed gyro.rate_hz");
  expect_key_error(R"({"accelerometer": {"rate_hz": 150}})", "accelerometer.rate_hz", "must not exceed gyro.rate_hz");
  expect_key_error(R"({"motion": {"segments": [{"type": "spin", "axis_body": [0, 0, 0]}]}})",
                   "motion.segments[0].axis_body", "zero vector");
  expect_key_error(R"({"motion": {"segments": [{"type": "static"}, {"type": "tumble", "axis2_body": [0, 0, 0]}]}})",
                   "motion.segments[1].axis2_body", "zero vector");
  expect_key_error(R"({"magnetometer": {"soft_iron": [[1, 0, 0], [1, 0, 0], [0, 0, 1]]}})", "magnetometer.soft_iron",
                   "singular");
  expect_key_error(R"({"magnetometer": {"rate_hz": 10}, "observability": {"window_s": 0.15}})", "observability.window_s",
                   "at least 2 magnetometer samples");
  expect_key_error(R"({"motion": {"segments": []}})", "motion.segments", "at least one segment");
  // Exactly 2 samples is enough.
  EXPECT_NO_THROW(io::parse_scenario(R"({"magnetometer": {"rate_hz": 10}, "observability": {"window_s": 0.2}})", "s"));
  // A static segment's (unused) axis may be anything.
  EXPECT_NO_THROW(io::parse_scenario(R"({"motion": {"segments": [{"type": "static"}]}})", "s"));
}

TEST(ScenarioErrors, SeveralProblemsAreAllReportedEachWithTheSource) {
  const std::string msg =
      parse_error(R"({"magnetometer": {"rate_hz": 200, "soft_iron": [[0, 0, 0], [0, 1, 0], [0, 0, 1]]}})");
  EXPECT_TRUE(contains(msg, "test.json: magnetometer.rate_hz: must not exceed")) << msg;
  EXPECT_TRUE(contains(msg, "\ntest.json: magnetometer.soft_iron: matrix is singular")) << msg;
}

TEST(Validate, ReturnsOneMessagePerProblemNamingTheKey) {
  EXPECT_TRUE(validate(Scenario{}).empty());
  Scenario s;
  s.magnetometer.rate_hz = 150.0;
  s.motion.segments[0].axis_body = Vec3::Zero();
  s.magnetometer.soft_iron = Mat3::Zero();
  const auto p = validate(s);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_TRUE(starts_with(p[0], "magnetometer.rate_hz: ")) << p[0];
  EXPECT_TRUE(starts_with(p[1], "motion.segments[0].axis_body: ")) << p[1];
  EXPECT_TRUE(starts_with(p[2], "magnetometer.soft_iron: ")) << p[2];
  // Below 2 samples per window (0.1 s at 10 Hz = 1 sample).
  Scenario w;
  w.magnetometer.rate_hz = 10.0;
  w.observability.window_s = 0.1;
  const auto pw = validate(w);
  ASSERT_EQ(pw.size(), 1u);
  EXPECT_TRUE(starts_with(pw[0], "observability.window_s: ")) << pw[0];
}

TEST(ScenarioErrors, FromJsonMessagesStartWithTheKeyPath) {
  // Without parse_scenario's source prefix, the message is the key path itself.
  const std::string msg = settings_error([] { io::from_json<Scenario>(Json::parse(R"({"gyro": {"rate": 1}})")); });
  EXPECT_EQ(msg, "gyro.rate: unknown key");
  const std::string sub = settings_error([] { io::from_json<GyroSettings>(Json::parse(R"({"rate_hz": 0})")); });
  EXPECT_TRUE(starts_with(sub, "rate_hz: must be in [1, 10000] Hz")) << sub;
}

TEST(ScenarioDefaults, MissingKeysKeepTheDocumentedDefaults) {
  expect_equal_fields(io::parse_scenario("{}", "empty"), Scenario{});
  const Scenario s = io::parse_scenario(R"({"gyro": {"noise_deg_s": 0.1}, "filter": {"field_aid": {"enabled": true}}})", "p");
  EXPECT_EQ(s.gyro.noise_deg_s, 0.1);
  EXPECT_EQ(s.gyro.rate_hz, 100.0);
  EXPECT_EQ(s.gyro.range_deg_s, 2000.0);
  EXPECT_TRUE(s.filter.field_aid.enabled);
  EXPECT_EQ(s.filter.field_aid.sigma_uT, 0.5);
  EXPECT_EQ(s.filter.q_uT2, 1.27e-7);
  EXPECT_EQ(s.filter.r_uT, 0.3);
  EXPECT_EQ(s.filter.propagation, Propagation::kExact);
  EXPECT_EQ(s.magnetometer.hard_iron_uT, Vec3(15.0, -10.0, 25.0));
  EXPECT_EQ(s.magnetometer.soft_iron, Mat3::Identity());
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.tuning.seed, 7u);
  EXPECT_EQ(s.tuning.trajectories, 40);
  EXPECT_EQ(s.earth_field.magnitude_uT, 50.0);
  EXPECT_EQ(s.motion.initial_euler_deg, Vec3(30.0, 10.0, -5.0));
  ASSERT_EQ(s.motion.segments.size(), 1u);
  EXPECT_EQ(s.motion.segments[0].type, SegmentType::kSpin);
  EXPECT_EQ(s.motion.segments[0].rate_deg_s, 30.0);
  EXPECT_EQ(s.name, "custom");
}

TEST(ScenarioDefaults, MissingSegmentKeysKeepTheSegmentDefaults) {
  const Scenario s = io::parse_scenario(
      R"({"motion": {"segments": [{"type": "tumble"}, {"type": "harmonic", "yaw": {"amplitude_deg": 10}}, {}]}})", "p");
  ASSERT_EQ(s.motion.segments.size(), 3u);
  const MotionSegment& t = s.motion.segments[0];
  EXPECT_EQ(t.type, SegmentType::kTumble);
  EXPECT_EQ(t.duration_s, 60.0);
  EXPECT_EQ(t.axis_body, Vec3::UnitX());
  EXPECT_EQ(t.rate_deg_s, 30.0);
  EXPECT_EQ(t.axis2_body, Vec3::UnitZ());
  EXPECT_EQ(t.rate2_deg_s, 20.0);
  const MotionSegment& h = s.motion.segments[1];
  EXPECT_EQ(h.type, SegmentType::kHarmonic);
  EXPECT_EQ(h.yaw.amplitude_deg, 10.0);
  EXPECT_EQ(h.yaw.frequency_hz, 0.0);
  EXPECT_EQ(h.pitch.amplitude_deg, 0.0);
  // An empty segment object is the default segment (a spin).
  EXPECT_EQ(s.motion.segments[2].type, SegmentType::kSpin);
  EXPECT_EQ(s.motion.segments[2].rate_deg_s, 30.0);
}

// ---------------------------------------------------------------------------------------
// apply_override.

Scenario tumble_preset() { return io::load_scenario(std::string(MAGCONE_ASSETS_DIR) + "/scenarios/tumble.json"); }
Scenario spin_preset() { return io::load_scenario(std::string(MAGCONE_ASSETS_DIR) + "/scenarios/spin-x.json"); }

TEST(ApplyOverride, SetsNestedKeysIndicesVectorsEnumsAndBools) {
  const Scenario base = tumble_preset();
  Scenario s = io::apply_override(base, "filter.field_aid.sigma_uT=2.5");
  EXPECT_EQ(s.filter.field_aid.sigma_uT, 2.5);
  // Nothing else changed.
  Scenario expected = base;
  expected.filter.field_aid.sigma_uT = 2.5;
  expect_equal_fields(s, expected);

  s = io::apply_override(base, "motion.segments[0].rate_deg_s=45");
  EXPECT_EQ(s.motion.segments[0].rate_deg_s, 45.0);
  s = io::apply_override(base, "magnetometer.hard_iron_uT=[1,2,3]");
  EXPECT_EQ(s.magnetometer.hard_iron_uT, Vec3(1, 2, 3));
  s = io::apply_override(base, "magnetometer.soft_iron=[[2,0,0],[0,1,0],[0,0,1]]");
  EXPECT_EQ(s.magnetometer.soft_iron(0, 0), 2.0);
  s = io::apply_override(base, "filter.propagation=first_order");
  EXPECT_EQ(s.filter.propagation, Propagation::kFirstOrder);
  s = io::apply_override(base, "filter.propagation=\"first_order\"");
  EXPECT_EQ(s.filter.propagation, Propagation::kFirstOrder);
  s = io::apply_override(base, "filter.field_aid.enabled=true");
  EXPECT_TRUE(s.filter.field_aid.enabled);
  s = io::apply_override(s, "filter.field_aid.enabled=false");
  EXPECT_FALSE(s.filter.field_aid.enabled);
  s = io::apply_override(base, "seed=42");
  EXPECT_EQ(s.seed, 42u);
  s = io::apply_override(base, "name=my run");
  EXPECT_EQ(s.name, "my run");
  s = io::apply_override(base, "motion.segments=[{\"type\":\"static\"},{\"type\":\"spin\",\"rate_deg_s\":10}]");
  ASSERT_EQ(s.motion.segments.size(), 2u);
  EXPECT_EQ(s.motion.segments[1].rate_deg_s, 10.0);
}

// Runs apply_override; returns the SettingsError message, which must start with "--set <path>".
std::string override_error(const Scenario& s, const std::string& assignment, const std::string& path) {
  const std::string msg = settings_error([&] { io::apply_override(s, assignment); });
  EXPECT_TRUE(starts_with(msg, "--set " + path)) << msg;
  return msg;
}

TEST(ApplyOverride, ErrorsNameTheKey) {
  const Scenario base = tumble_preset();
  EXPECT_TRUE(contains(override_error(base, "filter.bogus=1", "filter.bogus"), "unknown key filter.bogus"));
  EXPECT_TRUE(contains(override_error(base, "bogus.x=1", "bogus.x"), "unknown key bogus"));
  EXPECT_TRUE(contains(override_error(base, "motion.segments[1].rate_deg_s=1", "motion.segments[1].rate_deg_s"),
                       "index motion.segments[1] out of range (size 1)"));
  EXPECT_TRUE(contains(override_error(base, "motion.segments[x].rate_deg_s=1", "motion.segments[x].rate_deg_s"),
                       "bad index [x]"));
  EXPECT_TRUE(contains(override_error(base, "motion.segments[-1].rate_deg_s=1", "motion.segments[-1].rate_deg_s"),
                       "bad index [-1]"));
  EXPECT_TRUE(contains(override_error(base, "motion.segments[].rate_deg_s=1", "motion.segments[].rate_deg_s"),
                       "bad index []"));
  EXPECT_TRUE(contains(override_error(base, "motion.segments[0.rate_deg_s=1", "motion.segments[0.rate_deg_s"),
                       "missing ']'"));
  EXPECT_TRUE(contains(override_error(base, "gyro[0]=1", "gyro[0]"), "gyro[0] is not an array"));
  EXPECT_TRUE(contains(override_error(base, "gyro.rate_hz.x=1", "gyro.rate_hz.x"), "gyro.rate_hz.x is not an object"));
  EXPECT_TRUE(contains(override_error(base, "gyro.rate_hz", "gyro.rate_hz"), "expected key.path=value"));
  EXPECT_TRUE(contains(override_error(base, "=5", "=5"), "expected key.path=value"));
  EXPECT_TRUE(contains(override_error(base, "gyro.rate_hz=0", "gyro.rate_hz=0"),
                       "gyro.rate_hz: must be in [1, 10000] Hz, got 0"));
  EXPECT_TRUE(contains(override_error(base, "gyro.rate_hz=fast", "gyro.rate_hz=fast"), "gyro.rate_hz: must be a number"));
  EXPECT_TRUE(contains(override_error(base, "magnetometer.hard_iron_uT=[1,2]", "magnetometer.hard_iron_uT"),
                       "magnetometer.hard_iron_uT: must be an array of 3 numbers"));
  EXPECT_TRUE(contains(override_error(base, "filter.propagation=rk4", "filter.propagation"),
                       "\"rk4\" is not one of \"exact\", \"first_order\""));
  EXPECT_TRUE(contains(override_error(base, "gyro=5", "gyro=5"), "gyro: must be a JSON object"));
  EXPECT_TRUE(contains(override_error(base, "gyro.rate_hz=1e999", "gyro.rate_hz=1e999"), "gyro.rate_hz: must be finite"));
  EXPECT_TRUE(contains(override_error(base, "magnetometer.hard_iron_uT=[0,1e999,0]", "magnetometer.hard_iron_uT"),
                       "must be finite"));
  // Cross-field problems are reported too.
  EXPECT_TRUE(contains(override_error(base, "magnetometer.rate_hz=500", "magnetometer.rate_hz"),
                       "magnetometer.rate_hz: must not exceed gyro.rate_hz"));
  EXPECT_TRUE(contains(override_error(base, "motion.segments[0].axis_body=[0,0,0]", "motion.segments[0].axis_body"),
                       "motion.segments[0].axis_body: must not be the zero vector"));
}

TEST(ApplyOverride, ChangingASegmentTypeThenSettingItsNewKeys) {
  // spin -> tumble: the new keys start at their defaults and can then be set.
  Scenario s = io::apply_override(spin_preset(), "motion.segments[0].type=tumble");
  ASSERT_EQ(s.motion.segments[0].type, SegmentType::kTumble);
  EXPECT_EQ(s.motion.segments[0].rate2_deg_s, MotionSegment{}.rate2_deg_s);
  s = io::apply_override(s, "motion.segments[0].rate2_deg_s=7");
  EXPECT_EQ(s.motion.segments[0].rate2_deg_s, 7.0);
  s = io::apply_override(s, "motion.segments[0].axis2_body=[0,1,0]");
  EXPECT_EQ(s.motion.segments[0].axis2_body, Vec3::UnitY());
  // The shared keys keep their values across the change.
  EXPECT_EQ(s.motion.segments[0].rate_deg_s, spin_preset().motion.segments[0].rate_deg_s);

  // Before the change, the tumble key is not a key of a spin segment.
  EXPECT_TRUE(contains(override_error(spin_preset(), "motion.segments[0].rate2_deg_s=7", "motion.segments[0].rate2_deg_s"),
                       "unknown key motion.segments[0].rate2_deg_s"));

  // tumble -> static and tumble -> harmonic: the keys the new type does not use go away.
  const Scenario st = io::apply_override(tumble_preset(), "motion.segments[0].type=static");
  EXPECT_EQ(st.motion.segments[0].type, SegmentType::kStatic);
  EXPECT_EQ(st.motion.segments[0].duration_s, 60.0);
  EXPECT_TRUE(contains(override_error(st, "motion.segments[0].rate_deg_s=5", "motion.segments[0].rate_deg_s"),
                       "unknown key motion.segments[0].rate_deg_s"));
  Scenario h = io::apply_override(tumble_preset(), "motion.segments[0].type=harmonic");
  ASSERT_EQ(h.motion.segments[0].type, SegmentType::kHarmonic);
  h = io::apply_override(h, "motion.segments[0].yaw.amplitude_deg=20");
  EXPECT_EQ(h.motion.segments[0].yaw.amplitude_deg, 20.0);
  // tumble -> spin keeps the primary axis and rate.
  const Scenario sp = io::apply_override(tumble_preset(), "motion.segments[0].type=spin");
  EXPECT_EQ(sp.motion.segments[0].type, SegmentType::kSpin);
  EXPECT_EQ(sp.motion.segments[0].rate_deg_s, tumble_preset().motion.segments[0].rate_deg_s);
  // A bad type name is still reported with its key path.
  EXPECT_TRUE(contains(override_error(tumble_preset(), "motion.segments[0].type=wobble", "motion.segments[0].type"),
                       "motion.segments[0].type: \"wobble\" is not one of"));
}

// ---------------------------------------------------------------------------------------
// CSV reader.

std::string csv_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const io::CsvError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
    return "<wrong exception type>";
  }
  ADD_FAILURE() << "no exception";
  return "<no exception>";
}

TEST(Csv, ParsesAGoodTable) {
  const io::CsvTable t = io::parse_csv("t_s, mag_x_uT ,\"mag_y_uT\"\r\n0,1.5,-2e1\r\n\r\n0.01, 3 ,4.25\n", "good.csv");
  EXPECT_EQ(t.source, "good.csv");
  ASSERT_EQ(t.header, (std::vector<std::string>{"t_s", "mag_x_uT", "mag_y_uT"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0], (std::vector<double>{0.0, 1.5, -20.0}));
  EXPECT_EQ(t.rows[1], (std::vector<double>{0.01, 3.0, 4.25}));
  EXPECT_EQ(t.line_of_row, (std::vector<std::size_t>{2, 4}));
  EXPECT_EQ(t.column("mag_y_uT"), 2);
  EXPECT_EQ(t.column("mag_z_uT"), -1);
}

TEST(Csv, RaggedRowNamesTheLine) {
  const std::string msg = csv_error([] { io::parse_csv("a,b\n1,2\n3\n", "r.csv"); });
  EXPECT_TRUE(starts_with(msg, "r.csv:3: expected 2 columns, found 1")) << msg;
  const std::string longer = csv_error([] { io::parse_csv("a,b\n1,2,3\n", "r.csv"); });
  EXPECT_TRUE(starts_with(longer, "r.csv:2: expected 2 columns, found 3")) << longer;
}

TEST(Csv, UnparseableNumberNamesLineAndColumn) {
  const std::string msg = csv_error([] { io::parse_csv("a,mag_y_uT\n1,2\n3,4x\n", "u.csv"); });
  EXPECT_TRUE(starts_with(msg, "u.csv:3: column 2 (mag_y_uT): cannot parse '4x'")) << msg;
  const std::string word = csv_error([] { io::parse_csv("a,b\nabc,2\n", "u.csv"); });
  EXPECT_TRUE(starts_with(word, "u.csv:2: column 1 (a): cannot parse 'abc'")) << word;
}

TEST(Csv, NanRejectedUnlessAllowed) {
  for (const char* cell : {"nan", "NaN", "NAN", ""}) {
    const std::string text = std::string("a,b\n1,") + cell + "\n";
    const std::string msg = csv_error([&] { io::parse_csv(text, "n.csv"); });
    EXPECT_TRUE(starts_with(msg, "n.csv:2: column 2 (b): ")) << msg;
    const io::CsvTable t = io::parse_csv(text, "n.csv", true);
    ASSERT_EQ(t.rows.size(), 1u);
    EXPECT_EQ(t.rows[0][0], 1.0);
    EXPECT_TRUE(std::isnan(t.rows[0][1])) << cell;
  }
}

TEST(Csv, InfinityRejectedEvenWithNanAllowed) {
  for (const char* cell : {"inf", "-inf", "Infinity", "1e999"}) {
    for (bool allow_nan : {false, true}) {
      const std::string text = std::string("a,b\n") + cell + ",1\n";
      const std::string msg = csv_error([&] { io::parse_csv(text, "i.csv", allow_nan); });
      EXPECT_TRUE(starts_with(msg, "i.csv:2: column 1 (a): ")) << msg;
      EXPECT_TRUE(contains(msg, "not finite")) << msg;
    }
  }
}

TEST(Csv, EmptyFileAndHeaderOnly) {
  EXPECT_TRUE(starts_with(csv_error([] { io::parse_csv("", "e.csv"); }), "e.csv: empty file"));
  EXPECT_TRUE(starts_with(csv_error([] { io::parse_csv("\n  \n", "e.csv"); }), "e.csv: empty file"));
  EXPECT_TRUE(starts_with(csv_error([] { io::parse_csv("a,b,c\n", "h.csv"); }), "h.csv: no data rows"));
  EXPECT_TRUE(starts_with(csv_error([] { io::parse_csv("a,,c\n1,2,3\n", "h.csv"); }), "h.csv:1: column 2 has an empty name"));
}

using CsvFiles = TempDir;

TEST_F(CsvFiles, ReadCsvReadsAFileAndNamesItInErrors) {
  const std::string good = write("good.csv", "x,y\n1,2\n3,4\n");
  const io::CsvTable t = io::read_csv(good);
  EXPECT_EQ(t.source, good);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[1][1], 4.0);
  const std::string bad = write("bad.csv", "x,y\n1,2\n3,oops\n");
  EXPECT_TRUE(starts_with(csv_error([&] { io::read_csv(bad); }), bad + ":3: column 2 (y): cannot parse 'oops'"));
  const std::string missing = (dir_ / "missing.csv").string();
  EXPECT_TRUE(starts_with(csv_error([&] { io::read_csv(missing); }), missing + ": cannot open"));
}

// ---------------------------------------------------------------------------------------
// Summary JSON and the CSV writer.

Summary short_tumble_summary() {
  Scenario s = tumble_preset();
  s.duration_s = 5.0;
  s.metrics.final_window_s = 2.0;
  Simulation sim(s);
  sim.run();
  return sim.summary();
}

TEST(SummaryJson, HasEveryKeyWithTheSummaryValues) {
  const Summary sum = short_tumble_summary();
  const Json j = io::summary_to_json(sum);
  for (const char* k : {"final_window_s", "heading_err_final_rms_deg", "heading_err_raw_final_rms_deg",
                        "pitch_err_final_rms_deg", "roll_err_final_rms_deg", "tilt_err_final_rms_deg", "nees_final_mean",
                        "hard_iron_true_uT", "hard_iron_est_uT", "hard_iron_3sigma_uT", "hard_iron_err_uT",
                        "convergence_threshold_deg", "convergence_time_s", "observability", "samples"})
    EXPECT_TRUE(j.contains(k)) << "missing " << k;
  EXPECT_EQ(j.at("samples").get<std::size_t>(), 501u);
  EXPECT_EQ(j.at("samples").get<std::size_t>(), sum.samples);
  EXPECT_DOUBLE_EQ(j.at("heading_err_final_rms_deg").get<double>(), sum.heading_err_final_rms_deg);
  EXPECT_DOUBLE_EQ(j.at("hard_iron_err_uT").get<double>(), sum.hard_iron_err_uT);
  for (const char* k : {"hard_iron_true_uT", "hard_iron_est_uT", "hard_iron_3sigma_uT"}) ASSERT_EQ(j.at(k).size(), 3u) << k;
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(j["hard_iron_true_uT"][i].get<double>(), sum.hard_iron_true_uT[i]);
    EXPECT_DOUBLE_EQ(j["hard_iron_est_uT"][i].get<double>(), sum.hard_iron_est_uT[i]);
  }
  EXPECT_EQ(j["hard_iron_true_uT"], Json::array({15.0, -10.0, 25.0}));

  const Json& o = j.at("observability");
  for (const char* k : {"valid", "window_samples", "threshold_deg", "rank", "case", "case_description", "singular_values",
                        "spread_deg", "unobservable_directions", "rank_aided", "singular_values_aided",
                        "unobservable_directions_aided"})
    EXPECT_TRUE(o.contains(k)) << "missing observability." << k;
  EXPECT_EQ(o.at("rank").get<int>(), sum.observability.rank);
  EXPECT_EQ(o.at("rank").get<int>(), 6);
  EXPECT_EQ(o.at("case"), "changing_axis");
  EXPECT_EQ(o.at("singular_values").size(), 6u);
  EXPECT_EQ(o.at("spread_deg").size(), 3u);
  EXPECT_TRUE(o.at("unobservable_directions").is_array());
  EXPECT_EQ(o.at("unobservable_directions").size(), 0u);
  EXPECT_EQ(o.at("rank_aided").get<int>(), sum.observability.rank_aided);
}

TEST(SummaryJson, ConvergenceTimeIsNullUnlessConverged) {
  Summary s;
  s.converged = false;
  s.convergence_time_s = 12.0;
  EXPECT_TRUE(io::summary_to_json(s).at("convergence_time_s").is_null());
  s.converged = true;
  EXPECT_EQ(io::summary_to_json(s).at("convergence_time_s").get<double>(), 12.0);
  // Non-finite figures become null rather than invalid JSON.
  s.heading_err_final_rms_deg = std::nan("");
  s.nees_final_mean = HUGE_VAL;
  const Json j = io::summary_to_json(s);
  EXPECT_TRUE(j.at("heading_err_final_rms_deg").is_null());
  EXPECT_TRUE(j.at("nees_final_mean").is_null());
  EXPECT_TRUE(Json::parse(j.dump()).is_object());
}

TEST(SummaryJson, UnobservableDirectionsOfAStaticRunAreSixVectorsWithPositiveLargestComponent) {
  Scenario s = io::load_scenario(std::string(MAGCONE_ASSETS_DIR) + "/scenarios/static.json");
  s.duration_s = 5.0;
  Simulation sim(s);
  sim.run();
  const Json o = io::summary_to_json(sim.summary()).at("observability");
  EXPECT_EQ(o.at("rank").get<int>(), 3);
  EXPECT_EQ(o.at("case"), "no_rotation");
  ASSERT_EQ(o.at("unobservable_directions").size(), 3u);
  for (const Json& d : o.at("unobservable_directions")) {
    ASSERT_EQ(d.size(), 6u);
    double largest = 0.0, norm2 = 0.0;
    for (const Json& c : d) {
      const double v = c.get<double>();
      if (std::abs(v) > std::abs(largest)) largest = v;
      norm2 += v * v;
    }
    EXPECT_GT(largest, 0.0);
    EXPECT_NEAR(norm2, 1.0, 1e-9);
  }
}

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream is(line);
  while (std::getline(is, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

TEST(CsvWriter, HeaderAndRowsHaveTheSameColumns) {
  std::ostringstream header;
  io::write_csv_header(header);
  const std::string h = header.str();
  ASSERT_FALSE(h.empty());
  EXPECT_EQ(h.back(), '\n');
  const auto names = split_commas(h.substr(0, h.size() - 1));
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size()) << "duplicate column names";
  EXPECT_EQ(names.front(), "t_s");

  Scenario s = tumble_preset();
  s.duration_s = 1.0;
  Simulation sim(s);
  int rows = 0;
  while (sim.step()) {
    std::ostringstream row;
    io::write_csv_row(row, sim.snapshot(), sim.observability());
    const std::string r = row.str();
    ASSERT_EQ(r.back(), '\n');
    ASSERT_EQ(std::count(r.begin(), r.end(), '\n'), 1);
    const auto cells = split_commas(r.substr(0, r.size() - 1));
    ASSERT_EQ(cells.size(), names.size()) << r;
    for (const auto& c : cells) ASSERT_FALSE(c.empty()) << r;
    const auto it = std::find(names.begin(), names.end(), "obs_case");
    ASSERT_NE(it, names.end());
    const std::string obs_case = cells[static_cast<std::size_t>(it - names.begin())];
    EXPECT_TRUE(obs_case == "no_rotation" || obs_case == "single_axis" || obs_case == "changing_axis") << obs_case;
    EXPECT_DOUBLE_EQ(std::stod(cells[0]), sim.snapshot().t_s);
    ++rows;
  }
  EXPECT_EQ(rows, 101);
}

}  // namespace
}  // namespace magcone
