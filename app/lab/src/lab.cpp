// App-state layer (lab.hpp).
#include "magcone/lab/lab.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "magcone/io/recording_io.hpp"
#include "magcone/io/scenario_io.hpp"
#include "magcone/lab/presets.hpp"

namespace magcone::lab {

namespace {

const EmbeddedPreset* find_preset(const std::string& name) {
  for (const auto& p : embedded_presets())
    if (name == p.name) return &p;
  return nullptr;
}

Scenario preset_scenario(const std::string& name) {
  const EmbeddedPreset* p = find_preset(name);
  if (!p) throw std::invalid_argument("unknown preset '" + name + "'");
  return io::parse_scenario(p->json, std::string("preset ") + p->name);
}

}  // namespace

Lab::Lab(const LabSettings& settings) : Lab(preset_scenario(settings.default_preset), settings) {
  preset_name_ = settings.default_preset;
}

Lab::Lab(const Scenario& scenario, const LabSettings& settings)
    : settings_(settings),
      edited_(scenario),
      sim_(std::make_unique<Simulation>(scenario)),
      history_(sim_->scenario().gyro.rate_hz, settings.history) {
  edited_ = sim_->scenario();
  do_step();  // t = 0: the first sample, so every view has something to show
}

ChangeKind Lab::classify() const {
  Scenario live = running();
  copy_live_settings(live, edited_);
  const std::string want = io::scenario_to_string(edited_);
  if (want == io::scenario_to_string(running())) return ChangeKind::kNone;
  return want == io::scenario_to_string(live) ? ChangeKind::kLive : ChangeKind::kRestart;
}

ChangeKind Lab::edited_changed() {
  const auto problems = validate(edited_);
  if (!problems.empty()) {
    std::string text = "not applied:";
    for (const auto& p : problems) text += " " + p + ";";
    text.pop_back();
    set_message(text, true);
    return ChangeKind::kNone;
  }
  const ChangeKind kind = classify();
  try {
    if (kind == ChangeKind::kLive) {
      const MagFilterSettings& before = running().filter;
      const bool prior_changed = before.bounded_prior != edited_.filter.bounded_prior ||
                                 (edited_.filter.bounded_prior && before.field_bound_uT != edited_.filter.field_bound_uT);
      sim_->apply_live(edited_);
      set_message("applied on the fly at t = " + std::to_string(sim_->time_s()).substr(0, 6) + " s" +
                      (prior_changed ? "; the bounded prior acts from the next Reset" : ""),
                  false);
    } else if (kind == ChangeKind::kRestart) {
      const bool was_playing = playing_;
      if (!start(edited_, "edit")) return ChangeKind::kNone;
      playing_ = was_playing;
      set_message("run restarted from t = 0", false);
    }
  } catch (const std::exception& e) {
    set_message(std::string("not applied: ") + e.what(), true);
    return ChangeKind::kNone;
  }
  if (kind != ChangeKind::kNone) preset_name_.clear();
  return kind;
}

void Lab::revert_edit() {
  edited_ = running();
  set_message("edit reverted", false);
}

bool Lab::start(const Scenario& scenario, const std::string& source) {
  std::unique_ptr<Simulation> next;
  try {
    next = std::make_unique<Simulation>(scenario);
  } catch (const std::exception& e) {
    set_message(source + ": " + e.what(), true);
    return false;
  }
  sim_ = std::move(next);
  recording_.reset();
  history_ = History(sim_->scenario().gyro.rate_hz, settings_.history);
  edited_ = sim_->scenario();
  carry_steps_ = 0.0;
  playing_ = false;
  ++run_id_;
  do_step();
  return true;
}

bool Lab::load_preset(const std::string& name) {
  Scenario s;
  try {
    s = preset_scenario(name);
  } catch (const std::exception& e) {
    set_message(e.what(), true);
    return false;
  }
  if (!start(s, "preset " + name)) return false;
  preset_name_ = name;
  set_message("loaded preset " + name, false);
  return true;
}

bool Lab::load_json(const std::string& text, const std::string& source) {
  Scenario s;
  try {
    s = io::parse_scenario(text, source);
  } catch (const std::exception& e) {
    set_message(e.what(), true);
    return false;
  }
  if (!start(s, source)) return false;
  preset_name_.clear();
  set_message("loaded " + source, false);
  return true;
}

bool Lab::load_file(const std::string& path) {
  Scenario s;
  try {
    s = io::load_scenario(path);
  } catch (const std::exception& e) {
    set_message(e.what(), true);
    return false;
  }
  if (!start(s, path)) return false;
  preset_name_.clear();
  set_message("loaded " + path, false);
  return true;
}

bool Lab::save_file(const std::string& path) {
  try {
    io::save_scenario(running(), path);
  } catch (const std::exception& e) {
    set_message(e.what(), true);
    return false;
  }
  set_message("saved " + path, false);
  return true;
}

std::string Lab::scenario_json() const { return io::scenario_to_string(running()); }

bool Lab::load_recording(const std::string& path, const std::string& format) {
  Recording rec;
  try {
    std::string f = format;
    if (f == "auto") {
      f = guess_recording_format(path);
      if (f.empty()) throw std::invalid_argument(path + ": cannot open");
    }
    rec = io::load_recording(path, io::parse_recording_format(f));
  } catch (const std::exception& e) {
    set_message(e.what(), true);
    return false;
  }
  const std::string device = rec.format;
  return start_recording(std::move(rec), path, with_device_defaults(replay_settings_, device));
}

bool Lab::reload_recording() {
  if (!recording_) return false;
  const std::string source = recording_->recording().source;  // recording_ is replaced
  return start_recording(recording_->recording(), source, replay_settings_);
}

ReplaySettings with_device_defaults(const ReplaySettings& current, const std::string& format) {
  ReplaySettings next = replay_defaults(format);
  next.t_from_s = current.t_from_s;
  next.t_to_s = current.t_to_s;
  next.settle_s = current.settle_s;
  next.earth_field = current.earth_field;
  next.gyro_bias = current.gyro_bias;
  next.filter.field_aid.enabled = current.filter.field_aid.enabled;
  next.filter.propagation = current.filter.propagation;
  next.filter.process_model = current.filter.process_model;
  next.filter.observable_update = current.filter.observable_update;
  next.filter.bounded_prior = current.filter.bounded_prior;
  next.filter.hard_iron_walk_uT_sqrt_s = current.filter.hard_iron_walk_uT_sqrt_s;
  return next;
}

bool Lab::start_recording(Recording rec, const std::string& source, const ReplaySettings& settings) {
  std::unique_ptr<RecordingRun> next;
  try {
    next = std::make_unique<RecordingRun>(std::move(rec), settings);
  } catch (const std::exception& e) {
    set_message(source + ": " + e.what(), true);
    return false;
  }
  replay_settings_ = settings;
  const bool was_playing = playing_;
  recording_ = std::move(next);
  history_ = History(recording_->nominal_rate_hz(), settings_.history);
  history_.on_step(recording_->snapshot(), recording_->observability(), field_aid_enabled(),
                     recording_->snapshot().sensors.has_mag);
  carry_steps_ = 0.0;
  playing_ = was_playing;
  ++run_id_;
  const Recording& r = recording_->recording();
  const std::size_t slash = source.find_last_of('/');
  const std::string name = slash == std::string::npos || slash + 1 == source.size() ? source : source.substr(slash + 1);
  set_message("replaying " + name + " (" + r.format + ": " + std::to_string(r.imu.size()) + " gyro, " +
                  std::to_string(r.mag.size()) + " magnetometer" + (r.truth.empty() ? ", no reference)" : ", reference)"),
              false);
  return true;
}

void Lab::close_recording() {
  if (!recording_) return;
  recording_.reset();
  history_ = History(sim_->scenario().gyro.rate_hz, settings_.history);
  ++run_id_;
  sim_->reset();
  do_step();
  set_message("back to the simulation", false);
}

double Lab::time_s() const { return recording_ ? recording_->time_s() : sim_->time_s(); }
double Lab::begin_s() const { return recording_ ? recording_->begin_s() : 0.0; }
double Lab::end_s() const { return recording_ ? recording_->end_s() : sim_->scenario().duration_s; }
bool Lab::done() const { return recording_ ? recording_->done() : sim_->done(); }
const Snapshot& Lab::snapshot() const { return recording_ ? recording_->snapshot() : sim_->snapshot(); }
const Estimator& Lab::estimator() const { return recording_ ? recording_->estimator() : sim_->estimator(); }
const ObservabilityResult& Lab::observability() const {
  return recording_ ? recording_->observability() : sim_->observability();
}
const Vec3& Lab::field_nav_uT() const { return recording_ ? recording_->field_nav_uT() : sim_->field_nav_uT(); }
ConeAnalysis Lab::cone(ConeReading reading, int samples) const {
  return recording_ ? recording_->cone(reading, samples) : sim_->cone(reading, samples);
}
bool Lab::field_aid_enabled() const {
  return recording_ ? recording_->settings().filter.field_aid.enabled : running().filter.field_aid.enabled;
}
bool Lab::truth_known() const { return recording_ ? recording_->truth_now() : true; }

void Lab::set_playing(bool on) {
  if (on && done()) restart();
  playing_ = on;
  carry_steps_ = 0.0;
}

void Lab::set_speed(double x) {
  if (!std::isfinite(x)) return;
  speed_ = std::clamp(x, settings_.min_speed, settings_.max_speed);
}

void Lab::do_step() {
  if (recording_) {
    if (recording_->step())
      history_.on_step(recording_->snapshot(), recording_->observability(), field_aid_enabled(),
                       recording_->snapshot().sensors.has_mag);
  } else if (sim_->step()) {
    history_.on_step(sim_->snapshot(), sim_->observability(), running().filter.field_aid.enabled,
                     sim_->snapshot().sensors.has_mag);
  }
}

std::size_t Lab::advance(double wall_dt_s) {
  if (!playing_ || !(wall_dt_s > 0.0)) return 0;
  const double rate_hz = recording_ ? recording_->nominal_rate_hz() : running().gyro.rate_hz;
  carry_steps_ += std::min(wall_dt_s, 0.25) * speed_ * rate_hz;
  const auto want = static_cast<std::size_t>(carry_steps_);
  const std::size_t n = std::min(want, settings_.max_steps_per_advance);
  carry_steps_ -= static_cast<double>(want);
  std::size_t taken = 0;
  for (; taken < n && !done(); ++taken) do_step();
  if (done()) playing_ = false;
  return taken;
}

bool Lab::step_once() {
  playing_ = false;
  if (done()) return false;
  do_step();
  return true;
}

void Lab::run_until(double t_s) {
  const double half_step = recording_ ? 0.5 / recording_->nominal_rate_hz() : 0.5 * sim_->dt_s();
  while (!done() && time_s() + half_step < t_s) do_step();
}

void Lab::restart() {
  if (recording_) {
    recording_->reset();
  } else {
    sim_->reset();
  }
  history_.clear();
  carry_steps_ = 0.0;
  ++run_id_;
  if (recording_)
    history_.on_step(recording_->snapshot(), recording_->observability(), field_aid_enabled(),
                     recording_->snapshot().sensors.has_mag);
  else
    do_step();
}

void Lab::set_message(std::string text, bool error) {
  message_ = std::move(text);
  message_is_error_ = error;
}

}  // namespace magcone::lab
