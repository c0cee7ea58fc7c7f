// magcone-cli: the headless front end over the core's stepping API (run, tune-q, tune-r,
// replay, wmm, settings, presets). The command line is parsed by CLI11 (Debian's
// libcli11-dev): every option taking a value takes it as "--option VALUE" or
// "--option=VALUE". Values are read as text and checked here (decimal numbers only, the
// settings' ranges), so that every message names the flag. Exit codes: 0 success, 1 bad
// input (scenario, CSV, values), 2 bad command line, 3 output file could not be written.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "live_commands.hpp"
#include "magcone/io/csv.hpp"
#include "magcone/io/device_io.hpp"
#include "magcone/io/lesson_io.hpp"
#include "magcone/io/recording_io.hpp"
#include "magcone/io/calibration_io.hpp"
#include "magcone/io/replay_io.hpp"
#include "magcone/io/scenario_io.hpp"
#include "magcone/io/text.hpp"
#include "magcone/io/wmm_query.hpp"
#include "magcone/monte_carlo.hpp"
#include "magcone/replay.hpp"
#include "magcone/settings_table.hpp"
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

// The most filter steps one command runs (about 100 s at a million steps per second): a
// scenario or tuning asking for more is refused up front instead of running for hours.
constexpr double kMaxSteps = 1e8;
// Runs of at least this many steps report their progress on stderr (unless --quiet).
constexpr double kProgressMinSteps = 1e6;
// The physical range of a magnetometer reading (the settings' largest magnetometer.range_uT).
constexpr double kMaxMag_uT = 1e5;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const char* kSynopsis = R"(usage:
  magcone-cli run (SCENARIO.json | --preset NAME) [--set KEY=VALUE ...]
                  [--csv OUT.csv] [--csv-every N] [--summary OUT.json] [--quiet]
  magcone-cli consistency (SCENARIO.json | --preset NAME) [--set KEY=VALUE ...] [--runs N]
                  [--first-seed S] [--summary OUT.json] [--quiet]
  magcone-cli tune-q [SCENARIO.json | --preset NAME] [--set KEY=VALUE ...]
  magcone-cli tune-r --csv STATIC.csv [--columns X,Y,Z] [--scale S]
  magcone-cli tune-r (SCENARIO.json | --preset NAME) [--set KEY=VALUE ...] [--duration S] [--quiet]
  magcone-cli replay PATH --format broad|sunsided|xio|generic|phyphox [--device NAME|FILE] [--t-from S] [--t-to S]
                  [--settle S] [--gyro-bias none|detect|FROM:TO|X,Y,Z] [--field-aid]
                  [--settings REPLAY.json] [--set KEY=VALUE ...] [--keep-held-mag|--drop-held-mag]
                  [--summary OUT.json] [--csv OUT.csv] [--csv-every N] [--quiet]
                  [--calibration OUT.json [--soft-iron] [--sensor-axes z_up|phone|frd] [--calibration-bound UT]]
  magcone-cli replay-settings [--device NAME|FILE] [--markdown]
  magcone-cli devices [NAME|FILE] [--markdown]
  magcone-cli wmm --lat DEG --lon DEG [--alt-m M] [--year Y | --date YYYY-MM-DD]
  magcone-cli settings [--markdown]
  magcone-cli presets
  magcone-cli lessons list [--lang en|uk] [--markdown]
  magcone-cli lessons check [NAME] [--lang en|uk] [--seed S]
  magcone-cli lessons schema
  magcone-cli serial list [--json]
  magcone-cli serial record PORT [--baud N] [--protocol auto|raw|uni|generic] [--rate HZ]
                  [--csv OUT.csv] [--seconds S] [--stats OUT.json] [--quiet]
  magcone-cli calibration CAL.json [--json OUT.json] [--header OUT.h] [--packet OUT.bin]
                  [--send PORT [--baud N] [--confirm S]] [--quiet]
  magcone-cli --help | help | COMMAND --help        magcone-cli --version
)";

const char* kFooter = R"(
Every option taking a value also takes the form --option=VALUE (e.g. --gyro-bias=-4.5,0.05,-1.1).
Numbers are decimal (1, -2.5, 3e-4; no hex, inf or nan).
  --set KEY=VALUE   override one setting (repeatable, applied in order), e.g.
                    --set filter.field_aid.enabled=true, --set magnetometer.hard_iron_uT=[0,0,30],
                    --set motion.segments[0].rate_deg_s=45 (keys: magcone-cli settings / replay-settings)
  --preset NAME     a scenario from the presets folder (MAGCONE_ASSETS or the built-in path)
A run, consistency, tune-q or tune-r does at most 1e8 filter steps; runs of 1e6 steps or more show
their progress on stderr unless --quiet.

exit codes: 0 ok, 1 bad input (scenario, CSV, values), 2 bad command line, 3 cannot write output
)";

fs::path assets_dir() {
  if (const char* env = std::getenv("MAGCONE_ASSETS")) return env;
  return MAGCONE_ASSETS_DIR;
}

fs::path preset_path(const std::string& name) {
  const fs::path p = assets_dir() / "scenarios" / (name + ".json");
  std::error_code ec;
  if (name.empty() || name.find('/') != std::string::npos || !fs::is_regular_file(p, ec)) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(assets_dir() / "scenarios", ec))
      if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
    std::sort(names.begin(), names.end());
    std::string list;
    for (const auto& n : names) list += " " + n;
    throw UsageError("unknown preset '" + io::excerpt(name) + "' (presets:" + list + ")");
  }
  return p;
}

// ---------------------------------------------------------------------------------------
// Values of options, read as text and checked here.

double parse_double(const std::string& flag, const std::string& text) {
  double v = 0.0;
  if (!io::parse_decimal(text, v) || !std::isfinite(v))
    throw UsageError(flag + ": '" + io::excerpt(text) + "' is not a finite decimal number");
  return v;
}

long parse_long(const std::string& flag, const std::string& text, long min) {
  double v = 0.0;
  const bool integer = !text.empty() && text.find_first_not_of("+0123456789") == std::string::npos &&
                       text.find('+', 1) == std::string::npos && io::parse_decimal(text, v);
  if (!integer || v < min || v > 1e15)
    throw UsageError(flag + ": '" + io::excerpt(text) + "' must be an integer >= " + std::to_string(min));
  return static_cast<long>(v);
}

std::vector<double> parse_list(const std::string& flag, const std::string& text, char sep) {
  std::vector<double> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(sep, start);
    out.push_back(parse_double(flag, text.substr(start, end == std::string::npos ? std::string::npos : end - start)));
    if (end == std::string::npos) return out;
    start = end + 1;
  }
}

