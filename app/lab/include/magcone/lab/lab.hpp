// The app-state layer between the panels and the core: the scenario the panels edit, the
// running Simulation (the only copy of estimator state), the plot History and the run
// controls. No GL, no ImGui: tests drive it directly.
//
// Editing: panels change edited() and call edited_changed(). The change is classified
// against the running scenario with copy_live_settings (simulation.hpp):
//   kLive     only live fields differ: Simulation::apply_live, the run goes on;
//   kRestart  anything else differs: a new Simulation from t = 0, history cleared;
// an edit that does not validate leaves the running simulation untouched, keeps the edit
// for the user to fix, and sets an error message naming the problem.
// Time: advance(wall_dt) steps speed * wall_dt seconds of simulated time while playing
// (fractional steps carried over), at most max_steps_per_advance steps per call.
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include <optional>
#include <vector>

#include "magcone/lab/history.hpp"
#include "magcone/lab/lesson_mode.hpp"
#include "magcone/lab/live_run.hpp"
#include "magcone/lab/recording_run.hpp"
#include "magcone/lab/tuner.hpp"
#include "magcone/lesson.hpp"
#include "magcone/settings.hpp"
#include "magcone/simulation.hpp"

namespace magcone::lab {

enum class ChangeKind { kNone, kLive, kRestart };

struct LabSettings {
  std::string default_preset = "rest-spin-tumble";
  double min_speed = 0.1;       // x real time
  double max_speed = 50.0;
  std::size_t max_steps_per_advance = 20000;
  HistorySettings history;
  std::string data_dir;         // where a lesson's replay step finds its recording ("": none)
  // The page: data_dir is its memory, filled from the site it came from. A recording that
  // is not there and not fetchable is "not part of this site" (no folder to put it in).
  bool site = false;
  TunerSettings tuner;
};

// Where the student stands in a step's check: measuring (the span not covered yet, value so
// far), or the verdict once the run covers the check's span (its end; the cone's reading;
// a replay's end).
struct StepVerdict {
  bool ready = false;
  double value_so_far = std::numeric_limits<double>::quiet_NaN();
  double span_end_s = 0.0;   // the simulated time the verdict waits for
  CheckResult result;        // when ready
};

// replay_defaults(device) (the filter's model of that device: gyro errors, soft iron, its
// calibration claim) with what the user chose and a new file does not change kept from
// current: the replay window and settle time, the site's field, the gyro-bias removal,
// the |T| = B aid, the propagation form and the paper / consistent parts of the filter
// (filter_model.hpp).
ReplaySettings with_device_defaults(const ReplaySettings& current, const DeviceProfile& device);

// A built-in preset (presets.hpp), parsed once and kept (the app starts with one twice);
// throws std::invalid_argument naming an unknown one.
Scenario preset_scenario(const std::string& name);

// A port a front end can open for a live run (natively the serial ports libserialport
// lists), and the opening; the Lab's picker asks the connector the front end gave it.
struct LivePort {
  std::string path;
  std::string description;  // e.g. "Teensyduino USB Serial (16c0:0483)"
};
class LiveConnector {
 public:
  virtual ~LiveConnector() = default;
  virtual std::vector<LivePort> list_ports(std::string& error) = 0;
  // nullptr with error set when the port cannot be opened.
  virtual std::unique_ptr<io::LiveSource> open(const std::string& path, int baud, std::string& error) = 0;
};

// How a live run starts: its settings (nothing: the device's defaults with the user's choices,
// as a recording's), where it records (a generic CSV and its .replay.json; "": nowhere).
struct LiveStart {
  std::optional<ReplaySettings> settings;
  LiveRunSettings live;
  std::string record_path;
};

class Lab {
 public:
  explicit Lab(const LabSettings& settings = LabSettings{});  // starts the default preset, paused
  explicit Lab(const Scenario& scenario, const LabSettings& settings = LabSettings{});

  // --- Editing --------------------------------------------------------------------------
  Scenario& edited() { return edited_; }
  const Scenario& edited() const { return edited_; }
  const Scenario& running() const { return sim_->scenario(); }
  // What applying edited() would do.
  ChangeKind classify() const;
  // Applies edited() (see above); returns what it did (kNone also when it was rejected).
  ChangeKind edited_changed();
  // Throws the edit away: edited() becomes the running scenario again.
  void revert_edit();

  // --- Scenarios ------------------------------------------------------------------------
  // Each returns true on success; on failure the running scenario is untouched and
  // message() says why, naming the source.
  bool load_preset(const std::string& name);
  // The running scenario is the built-in preset `name` as it is (the app starts with it):
  // named so, and said so, without starting the run again.
  void adopt_preset(const std::string& name);
  bool load_json(const std::string& text, const std::string& source);
  bool load_file(const std::string& path);
  bool save_file(const std::string& path);
  std::string scenario_json() const;  // the running scenario as JSON
  const std::string& preset_name() const { return preset_name_; }  // "" when not a preset

