// magcone-cli: the headless front end over the core's stepping API (run, tune-q, tune-r,
// settings, presets). Exit codes: 0 success, 1 bad input (scenario, CSV, values), 2 bad
// command line, 3 output file could not be written.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "magcone/io/csv.hpp"
#include "magcone/io/recording_io.hpp"
#include "magcone/io/replay_io.hpp"
#include "magcone/io/scenario_io.hpp"
#include "magcone/settings_table.hpp"
#include "magcone/replay.hpp"
#include "magcone/simulation.hpp"
#include "magcone/tuning.hpp"
#include "magcone/wmm.hpp"

namespace fs = std::filesystem;
using namespace magcone;
using magcone::io::Json;

namespace {

constexpr int kExitInput = 1;
constexpr int kExitUsage = 2;
constexpr int kExitOutput = 3;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const char* kHelp = R"(magcone-cli: headless runs of the magcone estimator (hard-iron Kalman filter)

usage:
  magcone-cli run (SCENARIO.json | --preset NAME) [--set KEY=VALUE ...]
                  [--csv OUT.csv] [--csv-every N] [--summary OUT.json] [--quiet]
      Runs the scenario to its end. Prints a short report; --summary writes the summary
      JSON ("-" for stdout), --csv the time series (every N-th sample, default 1).
  magcone-cli tune-q [SCENARIO.json | --preset NAME] [--set KEY=VALUE ...]
      Q by the paper's Fig. 3 Monte Carlo, with the scenario's gyro, field, propagation
      and "tuning" settings (tuning.trajectories, tuning.duration_s, tuning.seed, ...).
      Prints JSON: q_uT2 (D_pred), its spread over trajectories, min, max.
  magcone-cli tune-r --csv STATIC.csv [--columns X,Y,Z] [--scale S]
  magcone-cli tune-r (SCENARIO.json | --preset NAME) [--set KEY=VALUE ...] [--duration S]
      R by the three-sigma rule from a static magnetometer record: a CSV with a header
      (columns mag_x_uT, mag_y_uT, mag_z_uT by default; --columns picks others, --scale
      multiplies them into uT, e.g. 100 for gauss), or a static record simulated from the
      scenario's magnetometer (its motion is replaced by rest). Prints JSON.
  magcone-cli replay PATH --format broad|sunsided|xio|generic [--t-from S] [--t-to S]
                  [--settle S] [--gyro-bias none|detect|FROM:TO|X,Y,Z] [--field-aid]
                  [--settings REPLAY.json] [--set KEY=VALUE ...] [--keep-held-mag|--drop-held-mag]
                  [--summary OUT.json] [--csv OUT.csv] [--csv-every N] [--quiet]
      Replays a recording through the same filter (propagate on every gyro sample,
      update on every new magnetometer sample), beside the baselines (uncompensated,
      sphere fit, ellipsoid fit, complementary filter). With ground truth (broad, generic
      with q_*) it scores heading and inclination errors over [t-from + settle, t-to].
      --gyro-bias: removal from a detected rest period (default), a given period FROM:TO
      (s), a value X,Y,Z (deg/s, core body axes) or none. --set keys are those of
      `magcone-cli replay-settings` (e.g. earth_field.magnitude_uT=44, filter.field_aid.enabled=true).
      Formats: see README ("Recordings").
  magcone-cli replay-settings [--markdown]
      The default replay settings as JSON (a template for --settings), or with --markdown
      every key with unit, default, range and meaning.
  magcone-cli wmm --lat DEG --lon DEG [--alt-m M] [--year Y | --date YYYY-MM-DD]
      The WMM2025 field at a place and date (default date 2026-07-01, altitude 0):
      magnitude, inclination, declination and the NED vector, as JSON. A scenario uses it
      with earth_field.source=wmm and earth_field.latitude_deg etc.
  magcone-cli settings [--markdown]
      Every scenario key with unit, default, range and meaning.
  magcone-cli presets
      The preset scenarios with their descriptions.
  magcone-cli --help | help      This text.   magcone-cli --version

  --set KEY=VALUE   override one scenario key, e.g. --set filter.field_aid.enabled=true,
                    --set magnetometer.hard_iron_uT=[0,0,30], --set motion.segments[0].rate_deg_s=45
  --preset NAME     a scenario from the presets folder (MAGCONE_ASSETS or the built-in path)

exit codes: 0 ok, 1 bad input (scenario, CSV, values), 2 bad command line, 3 cannot write output
)";