// One key of a settings struct set from a flag's value, through the same JSON reader that
// checks --set and settings files (type and range), the message naming the flag.
template <class S>
S set_from_flag(const S& settings, const std::string& flag, const std::string& key, const Json& value) {
  try {
    return io::from_json<S>(io::apply_override_json(io::to_json(settings), key + "=" + value.dump()));
  } catch (const io::SettingsError& e) {
    throw UsageError(flag + ": " + e.what());
  }
}

// ---------------------------------------------------------------------------------------
// Output.

// Never throws on bad UTF-8 (every string is checked or escaped before it gets here).
std::string dump(const Json& j) { return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n"; }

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

// Progress of a long run on stderr, every 10 %.
class Progress {
 public:
  Progress(std::string what, double total, bool enabled)
      : what_(std::move(what)), total_(total), enabled_(enabled && total >= kProgressMinSteps),
        t0_(std::chrono::steady_clock::now()) {}
  void update(double done) {
    if (!enabled_) return;
    const int tenth = static_cast<int>(10.0 * done / total_);
    if (tenth <= last_ || tenth >= 10) return;
    last_ = tenth;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    std::fprintf(stderr, "magcone-cli: %s: %d %% (%.0f of %.0f steps, %.1f s)\n", what_.c_str(), 10 * tenth, done, total_, s);
  }

 private:
  std::string what_;
  double total_;
  bool enabled_;
  std::chrono::steady_clock::time_point t0_;
  int last_ = 0;
};

// Refuses a command whose work (filter steps) exceeds kMaxSteps, saying which settings set it.
void check_work(double steps, const std::string& source, const std::string& how) {
  if (!(steps <= kMaxSteps)) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g steps", steps);
    throw InputError(source + ": " + how + " = " + buf + ", more than the 1e8 a command runs (about 100 s of CPU time)");
  }
}

// ---------------------------------------------------------------------------------------
// The commands. Each adds its options to its CLI11 subcommand and returns what runs it.

struct ScenarioArgs {
  std::vector<std::string> positional;
  std::vector<std::string> sets;
  std::string preset;
  CLI::Option* preset_opt = nullptr;

  void add(CLI::App* c) {
    // Up to two are taken so that a second one gets a clear message (not a CLI11 one).
    c->add_option("SCENARIO.json", positional, "scenario file (or --preset)")->type_name("")->expected(0, 2);
    preset_opt = c->add_option("--preset", preset, "a preset scenario (magcone-cli presets)")->type_name("NAME");
    c->add_option("--set", sets, "override one setting: KEY=VALUE (repeatable)")
        ->type_name("KEY=VALUE")
        ->type_size(1)
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
        ->allow_extra_args(false);
  }

  // Where the scenario came from, for messages.
  std::string source() const {
    if (!positional.empty()) return positional[0];
    if (*preset_opt) return "preset " + preset;
    return "the default scenario";
  }

  // Scenario from a positional file or --preset, with --set overrides applied in order.
  std::optional<Scenario> load(bool required) const {
    if (positional.size() > 1) throw UsageError("expected one scenario file, got " + std::to_string(positional.size()));
    if (!positional.empty() && *preset_opt) throw UsageError("give a scenario file or --preset, not both");
    std::optional<Scenario> s;
    if (!positional.empty()) s = io::load_scenario(positional[0]);
    if (*preset_opt) s = io::load_scenario(preset_path(preset).string());
    if (!s) {
      if (required) throw UsageError("no scenario: give SCENARIO.json or --preset NAME");
      if (!sets.empty()) s = Scenario{};
    }
    for (const auto& set : sets) s = io::apply_override(*s, set);
    return s;
  }
};

double steps_of(const Scenario& s) { return std::floor(s.duration_s * s.gyro.rate_hz + 1e-9) + 1.0; }

// The run's steps, in a function of their own: under Emscripten's exceptions (JS-based) every
// call made where a destructor would have to run on a throw goes through a JS trampoline, two
// per step in the command's body; here nothing needs unwinding and the calls are direct.
[[gnu::noinline]] void run_steps(Simulation& sim, std::ofstream& csv, long every, Progress& progress) {
  while (sim.step()) {
    if (csv.is_open() && (sim.snapshot().index % static_cast<std::size_t>(every) == 0 || sim.done()))
      io::write_csv_row(csv, sim.snapshot(), sim.observability());
    progress.update(static_cast<double>(sim.samples()));
  }
}

std::function<int()> add_run(CLI::App& app) {
  auto* c = app.add_subcommand("run", "Runs a scenario to its end; prints a short report");
  struct A {
    ScenarioArgs scenario;
    std::string csv, csv_every, summary;
    bool quiet = false;
    CLI::Option *csv_opt, *every_opt, *summary_opt;
  };
  auto a = std::make_shared<A>();
  a->scenario.add(c);
  a->csv_opt = c->add_option("--csv", a->csv, "write the time series")->type_name("OUT.csv");
  a->every_opt = c->add_option("--csv-every", a->csv_every, "every N-th sample in the CSV (default 1)")->type_name("N");
  a->summary_opt = c->add_option("--summary", a->summary, "write the summary JSON (- for stdout)")->type_name("OUT.json");
  c->add_flag("--quiet", a->quiet, "no report, no progress");
  c->footer("The summary holds heading_err_final_rms_deg, hard_iron_est_uT, observability, convergence_time_s, ...\n"
            "(README \"CLI\").\n\nexit codes: 0 ok, 1 bad input, 2 bad command line, 3 cannot write output");
  return [a] {
    Scenario scenario = *a->scenario.load(true);
    const long every = *a->every_opt ? parse_long("--csv-every", a->csv_every, 1) : 1;
    const double total = steps_of(scenario);
    check_work(total, a->scenario.source(), "duration_s * gyro.rate_hz");
    const bool summary_to_stdout = *a->summary_opt && a->summary == "-";

    std::ofstream csv;
    if (*a->csv_opt) {
      csv.open(a->csv, std::ios::binary);
      if (!csv) throw OutputError(a->csv + ": cannot open for writing");
      io::write_csv_header(csv);
    }
    Simulation sim(scenario);
    Progress progress("run", total, !a->quiet);
    const auto t0 = std::chrono::steady_clock::now();
    run_steps(sim, csv, every, progress);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (csv.is_open()) {
      csv.flush();
      if (!csv) throw OutputError(a->csv + ": write error");
    }
    const Summary sum = sim.summary();
    Json j = io::summary_to_json(sum);
    j["scenario"] = scenario.name;
    j["wall_time_s"] = wall;
    if (*a->summary_opt) write_text(a->summary, dump(j));
    if (!a->quiet && !summary_to_stdout) {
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
      std::printf("consistency from %.1f s: NEES %.2f (6 states), NIS %.2f (3 axes), heading outside 3 sigma %.1f %% of the time\n",
                  sum.consistency_from_s, sum.nees_mean, sum.nis_mean, 100.0 * sum.heading_outside_3sigma_share);
    }
    return 0;
  };
}