  // --- Recordings -----------------------------------------------------------------------
  // Replays a recording in the same panels instead of the simulation, which waits as it was
  // until close_recording(). format: broad, sunsided, xio, generic, phyphox, or auto (guessed from
  // the path and header, guess_recording_format). On failure nothing changes and message()
  // names the file (and line and column where the reader found the problem).
  bool load_recording(const std::string& path, const std::string& format = "auto");
  // Replays the loaded recording again from its start with replay_settings().
  bool reload_recording();
  // The device profile recordings are replayed with (a built-in name, io::builtin_devices;
  // "unknown" at first, whatever the file's layout). Choosing one while a recording plays
  // replays it again with that device's defaults (with_device_defaults).
  const std::string& device() const { return device_; }
  bool set_device(const std::string& name);
  void close_recording();
  bool replaying() const { return recording() != nullptr; }
  // While a live device is open, its run (none before it starts); else the loaded recording.
  const RecordingRun* recording() const { return live_ ? live_->run() : recording_.get(); }
  // The settings of the next reload (the panels edit them). Loading a recording starts from
  // with_device_defaults(these, its format): the device's filter defaults, the user's
  // window, site, gyro-bias removal, aid and choice of filter kept.
  ReplaySettings& replay_settings() { return replay_settings_; }
  const ReplaySettings& replay_settings() const { return replay_settings_; }

  // --- A live device (live_run.hpp) ---------------------------------------------------------
  // Shows a live source in the same panels (the simulation or recording waits as it was
  // until close_live()): replaying() and recording() are the live run's once it has started.
  // While it plays, advance() takes what arrived and steps the run in real time; paused, the
  // samples are still taken and recorded, and the run catches up on play. false (message()
  // says why) when the recording cannot be opened.
  bool start_live(std::unique_ptr<io::LiveSource> source, const LiveStart& start = {});
  // Opens a port through the connector and starts a live run on it (record_path as above).
  bool connect_port(const std::string& path, int baud, const std::string& record_path = "");
  // Ends the session (the recording is kept, the port stays open for the calibration); the
  // run's last events are stepped, the baselines fitted over every reading.
  void stop_live(const std::string& why = "stopped");
  void close_live();  // closes the port; back to what was shown before
  bool live() const { return live_ != nullptr; }
  const LiveRun* live_run() const { return live_.get(); }
  // LiveRun::set_soft_iron_learnt on the live run (false without one, or once it started).
  bool set_live_soft_iron_learnt(bool learn) { return live_ && live_->set_soft_iron_learnt(learn); }
  // Takes what the source has now without stepping (the page calls it as bytes arrive, so
  // each chunk is stamped when it came; advance() does it too).
  void poll_live();
  // MotionCal's packet with the live run's calibration, when its verdict says resolved.
  bool send_calibration(bool soft_iron);
  // The calibration of the live run or the recording as JSON and a C header ("": not that
  // one), when the verdict says resolved; message() says what was written or why not.
  bool export_calibration(const std::string& json_path, const std::string& header_path, bool soft_iron);
  io::CalibrationVerdict calibration_verdict() const;
  void set_live_connector(std::unique_ptr<LiveConnector> c) { connector_ = std::move(c); }
  LiveConnector* live_connector() const { return connector_.get(); }

  // --- What the panels show: the simulation, or the recording while one is loaded -------
  double time_s() const;
  double begin_s() const;
  double end_s() const;
  bool done() const;
  const Snapshot& snapshot() const;
  const Estimator& estimator() const;
  const ObservabilityResult& observability() const;
  const Vec3& field_nav_uT() const;
  ConeAnalysis cone(ConeReading reading, int samples = 72) const;
  bool field_aid_enabled() const;
  bool truth_known() const;  // the simulation always; a recording once its reference has begun

  // --- Run control ----------------------------------------------------------------------
  bool playing() const { return playing_; }
  void set_playing(bool on);
  void toggle_playing() { set_playing(!playing_); }
  double speed() const { return speed_; }
  void set_speed(double x);  // clamped to [min_speed, max_speed]
  // Advances simulated time by speed * wall_dt_s while playing; returns the steps taken.
  std::size_t advance(double wall_dt_s);
  // Exactly one sample (also while paused); pauses the run.
  bool step_once();
  // Runs until t >= t_s (or the end), whatever playing says: for tests and --advance.
  void run_until(double t_s);
  void restart();  // t = 0 with the running scenario (live changes included)