fs::path assets_dir() {
  if (const char* env = std::getenv("MAGCONE_ASSETS")) return env;
  return MAGCONE_ASSETS_DIR;
}

fs::path preset_path(const std::string& name) {
  const fs::path p = assets_dir() / "scenarios" / (name + ".json");
  if (!fs::exists(p)) {
    std::string names;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(assets_dir() / "scenarios", ec))
      if (e.path().extension() == ".json") names += " " + e.path().stem().string();
    throw UsageError("unknown preset '" + name + "' (presets:" + names + ")");
  }
  return p;
}

// Parsed command line: positional arguments and options (repeatable --set).
struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> options;
  std::vector<std::string> sets;
  bool has(const std::string& k) const { return options.count(k) != 0; }
  std::string get(const std::string& k) const { return options.at(k); }
};

Args parse_args(int argc, char** argv, int first, const std::vector<std::string>& valued,
                const std::vector<std::string>& flags) {
  Args a;
  for (int i = first; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "--set") {
      if (i + 1 >= argc) throw UsageError("--set needs KEY=VALUE");
      a.sets.push_back(argv[++i]);
    } else if (std::find(valued.begin(), valued.end(), s) != valued.end()) {
      if (i + 1 >= argc) throw UsageError(s + " needs a value");
      a.options[s] = argv[++i];
    } else if (std::find(flags.begin(), flags.end(), s) != flags.end()) {
      a.options[s] = "1";
    } else if (s.size() > 1 && s[0] == '-') {
      throw UsageError("unknown option " + s);
    } else {
      a.positional.push_back(s);
    }
  }
  return a;
}

double parse_double(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v)) throw UsageError(flag + ": '" + text + "' is not a finite number");
  return v;
}

long parse_long(const std::string& flag, const std::string& text, long min) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (end == text.c_str() || *end != '\0' || v < min)
    throw UsageError(flag + ": '" + text + "' must be an integer >= " + std::to_string(min));
  return v;
}

// Scenario from a positional file or --preset, with --set overrides applied in order.
std::optional<Scenario> scenario_from(const Args& a, bool required) {
  if (a.positional.size() > 1) throw UsageError("expected one scenario file, got " + std::to_string(a.positional.size()));
  if (!a.positional.empty() && a.has("--preset")) throw UsageError("give a scenario file or --preset, not both");
  std::optional<Scenario> s;
  if (!a.positional.empty()) s = io::load_scenario(a.positional[0]);
  if (a.has("--preset")) s = io::load_scenario(preset_path(a.get("--preset")).string());
  if (!s) {
    if (required) throw UsageError("no scenario: give SCENARIO.json or --preset NAME");
    if (!a.sets.empty()) s = Scenario{};
  }
  for (const auto& set : a.sets) s = io::apply_override(*s, set);
  return s;
}

void write_text(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::cout << text;
    return;
  }
  std::ofstream out(path, std::ios::binary);
  if (!out) throw OutputError(path + ": cannot open for writing");
  out << text;
  if (!out) throw OutputError(path + ": write error");
}