std::function<int()> add_consistency(CLI::App& app) {
  auto* c = app.add_subcommand("consistency", "Runs a scenario with several seeds and reports NEES, NIS and the heading's 3-sigma");
  struct A {
    ScenarioArgs scenario;
    std::string runs, first_seed, summary;
    bool quiet = false;
    CLI::Option *runs_opt, *seed_opt, *summary_opt;
  };
  auto a = std::make_shared<A>();
  a->scenario.add(c);
  a->runs_opt = c->add_option("--runs", a->runs, "how many seeds (default 10)")->type_name("N");
  a->seed_opt = c->add_option("--first-seed", a->first_seed, "seeds first-seed .. first-seed + N - 1 (default: the scenario's seed)")
                    ->type_name("S");
  a->summary_opt = c->add_option("--summary", a->summary, "write the pooled figures as JSON (- for stdout)")->type_name("OUT.json");
  c->add_flag("--quiet", a->quiet, "no report, no progress");
  c->footer("Over metrics.consistency_from_s to the end of each run: the NEES of [T; dT] (6 states: an honest filter's\n"
            "mean is 6), the NIS of the magnetometer updates (3), the share of samples whose heading error is\n"
            "outside three times the filter's own heading sigma, and the RMS errors (README \"What the filter knows\").\n"
            "\nexit codes: 0 ok, 1 bad input, 2 bad command line, 3 cannot write output");
  return [a] {
    const Scenario scenario = *a->scenario.load(true);
    const long runs = *a->runs_opt ? parse_long("--runs", a->runs, 1) : 10;
    const long first = *a->seed_opt ? parse_long("--first-seed", a->first_seed, 0) : static_cast<long>(scenario.seed);
    check_work(steps_of(scenario) * static_cast<double>(runs), a->scenario.source(), "--runs * duration_s * gyro.rate_hz");
    const MonteCarloSummary m = run_seeds(scenario, static_cast<int>(runs), static_cast<std::uint64_t>(first));
    const double half = runs > 1 ? 1.96 / std::sqrt(static_cast<double>(runs)) : 0.0;
    Json j{{"scenario", io::utf8_escaped(scenario.name)},
           {"runs", m.runs},
           {"first_seed", m.first_seed},
           {"consistency_from_s", m.consistency_from_s},
           {"nees_mean", m.nees_mean},
           {"nees_mean_95_interval", Json::array({m.nees_mean - half * m.nees_run_std, m.nees_mean + half * m.nees_run_std})},
           {"nees_run_min", m.nees_run_min},
           {"nees_run_max", m.nees_run_max},
           {"nees_dof", 6},
           {"nis_mean", m.nis_mean},
           {"nis_mean_95_interval", Json::array({m.nis_mean - half * m.nis_run_std, m.nis_mean + half * m.nis_run_std})},
           {"nis_dof", 3},
           {"heading_outside_3sigma_share", m.heading_outside_3sigma_share},
           {"heading_nees_mean", m.heading_nees_mean},
           {"heading_err_final_rms_deg", m.heading_rms_deg},
           {"heading_err_fused_final_rms_deg", m.heading_fused_rms_deg},
           {"heading_err_raw_final_rms_deg", m.heading_raw_rms_deg},
           {"hard_iron_err_rms_uT", m.hard_iron_err_rms_uT}};
    if (*a->summary_opt) write_text(a->summary, dump(j));
    if (!a->quiet && !(*a->summary_opt && a->summary == "-")) {
      std::printf("scenario %s, %ld seeds from %ld, from %.1f s on:\n", scenario.name.c_str(), runs, first,
                  m.consistency_from_s);
      std::printf("NEES %.2f (95 %% interval of the mean %.2f to %.2f; runs %.2f to %.2f); honest: 6\n", m.nees_mean,
                  m.nees_mean - half * m.nees_run_std, m.nees_mean + half * m.nees_run_std, m.nees_run_min, m.nees_run_max);
      std::printf("NIS %.2f (95 %% interval of the mean %.2f to %.2f); honest: 3\n", m.nis_mean,
                  m.nis_mean - half * m.nis_run_std, m.nis_mean + half * m.nis_run_std);
      std::printf("heading error outside 3 sigma %.2f %% of the time; heading RMS (last %.1f s) filter %.3f deg, fused %.3f "
                  "deg, uncompensated %.3f deg; hard-iron error RMS %.4f uT\n",
                  100.0 * m.heading_outside_3sigma_share, scenario.metrics.final_window_s, m.heading_rms_deg,
                  m.heading_fused_rms_deg, m.heading_raw_rms_deg, m.hard_iron_err_rms_uT);
    }
    return 0;
  };
}

std::function<int()> add_tune_q(CLI::App& app) {
  auto* c = app.add_subcommand("tune-q", "Q by the paper's Fig. 3 Monte Carlo; prints JSON");
  auto a = std::make_shared<ScenarioArgs>();
  a->add(c);
  c->footer("With the scenario's gyro, Earth field (manual or WMM2025), propagation and \"tuning\" settings\n"
            "(tuning.trajectories, tuning.duration_s, tuning.seed, ...). Prints q_uT2 (D_pred), its spread over\n"
            "trajectories, min and max.\n\nexit codes: 0 ok, 1 bad input, 2 bad command line");
  return [a] {
    const Scenario s = a->load(false).value_or(Scenario{});
    const double steps_each = std::floor(s.tuning.duration_s * s.gyro.rate_hz);
    check_work(steps_each * s.tuning.trajectories, a->source(), "tuning.trajectories * tuning.duration_s * gyro.rate_hz");
    // The field the run would use: WMM2025's at the place and date when earth_field.source is wmm.
    const EarthFieldSettings field = resolve_earth_field(s.earth_field);
    const QTuneResult q = tune_q_monte_carlo(s.tuning, s.gyro, field, s.filter.propagation);
    Json j{{"q_uT2", q.q_uT2},
           {"spread_uT2", q.spread_uT2},
           {"min_uT2", q.min_uT2},
           {"max_uT2", q.max_uT2},
           {"mean_error_uT", Json::array({q.mean_error_uT.x(), q.mean_error_uT.y(), q.mean_error_uT.z()})},
           {"trajectories", s.tuning.trajectories},
           {"steps", q.steps},
           {"dt_s", 1.0 / s.gyro.rate_hz},
           {"propagation", propagation_choices().name_of(s.filter.propagation)},
           {"earth_field_magnitude_uT", field.magnitude_uT},
           {"current_q_uT2", s.filter.q_uT2}};
    std::cout << dump(j);
    return 0;
  };
}