  // --- Lessons (lesson.hpp) ----------------------------------------------------------------
  // Opening a step sets the lab up as loading a preset does (step_scenario, or the step's
  // recording); a kept step keeps the run, which the trackers of every step sharing it
  // have watched from t = 0 (one CheckTracker per step of the chain, fed by do_step).
  // apply_action: the step's slider or toggle at its headless value (the screenshot and
  // the tests); the student otherwise does it. step counts from 0.
  const std::vector<Lesson>& lessons() const;
  const Lesson* find_lesson(const std::string& name) const;
  bool open_lesson(const std::string& name, std::size_t step, bool apply_action = false);
  void close_lesson();
  // Recordings the front end can fetch into data_dir (the page: those its site carries, by
  // their path under data_dir). A step whose recording is absent but fetchable waits for it
  // (no verdict) and names it here until recording_arrived(); error non-empty: it could
  // not be fetched, and the step is skipped saying why.
  void set_fetchable_recordings(std::vector<std::string> files) { fetchable_ = std::move(files); }
  const std::vector<std::string>& fetchable_recordings() const { return fetchable_; }
  const std::string& awaited_recording() const { return awaited_; }
  void recording_arrived(const std::string& file, const std::string& error = "");
  // The recording (path under data_dir) the open step was skipped for, absent ("" none).
  const std::string& missing_recording() const { return missing_; }
  bool lesson_active() const { return lesson_ != nullptr; }
  const Lesson* lesson() const { return lesson_; }
  std::size_t lesson_step() const { return step_; }
  const LessonStep* current_step() const;
  bool next_step();
  bool previous_step();
  void restart_step();  // the step's setup again (a kept step: its run from t = 0), answer cleared
  // The prediction: a choice index (-1: none), locked once the run moves past its first sample.
  int answer() const { return answer_; }
  bool answer_locked() const;
  bool choose_answer(int choice);
  // The step's action: pressed Play, the slider inside its range, the toggle at its value,
  // the run past the time. Steps with no action are done.
  bool action_done() const;
  StepVerdict step_verdict() const;
  // The language of the lesson texts and the status messages (the UI's language): a switch
  // says the current message again in the new language.
  Language lesson_language() const { return language_; }
  void set_lesson_language(Language l);
  const LessonProgress& progress() const { return progress_; }
  void set_progress(const LessonProgress& p) { progress_ = p; }
  // True once after the progress changed (a step passed): the front end saves it then.
  bool take_progress_changed();

  // --- Tuning (tuner.hpp) ----------------------------------------------------------------
  // The runs work on the running scenario, a slice per tune_slice() (the app calls it once a
  // frame, playing or paused). apply_tuned sets the edited scenario's filter.q_uT2 (or
  // filter.r_uT) to the result and applies it as a slider edit does; use_constant_model
  // also selects Q = q E, the only process model that uses q. Returns false (message()
  // says why) without a finished result, or when the edit does not validate.
  Tuner& tuner() { return tuner_; }
  const Tuner& tuner() const { return tuner_; }
  void start_tuning(TuneKind kind) { tuner_.start(kind, running()); }
  std::size_t tune_slice() { return tuner_.slice(); }
  bool apply_tuned(TuneKind kind, bool use_constant_model = false);

  const Simulation& sim() const { return *sim_; }
  const History& history() const { return history_; }
  const LabSettings& settings() const { return settings_; }
  // Status line: the last load/save/apply outcome.
  const std::string& message() const { return message_; }
  bool message_is_error() const { return message_is_error_; }
  // Incremented whenever the run restarts (views reset their caches on change).
  unsigned run_id() const { return run_id_; }

 private:
  bool start(const Scenario& scenario, const std::string& source);
  bool start_recording(Recording recording, const std::string& source, const ReplaySettings& settings);
  RecordingRun* shown() { return live_ ? live_->run() : recording_.get(); }
  std::size_t advance_live();
  void live_started();
  void live_ended();
  void do_step();
  void set_message(std::string text, bool error);
  // A message in the UI language, said again when the language changes.
  void set_message(std::function<std::string(Language)> text, bool error);
  void reset_trackers();
  void update_verdict();
  std::size_t chain_base(std::size_t step) const;
  double span_end_s() const;

  LabSettings settings_;
  Scenario edited_;
  std::unique_ptr<Simulation> sim_;
  std::unique_ptr<RecordingRun> recording_;
  double replay_t0_s_ = 0.0;  // the replay's time when it was loaded (a lesson's answer locks after it)
  std::unique_ptr<LiveRun> live_;
  std::unique_ptr<LiveConnector> connector_;
  bool live_end_told_ = false;
  ReplaySettings replay_settings_ = replay_defaults();  // a first load keeps these as the user's choices
  std::string device_ = "unknown";
  History history_;
  std::string preset_name_;
  bool playing_ = false;
  double speed_ = 1.0;
  double carry_steps_ = 0.0;
  std::string message_;
  std::function<std::string(Language)> message_text_;  // empty: message_ has no translation
  bool message_is_error_ = false;
  unsigned run_id_ = 0;

  Tuner tuner_;

  mutable std::vector<Lesson> lessons_;  // lessons(): parsed on first use
  mutable bool lessons_parsed_ = false;
  const Lesson* lesson_ = nullptr;
  std::size_t step_ = 0, chain_begin_ = 0;
  std::vector<CheckTracker> trackers_;  // steps chain_begin_ ... of the kept run
  std::optional<CheckResult> verdict_;
  std::string step_note_;               // a replay step that cannot run here: why
  std::vector<std::string> fetchable_;
  std::string awaited_;                 // the open step's recording, being fetched
  std::string missing_;                 // the open step's recording, absent
  int answer_ = -1;
  Language language_ = Language::kEn;
  LessonProgress progress_;
  bool progress_changed_ = false;
};

}  // namespace magcone::lab