int cmd_run(int argc, char** argv) {
  const Args a = parse_args(argc, argv, 2, {"--preset", "--csv", "--csv-every", "--summary"}, {"--quiet"});
  Scenario scenario = *scenario_from(a, true);
  const long every = a.has("--csv-every") ? parse_long("--csv-every", a.get("--csv-every"), 1) : 1;

  std::ofstream csv;
  if (a.has("--csv")) {
    csv.open(a.get("--csv"), std::ios::binary);
    if (!csv) throw OutputError(a.get("--csv") + ": cannot open for writing");
    io::write_csv_header(csv);
  }
  Simulation sim(scenario);
  const auto t0 = std::chrono::steady_clock::now();
  while (sim.step()) {
    if (csv.is_open() && (sim.snapshot().index % static_cast<std::size_t>(every) == 0 || sim.done()))
      io::write_csv_row(csv, sim.snapshot(), sim.observability());
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (csv.is_open()) {
    csv.flush();
    if (!csv) throw OutputError(a.get("--csv") + ": write error");
  }
  const Summary sum = sim.summary();
  Json j = io::summary_to_json(sum);
  j["scenario"] = scenario.name;
  j["wall_time_s"] = wall;
  if (a.has("--summary")) write_text(a.get("--summary"), j.dump(2) + "\n");
  if (!a.has("--quiet") && !(a.has("--summary") && a.get("--summary") == "-")) {
    const auto& o = sum.observability;
    std::printf("scenario %s: %zu samples in %.3f s (%.0f samples/s)\n", scenario.name.c_str(), sum.samples, wall,
                sum.samples / std::max(wall, 1e-9));
    std::printf("heading error, last %.1f s RMS: filter %.3f deg, uncompensated %.3f deg\n", sum.final_window_s,
                sum.heading_err_final_rms_deg, sum.heading_err_raw_final_rms_deg);
    std::printf("pitch %.3f deg, roll %.3f deg RMS\n", sum.pitch_err_final_rms_deg, sum.roll_err_final_rms_deg);
    std::printf("hard iron: true [%.2f %.2f %.2f] uT, estimated [%.2f %.2f %.2f] uT, error %.3f uT\n",
                sum.hard_iron_true_uT.x(), sum.hard_iron_true_uT.y(), sum.hard_iron_true_uT.z(), sum.hard_iron_est_uT.x(),
                sum.hard_iron_est_uT.y(), sum.hard_iron_est_uT.z(), sum.hard_iron_err_uT);
    if (sum.converged)
      std::printf("converged (heading error < %.2f deg from then on) at %.2f s\n", sum.convergence_threshold_deg,
                  sum.convergence_time_s);
    else
      std::printf("not converged (heading error ends above %.2f deg)\n", sum.convergence_threshold_deg);
    std::printf("observability (last %d samples): rank %d (%s), with |T|=B aid rank %d\n", o.window_samples, o.rank,
                case_name(o.observability_case), o.rank_aided);
  }
  return 0;
}

int cmd_tune_q(int argc, char** argv) {
  const Args a = parse_args(argc, argv, 2, {"--preset"}, {});
  const Scenario s = scenario_from(a, false).value_or(Scenario{});
  const QTuneResult q = tune_q_monte_carlo(s.tuning, s.gyro, s.earth_field, s.filter.propagation);
  Json j{{"q_uT2", q.q_uT2},
         {"spread_uT2", q.spread_uT2},
         {"min_uT2", q.min_uT2},
         {"max_uT2", q.max_uT2},
         {"mean_error_uT", Json::array({q.mean_error_uT.x(), q.mean_error_uT.y(), q.mean_error_uT.z()})},
         {"trajectories", s.tuning.trajectories},
         {"steps", q.steps},
         {"dt_s", 1.0 / s.gyro.rate_hz},
         {"propagation", propagation_choices().name_of(s.filter.propagation)},
         {"current_q_uT2", s.filter.q_uT2}};
  std::cout << j.dump(2) << "\n";
  return 0;
}

Json r_json(const RTuneResult& r, const std::string& source) {
  auto v = [](const Vec3& x) { return Json::array({x.x(), x.y(), x.z()}); };
  return Json{{"source", source},
              {"samples", r.samples},
              {"r_uT", r.r_uT},
              {"sigma_three_sigma_uT", v(r.sigma_three_sigma_uT)},
              {"sample_std_uT", v(r.sample_std_uT)},
              {"max_deviation_uT", v(r.max_deviation_uT)},
              {"mean_uT", v(r.mean_uT)}};
}

int cmd_tune_r(int argc, char** argv) {
  const Args a = parse_args(argc, argv, 2, {"--preset", "--csv", "--columns", "--scale", "--duration"}, {});
  std::vector<Vec3> m;
  std::string source;
  if (a.has("--csv")) {
    if (!a.positional.empty() || a.has("--preset") || !a.sets.empty() || a.has("--duration"))
      throw UsageError("tune-r: --csv takes no scenario, --set or --duration");
    std::vector<std::string> cols{"mag_x_uT", "mag_y_uT", "mag_z_uT"};
    if (a.has("--columns")) {
      cols.clear();
      std::string list = a.get("--columns"), item;
      std::stringstream ss(list);
      while (std::getline(ss, item, ',')) cols.push_back(item);
      if (cols.size() != 3) throw UsageError("--columns: expected three names X,Y,Z, got '" + list + "'");
    }
    const double scale = a.has("--scale") ? parse_double("--scale", a.get("--scale")) : 1.0;
    const io::CsvTable t = io::read_csv(a.get("--csv"), false, cols);
    const int idx[3] = {t.column(cols[0]), t.column(cols[1]), t.column(cols[2])};
    for (const auto& row : t.rows) m.emplace_back(row[idx[0]] * scale, row[idx[1]] * scale, row[idx[2]] * scale);
    source = a.get("--csv");
  } else {
    if (a.has("--columns") || a.has("--scale")) throw UsageError("tune-r: --columns and --scale go with --csv");
    Scenario s = *scenario_from(a, true);
    if (a.has("--duration")) {
      s.duration_s = parse_double("--duration", a.get("--duration"));
      if (s.duration_s <= 0.0) throw UsageError("--duration must be positive");
    }
    MotionSegment rest;
    rest.type = SegmentType::kStatic;
    s.motion.segments = {rest};
    Simulation sim(s);
    while (sim.step())
      if (sim.snapshot().sensors.has_mag) m.push_back(sim.snapshot().sensors.mag_body_uT);
    source = "simulated static record of scenario " + s.name;
  }
  Json j = r_json(tune_r_three_sigma(m), source);
  std::cout << j.dump(2) << "\n";
  return 0;
}

std::vector<double> parse_list(const std::string& flag, const std::string& text, char sep) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, sep)) out.push_back(parse_double(flag, item));
  return out;
}