Json r_json(const RTuneResult& r, const std::string& source) {
  auto v = [](const Vec3& x) { return Json::array({x.x(), x.y(), x.z()}); };
  return Json{{"source", io::utf8_escaped(source)},
              {"samples", r.samples},
              {"r_uT", r.r_uT},
              {"sigma_three_sigma_uT", v(r.sigma_three_sigma_uT)},
              {"sample_std_uT", v(r.sample_std_uT)},
              {"max_deviation_uT", v(r.max_deviation_uT)},
              {"mean_uT", v(r.mean_uT)}};
}

std::function<int()> add_tune_r(CLI::App& app) {
  auto* c = app.add_subcommand("tune-r", "R by the three-sigma rule from a static magnetometer record; prints JSON");
  struct A {
    ScenarioArgs scenario;
    std::string csv, columns, scale, duration;
    bool quiet = false;
    CLI::Option *csv_opt, *columns_opt, *scale_opt, *duration_opt;
  };
  auto a = std::make_shared<A>();
  a->scenario.add(c);
  a->csv_opt = c->add_option("--csv", a->csv, "a static record: CSV with a header")->type_name("STATIC.csv");
  a->columns_opt = c->add_option("--columns", a->columns, "its three columns (default mag_x_uT,mag_y_uT,mag_z_uT)")
                       ->type_name("X,Y,Z");
  a->scale_opt = c->add_option("--scale", a->scale, "multiplies them into uT, e.g. 100 for gauss")->type_name("S");
  a->duration_opt = c->add_option("--duration", a->duration, "length of the simulated record (s)")->type_name("S");
  c->add_flag("--quiet", a->quiet, "no progress on stderr");
  c->footer("From a CSV (--csv) or a static record simulated from the scenario's magnetometer (its motion replaced by rest).\n"
            "\nexit codes: 0 ok, 1 bad input, 2 bad command line");
  return [a] {
    RTuneAccumulator acc;
    std::string source;
    if (*a->csv_opt) {
      if (!a->scenario.positional.empty() || *a->scenario.preset_opt || !a->scenario.sets.empty() || *a->duration_opt)
        throw UsageError("tune-r: --csv takes no scenario, --set or --duration");
      std::vector<std::string> cols{"mag_x_uT", "mag_y_uT", "mag_z_uT"};
      if (*a->columns_opt) {
        cols.clear();
        std::stringstream ss(a->columns);
        std::string item;
        while (std::getline(ss, item, ',')) cols.push_back(item);
        if (cols.size() != 3 || a->columns.back() == ',')
          throw UsageError("--columns: expected three names X,Y,Z, got '" + io::excerpt(a->columns) + "'");
      }
      double scale = 1.0;
      if (*a->scale_opt) {
        scale = parse_double("--scale", a->scale);
        if (!(std::abs(scale) >= 1e-9 && std::abs(scale) <= 1e9))
          throw UsageError("--scale: " + io::excerpt(a->scale) + " must be in [1e-9, 1e9] in magnitude");
      }
      const io::CsvTable t = io::read_csv(a->csv, false, cols);
      const int idx[3] = {t.column(cols[0]), t.column(cols[1]), t.column(cols[2])};
      for (std::size_t r = 0; r < t.rows.size(); ++r) {
        Vec3 m;
        for (int k = 0; k < 3; ++k) {
          m[k] = t.rows[r][idx[k]] * scale;
          if (!(std::abs(m[k]) <= kMaxMag_uT))
            throw InputError(t.source + ":" + std::to_string(t.line_of_row[r]) + ": column " + std::to_string(idx[k] + 1) +
                             " (" + io::excerpt(cols[k]) + "): " + io::format_number(t.rows[r][idx[k]]) + " times --scale " +
                             io::format_number(scale) + " is " + io::format_number(m[k]) +
                             " uT, outside a magnetometer's range (+-100000 uT)");
        }
        acc.add(m);
      }
      source = a->csv;
    } else {
      if (*a->columns_opt || *a->scale_opt) throw UsageError("tune-r: --columns and --scale go with --csv");
      Scenario s = *a->scenario.load(true);
      if (*a->duration_opt) {
        s = set_from_flag(s, "--duration", "duration_s", parse_double("--duration", a->duration));
        if (s.duration_s <= 0.0) throw UsageError("--duration must be positive");
      }
      MotionSegment rest;
      rest.type = SegmentType::kStatic;
      s.motion.segments = {rest};
      const double total = steps_of(s);
      check_work(total, a->scenario.source(), "duration_s * gyro.rate_hz");
      Simulation sim(s);
      Progress progress("tune-r", total, !a->quiet);
      while (sim.step()) {
        if (sim.snapshot().sensors.has_mag) acc.add(sim.snapshot().sensors.mag_body_uT);
        progress.update(static_cast<double>(sim.samples()));
      }
      source = "simulated static record of scenario " + s.name;
    }
    std::cout << dump(r_json(acc.result(), source));
    return 0;
  };
}

std::function<int()> add_replay(CLI::App& app) {
  auto* c = app.add_subcommand("replay", "Replays a recording through the same filter, beside the baselines");
  struct A {
    std::vector<std::string> positional, sets;
    std::string format, device = "unknown", t_from, t_to, settle, gyro_bias, settings, summary, csv, csv_every;
    std::string calibration, sensor_axes, calibration_bound;
    bool field_aid = false, keep_held = false, drop_held = false, quiet = false, soft_iron = false;
    CLI::Option *format_opt, *t_from_opt, *t_to_opt, *settle_opt, *bias_opt, *settings_opt, *summary_opt, *csv_opt,
        *every_opt;
  };
  auto a = std::make_shared<A>();
  c->add_option("PATH", a->positional, "the recording: a CSV file, or a sunsided folder")->type_name("")->expected(0, 2);
  a->format_opt = c->add_option("--format", a->format, "broad, sunsided, xio, generic or phyphox (README \"Recordings\", \"Your own sensor\")")
                      ->type_name("FORMAT");
  c->add_option("--device", a->device,
                "the device profile: a built-in name (magcone-cli devices) or a profile's .json file (default unknown, "
                "whatever the layout)")
      ->type_name("NAME|FILE");
  a->t_from_opt = c->add_option("--t-from", a->t_from, "start of the replay window (s)")->type_name("S");
  a->t_to_opt = c->add_option("--t-to", a->t_to, "end of the replay window (s)")->type_name("S");
  a->settle_opt = c->add_option("--settle", a->settle, "errors count from t-from + settle (s)")->type_name("S");
  a->bias_opt = c->add_option("--gyro-bias", a->gyro_bias,
                              "detect (a rest period, default), FROM:TO (s), X,Y,Z (deg/s, body axes) or none")
                    ->type_name("MODE");
  c->add_flag("--field-aid", a->field_aid, "use the |T| = B aid");
  a->settings_opt = c->add_option("--settings", a->settings, "replay settings as JSON (magcone-cli replay-settings)")
                        ->type_name("REPLAY.json");
  c->add_option("--set", a->sets, "override one replay setting: KEY=VALUE (repeatable)")
      ->type_name("KEY=VALUE")
      ->type_size(1)
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->allow_extra_args(false);
  c->add_flag("--keep-held-mag", a->keep_held, "keep repeated magnetometer values as samples");
  c->add_flag("--drop-held-mag", a->drop_held, "drop them (the default for broad and xio)");
  a->summary_opt = c->add_option("--summary", a->summary, "write the summary JSON (- for stdout)")->type_name("OUT.json");
  a->csv_opt = c->add_option("--csv", a->csv, "write the time series")->type_name("OUT.csv");
  a->every_opt = c->add_option("--csv-every", a->csv_every, "every N-th event in the CSV (default 1)")->type_name("N");
  c->add_option("--calibration", a->calibration,
                "write the filter's calibration as JSON (magcone-cli calibration sends it) when the split is resolved: "
                "rank 6 and every axis of the hard iron's 3-sigma within --calibration-bound")
      ->type_name("OUT.json");
  c->add_flag("--soft-iron", a->soft_iron, "--calibration: with the ellipsoid fit's soft iron (and its radius as the field)");
  c->add_option("--sensor-axes", a->sensor_axes,
                "--calibration: the device's axes, z_up (a board: the default), phone (the default for phyphox) or frd")
      ->type_name("AXES");
  c->add_option("--calibration-bound", a->calibration_bound, "--calibration: the 3-sigma bound in uT (default 1)")->type_name("UT");
  c->add_flag("--quiet", a->quiet, "no report, no progress");
  c->footer("Propagates on every gyro sample and updates on every new magnetometer sample. With ground truth (broad,\n"
            "generic with q_*) it scores heading and inclination errors over [t-from + settle, t-to].\n"
            "A PATH of /dev/stdin reads a CSV from a pipe.\n"
            "\nexit codes: 0 ok, 1 bad input, 2 bad command line, 3 cannot write output");
  return [a] {
    if (a->positional.size() != 1) throw UsageError("replay needs one recording PATH");
    if (!*a->format_opt) throw UsageError("replay needs --format broad|sunsided|xio|generic|phyphox");
    io::RecordingFormat format;
    try {
      format = io::parse_recording_format(a->format);
    } catch (const io::RecordingError& e) {
      throw UsageError(std::string("--format: ") + e.what());
    }
    if (a->keep_held && a->drop_held) throw UsageError("--keep-held-mag and --drop-held-mag exclude each other");
    io::CalibrationGate gate;
    io::SensorAxes axes = format == io::RecordingFormat::kPhyphox ? io::SensorAxes::kPhone : io::SensorAxes::kZUp;
    if (a->calibration.empty() && (a->soft_iron || !a->sensor_axes.empty() || !a->calibration_bound.empty()))
      throw UsageError("--soft-iron, --sensor-axes and --calibration-bound need --calibration");
    if (!a->calibration_bound.empty()) {
      gate.max_hard_iron_3sigma_uT = parse_double("--calibration-bound", a->calibration_bound);
      if (!(gate.max_hard_iron_3sigma_uT > 0.0)) throw UsageError("--calibration-bound must be positive");
    }
    if (!a->sensor_axes.empty()) {
      bool known = false;
      for (const auto& [v, name] : io::sensor_axes_choices().items)
        if (a->sensor_axes == name) axes = v, known = true;
      if (!known) throw UsageError("--sensor-axes: expected z_up, phone or frd, got '" + io::excerpt(a->sensor_axes) + "'");
    }
    // The device's defaults (replay_defaults: one filter logic, the device's facts), then a
    // settings file over them, then --set. The layout only says how to read the file.
    ReplaySettings base;
    try {
      base = replay_defaults(io::find_device_profile(a->device));
    } catch (const io::SettingsError& e) {
      throw InputError(std::string("--device: ") + e.what());
    }
    ReplaySettings settings = *a->settings_opt ? io::load_replay_settings(a->settings, base) : base;
    for (const auto& set : a->sets) settings = io::apply_override(settings, set);
    if (*a->t_from_opt) settings = set_from_flag(settings, "--t-from", "t_from_s", parse_double("--t-from", a->t_from));
    if (*a->t_to_opt) settings = set_from_flag(settings, "--t-to", "t_to_s", parse_double("--t-to", a->t_to));
    if (*a->settle_opt) {
      const double settle = parse_double("--settle", a->settle);
      if (settle < 0.0) throw UsageError("--settle must not be negative");
      settings = set_from_flag(settings, "--settle", "settle_s", settle);
    }
    if (!(settings.t_to_s > settings.t_from_s)) {
      // Blame what set the two ends: flags are a bad command line, a settings file or --set bad input.
      if (*a->t_from_opt || *a->t_to_opt) throw UsageError("--t-to must be after --t-from");
      const std::string where = *a->settings_opt ? a->settings + (a->sets.empty() ? "" : " and --set") : "--set";
      throw InputError(where + ": t_to_s (" + io::format_number(settings.t_to_s) + ") must be after t_from_s (" +
                       io::format_number(settings.t_from_s) + ")");
    }
    if (a->field_aid) settings.filter.field_aid.enabled = true;
    if (*a->bias_opt) {
      const std::string& g = a->gyro_bias;
      if (g == "none") {
        settings.gyro_bias.mode = GyroBiasMode::kNone;
      } else if (g == "detect") {
        settings.gyro_bias.mode = GyroBiasMode::kDetect;
      } else if (g.find(':') != std::string::npos) {
        const auto w = parse_list("--gyro-bias", g, ':');
        if (w.size() != 2 || w[1] <= w[0])
          throw UsageError("--gyro-bias FROM:TO needs FROM < TO, got '" + io::excerpt(g) + "'");
        settings = set_from_flag(settings, "--gyro-bias", "gyro_bias.mode", "window");
        settings = set_from_flag(settings, "--gyro-bias", "gyro_bias.window_from_s", w[0]);
        settings = set_from_flag(settings, "--gyro-bias", "gyro_bias.window_to_s", w[1]);
      } else {
        if (std::count(g.begin(), g.end(), ',') != 2)
          throw UsageError("--gyro-bias: expected none, detect, FROM:TO or X,Y,Z, got '" + io::excerpt(g) + "'");
        const auto v = parse_list("--gyro-bias", g, ',');
        settings = set_from_flag(settings, "--gyro-bias", "gyro_bias.mode", "value");
        settings = set_from_flag(settings, "--gyro-bias", "gyro_bias.value_deg_s", Json::array({v[0], v[1], v[2]}));
      }
    }
    const long every = *a->every_opt ? parse_long("--csv-every", a->csv_every, 1) : 1;
    io::RecordingLoadOptions load;
    if (a->keep_held) load.drop_held_mag = false;
    if (a->drop_held) load.drop_held_mag = true;

    const auto t0 = std::chrono::steady_clock::now();
    const Recording rec = io::load_recording(a->positional[0], format, load);
    const auto t1 = std::chrono::steady_clock::now();
    if (format == io::RecordingFormat::kPhyphox && !a->quiet) std::fputs(cli::phyphox_note(a->positional[0]).c_str(), stderr);
    std::ofstream csv;
    if (*a->csv_opt) {
      csv.open(a->csv, std::ios::binary);
      if (!csv) throw OutputError(a->csv + ": cannot open for writing");
      io::write_replay_csv_header(csv);
    }
    Replay replay(rec, settings);
    const double total = static_cast<double>(rec.imu.size() + rec.mag.size());
    Progress progress("replay", total, !a->quiet);
    std::size_t n = 0;
    const auto t2 = std::chrono::steady_clock::now();
    while (replay.step()) {
      if (csv.is_open() && (n % static_cast<std::size_t>(every) == 0 || replay.done()))
        io::write_replay_csv_row(csv, replay.snapshot(), replay.observability());
      progress.update(static_cast<double>(++n));
    }
    const auto t3 = std::chrono::steady_clock::now();
    if (csv.is_open()) {
      csv.flush();
      if (!csv) throw OutputError(a->csv + ": write error");
    }
    const ReplaySummary sum = replay.summary();
    const double parse_s = std::chrono::duration<double>(t1 - t0).count();
    const double run_s = std::chrono::duration<double>(t3 - t2).count();
    Json j = io::replay_summary_to_json(sum);
    j["parse_time_s"] = parse_s;
    j["wall_time_s"] = run_s;
    j["samples_per_s"] = sum.samples / std::max(run_s, 1e-9);
    if (*a->summary_opt) write_text(a->summary, dump(j));
    // The calibration only once the filter says the split is resolved (calibration_io.hpp).
    const io::CalibrationVerdict verdict = io::calibration_verdict(sum, gate);
    if (!a->calibration.empty()) {
      if (!verdict.resolved)
        throw InputError(io::utf8_escaped(sum.source) + ": no calibration written: " + io::calibration_verdict_text(verdict));
      io::MagCalibration cal;
      try {
        cal = io::calibration_from_summary(sum, axes, a->soft_iron);
      } catch (const std::invalid_argument& e) {
        throw InputError(std::string("--soft-iron: ") + e.what());
      }
      write_text(a->calibration, io::calibration_to_json(cal).dump(2) + "\n");
    }
    if (!a->quiet && !(*a->summary_opt && a->summary == "-")) {
      std::printf("recording %s (%s): %zu gyro + %zu magnetometer samples in [%.2f, %.2f] s\n",
                  io::utf8_escaped(sum.source).c_str(), sum.format.c_str(), sum.imu_samples, sum.mag_samples, sum.t_from_s,
                  sum.t_to_s);
      std::printf("parsed in %.3f s; replayed %zu samples in %.3f s (%.2f million samples/s)\n", parse_s, sum.samples, run_s,
                  sum.samples / std::max(run_s, 1e-9) / 1e6);
      std::printf("gyro bias: %s [%.3f %.3f %.3f] deg/s (%s)\n", gyro_bias_mode_choices().name_of(sum.gyro_bias.mode),
                  deg(sum.gyro_bias.bias_rad_s.x()), deg(sum.gyro_bias.bias_rad_s.y()), deg(sum.gyro_bias.bias_rad_s.z()),
                  sum.gyro_bias.note.c_str());
      if (sum.gyro_bias.rest_updates > 0)
        std::printf("gyro bias tracked at rest: %d updates, the last at %.1f s; at the end [%.3f %.3f %.3f] +- %.4f deg/s\n",
                    sum.gyro_bias.rest_updates, sum.gyro_bias.last_rest_to_s, deg(sum.gyro_bias.bias_end_rad_s.x()),
                    deg(sum.gyro_bias.bias_end_rad_s.y()), deg(sum.gyro_bias.bias_end_rad_s.z()),
                    deg(sum.gyro_bias.bias_sigma_end_rad_s));
      if (sum.has_truth) {
        std::printf("heading RMSE after %.1f s: %.2f deg (filter alone %.2f deg, trusted %.0f %% of the time), inclination %.2f deg (%zu reference samples)\n",
                    sum.settle_s, sum.heading_rmse_deg, sum.heading_rmse_filter_deg, 100.0 * sum.filter_heading_share,
                    sum.inclination_rmse_deg, sum.truth_samples_scored);
        for (const auto& b : sum.baselines)
          if (b.available) std::printf("  baseline %-14s heading RMSE %.2f deg\n", b.name.c_str(), b.heading_rmse_deg);
        if (sum.broad_samples_scored > 0) {
          std::printf("BROAD metric (movement == 1, %zu samples): heading %.2f deg, inclination %.2f deg (filter alone %.2f deg)\n",
                      sum.broad_samples_scored, sum.broad_heading_rmse_deg, sum.broad_inclination_rmse_deg,
                      sum.broad_heading_rmse_filter_deg);
          for (const auto& b : sum.baselines)
            if (b.available)
              std::printf("  baseline %-14s BROAD heading %.2f deg, inclination %.2f deg\n", b.name.c_str(),
                          b.broad_heading_rmse_deg, b.broad_inclination_rmse_deg);
        } else {
          std::printf("BROAD metric: %s\n", sum.broad_note.c_str());
        }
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
      std::printf("calibration: %s%s\n", io::calibration_verdict_text(verdict).c_str(),
                  a->calibration.empty() ? "" : (" -> " + a->calibration).c_str());
    }
    return 0;
  };
}

std::function<int()> add_replay_settings(CLI::App& app) {
  auto* c = app.add_subcommand("replay-settings",
                               "The default replay settings as JSON (a template for --settings), or every key as a table");
  struct A {
    bool markdown = false;
    std::string device = "unknown";
  };
  auto a = std::make_shared<A>();
  c->add_flag("--markdown", a->markdown, "every key with unit, default, range and meaning");
  c->add_option("--device", a->device, "the defaults replay uses with this device profile (default unknown)")
      ->type_name("NAME|FILE");
  return [a] {
    ReplaySettings s;
    try {
      s = replay_defaults(io::find_device_profile(a->device));
    } catch (const io::SettingsError& e) {
      throw InputError(std::string("--device: ") + e.what());
    }
    if (a->markdown)
      std::cout << replay_settings_markdown(s);
    else
      std::cout << dump(io::to_json(s));
    return 0;
  };
}

std::function<int()> add_devices(CLI::App& app) {
  auto* c = app.add_subcommand("devices", "The built-in device profiles, a line each; one profile as JSON; or the schema");
  struct A {
    std::vector<std::string> positional;
    bool markdown = false;
  };
  auto a = std::make_shared<A>();
  c->add_option("NAME", a->positional, "a built-in profile's name or a profile's .json file: print it as JSON")
      ->type_name("")
      ->expected(0, 1);
  c->add_flag("--markdown", a->markdown, "the profile schema: every key with unit, the unknown device's value, range, meaning");
  c->footer("A profile states what a datasheet or a calibration certificate states about a device; replay --device takes\n"
            "one. The layout (--format) only says how to read a file: every layout starts from 'unknown'.\n"
            "\nexit codes: 0 ok, 1 a profile that does not parse, 2 bad command line");
  return [a] {
    if (a->markdown) {
      if (!a->positional.empty()) throw UsageError("devices --markdown takes no NAME");
      std::cout << device_profile_markdown();
      return 0;
    }
    if (!a->positional.empty()) {
      try {
        std::cout << dump(io::device_profile_to_json(io::find_device_profile(a->positional[0])));
      } catch (const io::SettingsError& e) {
        throw InputError(e.what());
      }
      return 0;
    }
    for (const DeviceProfile& d : io::builtin_devices()) std::printf("%-18s %s\n", d.name.c_str(), d.summary.c_str());
    return 0;
  };
}

std::function<int()> add_wmm(CLI::App& app) {
  auto* c = app.add_subcommand("wmm", "The WMM2025 field at a place and date, as JSON");
  struct A {
    std::string lat, lon, alt, year, date;
    CLI::Option *lat_opt, *lon_opt, *alt_opt, *year_opt, *date_opt;
  };
  auto a = std::make_shared<A>();
  a->lat_opt = c->add_option("--lat", a->lat, "geodetic latitude (deg, -90 to 90)")->type_name("DEG");
  a->lon_opt = c->add_option("--lon", a->lon, "longitude (deg east, -180 to 360)")->type_name("DEG");
  a->alt_opt = c->add_option("--alt-m", a->alt, "altitude above the WGS-84 ellipsoid (m, default 0)")->type_name("M");
  a->year_opt = c->add_option("--year", a->year, "decimal year (2025.0 to 2030.0)")->type_name("Y");
  a->date_opt = c->add_option("--date", a->date, "or a date (default 2026-07-01)")->type_name("YYYY-MM-DD");
  c->footer("Magnitude, inclination, declination and the NED vector. A scenario uses it with\n"
            "earth_field.source=wmm and earth_field.latitude_deg etc.\n\nexit codes: 0 ok, 1 outside the model's range, 2 bad command line");
  return [a] {
    io::WmmQueryText t;
    auto take = [](CLI::Option* o, const std::string& v) { return *o ? std::optional<std::string>(v) : std::nullopt; };
    t.latitude_deg = take(a->lat_opt, a->lat);
    t.longitude_deg = take(a->lon_opt, a->lon);
    t.altitude_m = take(a->alt_opt, a->alt);
    t.year = take(a->year_opt, a->year);
    t.date = take(a->date_opt, a->date);
    io::WmmQuery q;
    try {
      q = io::evaluate_wmm_query(t);
    } catch (const io::FlagError& e) {
      throw UsageError(e.what());
    }
    const GeomagneticField& g = q.field;
    Json j{{"model", "WMM2025"},
           {"latitude_deg", q.latitude_deg},
           {"longitude_deg", q.longitude_deg},
           {"altitude_m", q.altitude_m},
           {"decimal_year", q.decimal_year},
           {"magnitude_uT", g.magnitude_uT},
           {"horizontal_uT", g.horizontal_uT},
           {"inclination_deg", g.inclination_deg},
           {"declination_deg", g.declination_deg},
           {"field_ned_uT", Json::array({g.field_ned_uT.x(), g.field_ned_uT.y(), g.field_ned_uT.z()})}};
    std::cout << dump(j);
    return 0;
  };
}

std::function<int()> add_settings(CLI::App& app) {
  auto* c = app.add_subcommand("settings", "Every scenario key with unit, default, range and meaning");
  auto markdown = std::make_shared<bool>(false);
  c->add_flag("--markdown", *markdown, "as a Markdown table (the README's)");
  return [markdown] {
    if (*markdown) {
      std::cout << settings_markdown();
    } else {
      for (const auto& r : settings_rows())
        std::printf("%-46s %-14s %-22s %s\n", r.path.c_str(), r.unit.c_str(), r.default_value.c_str(), r.doc.c_str());
    }
    return 0;
  };
}

std::function<int()> add_presets(CLI::App& app) {
  app.add_subcommand("presets", "The preset scenarios with their descriptions");
  return [] {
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
  };
}

fs::path data_dir() {
  if (const char* env = std::getenv("MAGCONE_DATA")) return env;
  return MAGCONE_DEFAULT_DATA_DIR;
}

std::function<int()> add_lessons(CLI::App& app) {
  auto* c = app.add_subcommand("lessons", "The guided lessons: list them, or run every step's check headless");
  struct A {
    std::vector<std::string> positional;
    std::string lang = "en", seed;
    bool markdown = false;
    CLI::Option* seed_opt;
  };
  auto a = std::make_shared<A>();
  c->add_option("ACTION", a->positional, "list, check [NAME] or schema")->type_name("")->expected(0, 3);
  c->add_option("--lang", a->lang, "language of the texts: en or uk (default en)")->type_name("en|uk");
  a->seed_opt = c->add_option("--seed", a->seed, "check: run every simulated step (and tune-q's Monte Carlo) with this seed, to confirm the bounds' margins")
                    ->type_name("S");
  c->add_flag("--markdown", a->markdown, "list: as the README's Markdown table");
  c->footer("check runs each step's setup (its preset or scenario, set overrides, the action's headless value) and\n"
            "measures its check; one line per step: verdict, measured value and bound. A replay step whose recording\n"
            "is not in the data folder (MAGCONE_DATA, default ../shared/data) is skipped, saying where to get it.\n"
            "\nexit codes: 0 every check holds, 1 a check fails or a lesson is malformed, 2 bad command line");
  return [a] {
    if (a->positional.empty()) throw UsageError("lessons: give list, check [NAME] or schema");
    const std::string action = a->positional[0];
    if (a->lang != "en" && a->lang != "uk") throw UsageError("--lang: '" + io::excerpt(a->lang) + "' is not en or uk");
    const Language lang = a->lang == "uk" ? Language::kUk : Language::kEn;
    if (action != "check" && a->positional.size() > 1)
      throw UsageError("lessons " + io::excerpt(action) + ": unexpected argument '" + io::excerpt(a->positional[1]) + "'");
    if (a->positional.size() > 2) throw UsageError("lessons check: expected at most one lesson name");
    if (action == "schema") {
      std::cout << io::lesson_schema_markdown();
      return 0;
    }
    const std::vector<Lesson> lessons = io::builtin_lessons();
    if (action == "list") {
      if (a->markdown) {
        std::cout << io::lesson_list_markdown(lessons);
        return 0;
      }
      for (const Lesson& l : lessons)
        std::printf("%-26s %2zu steps  %s\n", l.name.c_str(), l.steps.size(), l.title.in(lang).c_str());
      return 0;
    }
    if (action != "check") throw UsageError("lessons: unknown action '" + io::excerpt(action) + "' (list, check, schema)");
    std::vector<const Lesson*> chosen;
    if (a->positional.size() == 2) {
      for (const Lesson& l : lessons)
        if (l.name == a->positional[1]) chosen.push_back(&l);
      if (chosen.empty()) {
        std::string names;
        for (const Lesson& l : lessons) names += " " + l.name;
        throw UsageError("unknown lesson '" + io::excerpt(a->positional[1]) + "' (lessons:" + names + ")");
      }
    } else {
      for (const Lesson& l : lessons) chosen.push_back(&l);
    }
    io::LessonContext ctx;
    ctx.data_dir = data_dir().string();
    std::optional<long> seed;
    if (*a->seed_opt) seed = parse_long("--seed", a->seed, 0);
    ctx.preset = [seed](const std::string& name) {
      Scenario s = io::load_scenario(preset_path(name).string());
      if (seed) s.seed = s.tuning.seed = static_cast<std::uint64_t>(*seed);
      return s;
    };
    int failed = 0, skipped = 0, total = 0;
    for (const Lesson* l : chosen) {
      const std::string source = "lessons/" + l->name + ".json";
      std::printf("%s: %s\n", l->name.c_str(), l->title.in(lang).c_str());
      for (std::size_t i = 0; i < l->steps.size(); ++i) {
        const LessonCheck& chk = l->steps[i].check;
        Lesson copy = *l;
        if (seed)
          for (LessonStep& st : copy.steps)
            if (st.setup.scenario) st.setup.scenario->seed = st.setup.scenario->tuning.seed = static_cast<std::uint64_t>(*seed);
        const CheckResult r = io::check_step(copy, i, ctx, source, lang);
        ++total;
        std::string what = std::string(check_kind_choices().name_of(chk.kind)) + "." + chk.stat;
        if (!chk.compare_set.empty()) what += " (" + chk.compare_as + " to " + chk.compare_set.front() + (chk.compare_set.size() > 1 ? ", ..." : "") + ")";
        if (!chk.relative_to.empty()) what += " / " + chk.relative_to;
        const char* verdict = r.skipped ? "SKIP" : r.passed ? "PASS" : "FAIL";
        failed += !r.skipped && !r.passed;
        skipped += r.skipped;
        const std::string unit = r.unit.empty() ? "" : " " + r.unit;
        if (r.skipped)
          std::printf("  step %zu/%zu %s %s: %s\n", i + 1, l->steps.size(), verdict, what.c_str(), r.note.c_str());
        else
          std::printf("  step %zu/%zu %s %s = %.4g%s, bound %s%s%s\n", i + 1, l->steps.size(), verdict, what.c_str(), r.value,
                      unit.c_str(), bound_text(chk).c_str(), unit.c_str(), r.note.empty() ? "" : ("  (" + r.note + ")").c_str());
      }
    }
    std::printf("%d checks: %d passed, %d failed, %d skipped\n", total, total - failed - skipped, failed, skipped);
    return failed == 0 ? 0 : kExitInput;
  };
}

// CLI11's help, with a positional shown as [NAME]: each command takes at most one (a
// second is collected only to be refused with a clear message).
class Formatter : public CLI::Formatter {
 public:
  std::string make_option_usage(const CLI::Option* opt) const override { return "[" + opt->get_name(true, false) + "]"; }
};

// CLI11's messages for a missing or repeated value, in this program's words.
std::string usage_message(const CLI::ParseError& e) {
  const std::string what = e.what();
  std::smatch m;
  if (std::regex_search(what, m, std::regex("^(-[^:]+): 1 required .* missing")))
    return m.str(1) + " needs a value";
  if (std::regex_search(what, m, std::regex("^(-[^:]+): At Most 1 required but received")))
    return m.str(1) + " is given more than once";
  if (std::regex_search(what, m, std::regex("^([^-:][^:]*): At Most [0-9]+ required but received")))
    return "too many arguments: expected one " + m.str(1);
  if (std::regex_search(what, m, std::regex("^The following arguments? (was|were) not expected: (.*)$"))) {
    const std::string first = m.str(2).substr(0, m.str(2).find(' '));
    return first.size() > 1 && first[0] == '-' ? "unknown option " + io::excerpt(first)
                                               : "unexpected argument '" + io::excerpt(first) + "'";
  }
  return what;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"magcone-cli: headless runs of the magcone estimator (hard-iron Kalman filter)", "magcone-cli"};
  app.set_version_flag("--version", std::string("magcone-cli ") + MAGCONE_VERSION);
  app.require_subcommand(0, 1);
  app.footer(std::string("\n") + kSynopsis + kFooter);
  auto formatter = std::make_shared<Formatter>();
  formatter->column_width(30);
  formatter->label("SUBCOMMAND", "COMMAND");
  app.formatter(formatter);
  std::vector<std::pair<std::string, std::function<int()>>> commands;
  for (auto add : {add_run, add_consistency, add_tune_q, add_tune_r, add_replay, add_replay_settings, add_devices, add_wmm,
                   add_settings, add_presets, add_lessons, cli::add_serial, cli::add_calibration}) {
    std::function<int()> f = add(app);
    CLI::App* sub = app.get_subcommands({}).back();
    sub->group("Commands");
    commands.emplace_back(sub->get_name(), std::move(f));
  }

  if (argc < 2) {
    std::fputs(kSynopsis, stderr);
    std::fputs(kFooter, stderr);
    return kExitUsage;
  }
  const std::string cmd = argv[1];
  try {
    if (cmd == "help") {
      std::cout << app.help();
      return 0;
    }
    if (cmd.empty() || cmd[0] != '-') {
      bool known = false;
      for (const auto& c : commands) known = known || c.first == cmd;
      if (!known)
        throw UsageError("unknown command '" + io::excerpt(cmd) +
                         "' (run, consistency, replay, tune-q, tune-r, wmm, settings, replay-settings, presets, lessons, serial, calibration, --help)");
    }
    try {
      app.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
      std::cout << app.help();  // that of the command asked about (CLI11 hands it on)
      return 0;
    } catch (const CLI::CallForVersion& e) {
      std::cout << e.what() << "\n";
      return 0;
    } catch (const CLI::ParseError& e) {
      throw UsageError(usage_message(e));
    }
    for (const auto& [name, run] : commands)
      if (app.got_subcommand(name)) return run();
    throw UsageError("no command given (run, consistency, replay, tune-q, tune-r, wmm, settings, replay-settings, presets, lessons, serial, calibration, --help)");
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