int cmd_replay(int argc, char** argv) {
  const Args a = parse_args(argc, argv, 2,
                            {"--format", "--t-from", "--t-to", "--settle", "--gyro-bias", "--settings", "--summary", "--csv",
                             "--csv-every"},
                            {"--field-aid", "--keep-held-mag", "--drop-held-mag", "--quiet"});
  if (a.positional.size() != 1) throw UsageError("replay needs one recording PATH");
  if (!a.has("--format")) throw UsageError("replay needs --format broad|sunsided|xio|generic");
  io::RecordingFormat format;
  try {
    format = io::parse_recording_format(a.get("--format"));
  } catch (const io::RecordingError& e) {
    throw UsageError(std::string("--format: ") + e.what());
  }
  if (a.has("--keep-held-mag") && a.has("--drop-held-mag")) throw UsageError("--keep-held-mag and --drop-held-mag exclude each other");
  ReplaySettings settings = a.has("--settings") ? io::load_replay_settings(a.get("--settings")) : ReplaySettings{};
  for (const auto& set : a.sets) settings = io::apply_override(settings, set);
  if (a.has("--t-from")) settings.t_from_s = parse_double("--t-from", a.get("--t-from"));
  if (a.has("--t-to")) settings.t_to_s = parse_double("--t-to", a.get("--t-to"));
  if (a.has("--settle")) {
    settings.settle_s = parse_double("--settle", a.get("--settle"));
    if (settings.settle_s < 0.0) throw UsageError("--settle must not be negative");
  }
  if (settings.t_to_s <= settings.t_from_s) throw UsageError("--t-to must be after --t-from");
  if (a.has("--field-aid")) settings.filter.field_aid.enabled = true;
  if (a.has("--gyro-bias")) {
    const std::string g = a.get("--gyro-bias");
    GyroBiasSettings& b = settings.gyro_bias;
    if (g == "none") {
      b.mode = GyroBiasMode::kNone;
    } else if (g == "detect") {
      b.mode = GyroBiasMode::kDetect;
    } else if (g.find(':') != std::string::npos) {
      const auto w = parse_list("--gyro-bias", g, ':');
      if (w.size() != 2 || w[1] <= w[0]) throw UsageError("--gyro-bias FROM:TO needs FROM < TO, got '" + g + "'");
      b.mode = GyroBiasMode::kWindow;
      b.window_from_s = w[0];
      b.window_to_s = w[1];
    } else {
      const auto v = parse_list("--gyro-bias", g, ',');
      if (v.size() != 3) throw UsageError("--gyro-bias: expected none, detect, FROM:TO or X,Y,Z, got '" + g + "'");
      b.mode = GyroBiasMode::kValue;
      b.value_deg_s = Vec3(v[0], v[1], v[2]);
    }
  }
  const long every = a.has("--csv-every") ? parse_long("--csv-every", a.get("--csv-every"), 1) : 1;
  io::RecordingLoadOptions load;
  if (a.has("--keep-held-mag")) load.drop_held_mag = false;
  if (a.has("--drop-held-mag")) load.drop_held_mag = true;

  const auto t0 = std::chrono::steady_clock::now();
  const Recording rec = io::load_recording(a.positional[0], format, load);
  const auto t1 = std::chrono::steady_clock::now();
  std::ofstream csv;
  if (a.has("--csv")) {
    csv.open(a.get("--csv"), std::ios::binary);
    if (!csv) throw OutputError(a.get("--csv") + ": cannot open for writing");
    io::write_replay_csv_header(csv);
  }
  Replay replay(rec, settings);
  std::size_t n = 0;
  const auto t2 = std::chrono::steady_clock::now();
  while (replay.step()) {
    if (csv.is_open() && (n++ % static_cast<std::size_t>(every) == 0 || replay.done()))
      io::write_replay_csv_row(csv, replay.snapshot(), replay.observability());
  }
  const auto t3 = std::chrono::steady_clock::now();
  if (csv.is_open()) {
    csv.flush();
    if (!csv) throw OutputError(a.get("--csv") + ": write error");
  }
  const ReplaySummary sum = replay.summary();
  const double parse_s = std::chrono::duration<double>(t1 - t0).count();
  const double run_s = std::chrono::duration<double>(t3 - t2).count();
  Json j = io::replay_summary_to_json(sum);
  j["parse_time_s"] = parse_s;
  j["wall_time_s"] = run_s;
  j["samples_per_s"] = sum.samples / std::max(run_s, 1e-9);
  if (a.has("--summary")) write_text(a.get("--summary"), j.dump(2) + "\n");
  if (!a.has("--quiet") && !(a.has("--summary") && a.get("--summary") == "-")) {
    std::printf("recording %s (%s): %zu gyro + %zu magnetometer samples in [%.2f, %.2f] s\n", sum.source.c_str(),
                sum.format.c_str(), sum.imu_samples, sum.mag_samples, sum.t_from_s, sum.t_to_s);
    std::printf("parsed in %.3f s; replayed %zu samples in %.3f s (%.2f million samples/s)\n", parse_s, sum.samples, run_s,
                sum.samples / std::max(run_s, 1e-9) / 1e6);
    std::printf("gyro bias: %s [%.3f %.3f %.3f] deg/s (%s)\n", gyro_bias_mode_choices().name_of(sum.gyro_bias.mode),
                deg(sum.gyro_bias.bias_rad_s.x()), deg(sum.gyro_bias.bias_rad_s.y()), deg(sum.gyro_bias.bias_rad_s.z()),
                sum.gyro_bias.note.c_str());
    if (sum.has_truth) {
      std::printf("heading RMSE after %.1f s: %.2f deg (filter alone %.2f deg, trusted %.0f %% of the time), inclination %.2f deg (%zu reference samples)\n",
                  sum.settle_s, sum.heading_rmse_deg, sum.heading_rmse_filter_deg, 100.0 * sum.filter_heading_share,
                  sum.inclination_rmse_deg, sum.truth_samples_scored);
      for (const auto& b : sum.baselines)
        if (b.available) std::printf("  baseline %-14s heading RMSE %.2f deg\n", b.name.c_str(), b.heading_rmse_deg);
    } else {
      std::printf("no ground truth: no heading errors\n");
    }
    std::printf("hard iron estimate [%.2f %.2f %.2f] uT (3-sigma [%.2f %.2f %.2f])\n", sum.hard_iron_est_uT.x(),
                sum.hard_iron_est_uT.y(), sum.hard_iron_est_uT.z(), sum.hard_iron_3sigma_uT.x(), sum.hard_iron_3sigma_uT.y(),
                sum.hard_iron_3sigma_uT.z());
    for (const auto& b : sum.baselines)
      if (b.available && (b.name == "sphere_fit" || b.name == "ellipsoid_fit"))
        std::printf("  %-14s offset [%.2f %.2f %.2f] uT, radius %.2f uT\n", b.name.c_str(), b.offset_uT.x(), b.offset_uT.y(),
                    b.offset_uT.z(), b.radius_uT);
    std::printf("observability (last window): rank %d (%s), with |T|=B aid rank %d; over the run %d..%d\n",
                sum.observability.rank, case_name(sum.observability.observability_case), sum.observability.rank_aided,
                sum.observability_rank_min, sum.observability_rank_max);
    std::printf("share of the run: no rotation %.0f %%, single axis %.0f %%, changing axis %.0f %% (mostly %s)\n",
                100 * sum.case_share[0], 100 * sum.case_share[1], 100 * sum.case_share[2], case_name(sum.dominant_case));
  }
  return 0;
}

int cmd_replay_settings(int argc, char** argv) {
  const Args a = parse_args(argc, argv, 2, {}, {"--markdown"});
  if (!a.positional.empty()) throw UsageError("replay-settings takes no arguments");
  if (a.has("--markdown"))
    std::cout << replay_settings_markdown();
  else
    std::cout << io::to_json(ReplaySettings{}).dump(2) << "\n";
  return 0;
}

int cmd_wmm(int argc, char** argv) {
  const Args a = parse_args(argc, argv, 2, {"--lat", "--lon", "--alt-m", "--year", "--date"}, {});
  if (!a.positional.empty()) throw UsageError("wmm takes options only");
  if (!a.has("--lat") || !a.has("--lon")) throw UsageError("wmm needs --lat and --lon");
  if (a.has("--year") && a.has("--date")) throw UsageError("give --year or --date, not both");
  double year = 2026.5;
  if (a.has("--year")) year = parse_double("--year", a.get("--year"));
  if (a.has("--date")) {
    int y = 0, m = 0, d = 0;
    char tail = 0;
    if (std::sscanf(a.get("--date").c_str(), "%d-%d-%d%c", &y, &m, &d, &tail) != 3 || m < 1 || m > 12 || d < 1 || d > 31)
      throw UsageError("--date: expected YYYY-MM-DD, got '" + a.get("--date") + "'");
    year = decimal_year(y, m, d);
  }
  const double lat = parse_double("--lat", a.get("--lat")), lon = parse_double("--lon", a.get("--lon"));
  const double alt = a.has("--alt-m") ? parse_double("--alt-m", a.get("--alt-m")) : 0.0;
  const GeomagneticField g = wmm2025(lat, lon, alt, year);  // range errors: std::invalid_argument, exit 1
  Json j{{"model", "WMM2025"},
         {"latitude_deg", lat},
         {"longitude_deg", lon},
         {"altitude_m", alt},
         {"decimal_year", year},
         {"magnitude_uT", g.magnitude_uT},
         {"horizontal_uT", g.horizontal_uT},
         {"inclination_deg", g.inclination_deg},
         {"declination_deg", g.declination_deg},
         {"field_ned_uT", Json::array({g.field_ned_uT.x(), g.field_ned_uT.y(), g.field_ned_uT.z()})}};
  std::cout << j.dump(2) << "\n";
  return 0;
}

int cmd_settings(int argc, char** argv) {
  const Args a = parse_args(argc, argv, 2, {}, {"--markdown"});
  if (!a.positional.empty()) throw UsageError("settings takes no arguments");
  if (a.has("--markdown")) {
    std::cout << settings_markdown();
  } else {
    for (const auto& r : settings_rows())
      std::printf("%-46s %-14s %-22s %s\n", r.path.c_str(), r.unit.c_str(), r.default_value.c_str(), r.doc.c_str());
  }
  return 0;
}

int cmd_presets() {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(assets_dir() / "scenarios", ec))
    if (e.path().extension() == ".json") files.push_back(e.path());
  if (ec) throw io::SettingsError((assets_dir() / "scenarios").string() + ": cannot list presets: " + ec.message());
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) { return a.stem() < b.stem(); });
  for (const auto& f : files) {
    const Scenario s = io::load_scenario(f.string());
    std::printf("%-18s %s\n", f.stem().string().c_str(), s.description.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fputs(kHelp, stderr);
    return kExitUsage;
  }
  const std::string cmd = argv[1];
  try {
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::fputs(kHelp, stdout);
      return 0;
    }
    if (cmd == "--version") {
      std::printf("magcone-cli %s\n", MAGCONE_VERSION);
      return 0;
    }
    for (int i = 2; i < argc; ++i) {
      if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
        std::fputs(kHelp, stdout);
        return 0;
      }
    }
    if (cmd == "run") return cmd_run(argc, argv);
    if (cmd == "tune-q") return cmd_tune_q(argc, argv);
    if (cmd == "tune-r") return cmd_tune_r(argc, argv);
    if (cmd == "settings") return cmd_settings(argc, argv);
    if (cmd == "replay") return cmd_replay(argc, argv);
    if (cmd == "replay-settings") return cmd_replay_settings(argc, argv);
    if (cmd == "wmm") return cmd_wmm(argc, argv);
    if (cmd == "presets") return cmd_presets();
    throw UsageError("unknown command '" + cmd + "' (run, replay, tune-q, tune-r, wmm, settings, replay-settings, presets, --help)");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "magcone-cli: %s\n(see magcone-cli --help)\n", e.what());
    return kExitUsage;
  } catch (const OutputError& e) {
    std::fprintf(stderr, "magcone-cli: %s\n", e.what());
    return kExitOutput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "magcone-cli: %s\n", e.what());
    return kExitInput;
  }
}
