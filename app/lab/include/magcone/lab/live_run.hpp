// A live device in the lab's panels: a live source (io::LiveSource: a serial port natively,
// the page's Web Serial bytes, a test's stream) polled into a growing Recording, written row
// by row to a generic CSV when asked (LiveRecorder), and replayed by the replay's own code
// over that growing recording (RecordingRun over Replay: extend() after each poll, a step
// only while Replay::ready()). So the live run IS the replay of its recording: the CSV
// replayed with the settings it ran with (effective_settings(), the sidecar REC.replay.json:
//   magcone-cli replay REC.csv --format generic --settings REC.replay.json)
// gives the same estimate, event for event.
// Start (the honest start of a replay, in real time): what a replay takes from the whole
// recording is fixed from its first seconds and written into the settings:
//   gyro bias  mode detect: the first rest period (find_rest_period, the detect limits),
//              as mode window over its times; none found within rest_wait_s of data: mode
//              none (the device's turn-on bias in the filter's model, as a replay without a
//              rest); modes window, value and none as given (window: once it has passed);
//   R, gyro noise  from that rest (noise_from_rest), written as values (noise_from_rest off);
//   the lag    magnetometer_delay as a value (no rotation to estimate it from yet: value_s,
//              0 by default);
//   intervals  nominal_gyro_dt_s, nominal_mag_dt_s: the medians of the first seconds;
//   stamps     lines without time (Raw:, Uni:): the clock's step error joins the gyro's
//              scale factor, filter.gyro_model.scale_factor = hypot(profile's,
//              SampleClock::step_error_rms()).
// The device ends (unplugged, hang-up, a read error): the run ends with the source's message,
// keeping what was recorded. stop() ends it by the user's wish; the port stays open (the
// calibration can still be sent, the sketch's Cal1:/Cal2: echo read) until the LiveRun goes.
// Calibration: the filter's hard iron (and the ellipsoid baseline's soft iron when asked) to
// the device in MotionCal's packet, only when calibration_verdict() says the split is
// resolved (io::CalibrationGate: rank 6 and every axis of the hard iron's 3-sigma within the
// bound); the echo that holds what was sent confirms it.
#pragma once

#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "magcone/io/calibration_io.hpp"
#include "magcone/io/json_settings.hpp"
#include "magcone/io/live_source.hpp"
#include "magcone/lab/recording_run.hpp"

namespace magcone::lab {

struct LiveRunSettings {
  double rest_wait_s = 10.0;  // mode detect: start without a rest after this much data
  double min_start_s = 1.0;   // at least this much data before the start (the nominal intervals)
  io::CalibrationGate calibration;
};

template <class V>
void describe(V& v, LiveRunSettings& s) {
  v.field("rest_wait_s", s.rest_wait_s, Meta{"s", 0.5, 3600.0, "gyro_bias mode detect: without a rest period in this much data the run starts without removing the bias"});
  v.field("min_start_s", s.min_start_s, Meta{"s", 0.1, 60.0, "data needed before the run starts (its nominal sample intervals come from it)"});
  v.object("calibration", s.calibration, Meta{"", 0, 0, "when the hard iron may be sent back to the device"});
}

enum class LivePhase { kWaiting, kRunning, kEnded };
const char* live_phase_name(LivePhase p);  // "waiting", "running", "ended"

// What was sent to the device and whether its echo confirmed it.
struct SentCalibration {
  double t_s = 0.0;  // the run's time when it was sent
  io::MagCalibration calibration;
  io::MotionCalCalibration packet;  // in the sensor axes, as sent
  bool confirmed = false;
};

class LiveRun {
 public:
  // base: the replay settings the run starts from (the device's defaults with the user's).
  LiveRun(std::unique_ptr<io::LiveSource> source, const ReplaySettings& base, const LiveRunSettings& settings = {});

  // Writes every sample to a generic CSV (those already taken first) and, once the run has
  // started, its settings beside it (sidecar_path()); false with why when it cannot open.
  bool record_to(const std::string& csv_path, std::string& why);
  const std::string& record_path() const { return csv_path_; }
  // REC.replay.json for REC.csv (the path with its .csv replaced, or .replay.json appended).
  static std::string sidecar_path(const std::string& csv_path);

  // Takes the samples that arrived (into the recording and the CSV), extends the run or
  // starts it once its start is set, reads the device's echo; ends the run when the source
  // has ended. Never waits, never throws. Returns the samples taken.
  std::size_t poll();
  // Ends the session: no more samples are taken (the port stays open). The run's remaining
  // events are the caller's to step (Lab::stop_live steps them into the history).
  void stop(const std::string& why);

  LivePhase phase() const { return phase_; }
  bool started() const { return run_ != nullptr; }
  // True once after the run started (the Lab resets its history then).
  bool take_started();
  RecordingRun* run() { return run_.get(); }
  const RecordingRun* run() const { return run_.get(); }
  const Recording& recording() const { return *recording_; }
  bool source_open() const { return source_ != nullptr; }
  const std::string& source_name() const { return source_name_; }
  io::LineProtocol protocol() const { return protocol_; }
  io::SensorAxes sensor_axes() const;  // the device's axes: z_up for Raw:/Uni: lines, frd for generic
  const io::LineStats& line_stats() const { return stats_; }
  const std::string& end_message() const { return end_message_; }  // why the run ended ("" before)
  bool ended_by_device() const { return ended_by_device_; }
  // The data so far (s) and, waiting for a rest, how much of the detect window is quiet.
  double data_span_s() const;
  const LiveRunSettings& settings() const { return settings_; }
  const ReplaySettings& base_settings() const { return base_; }
  // Until the run starts (it waits for a rest): whether the filter learns the soft iron
  // (filter.soft_iron_estimate; the device profile's choice otherwise). False once started:
  // the run's settings are fixed then, so that its recording replays to the same result.
  bool set_soft_iron_learnt(bool learn);
  // How the run started: the rest period used, or why none (English; "" before the start).
  const std::string& start_note() const { return start_note_; }
  // The settings the run steps with (valid once started): the sidecar's content.
  ReplaySettings effective_settings() const;
  std::size_t recorded_rows() const { return recorder_ ? recorder_->rows() : 0; }
  const std::string& record_error() const { return record_error_; }

  // --- Calibration -------------------------------------------------------------------------
  io::CalibrationVerdict calibration_verdict() const;
  // From the run's summary; soft_iron: the ellipsoid baseline fitted again over the readings
  // so far. Throws std::invalid_argument before the start or without that fit.
  io::MagCalibration calibration(bool soft_iron);
  // MotionCal's packet to the device when the verdict says resolved; false with why.
  bool send_calibration(bool soft_iron, std::string& why);
  const std::optional<SentCalibration>& sent_calibration() const { return sent_; }

 private:
  void try_start(bool at_end);
  void write_sidecar();

  std::unique_ptr<io::LiveSource> source_;
  std::string source_name_;
  io::LineProtocol protocol_ = io::LineProtocol::kAuto;
  ReplaySettings base_;
  LiveRunSettings settings_;
  std::shared_ptr<Recording> recording_;
  std::unique_ptr<RecordingRun> run_;
  ReplaySettings effective_;
  LivePhase phase_ = LivePhase::kWaiting;
  bool just_started_ = false, ended_by_device_ = false;
  std::string start_note_, end_message_;
  io::LineStats stats_;
  std::vector<io::LiveSample> batch_;
  std::string csv_path_, record_error_;
  std::ofstream csv_;
  std::unique_ptr<io::LiveRecorder> recorder_;
  std::optional<SentCalibration> sent_;
};

// A live run as JSON for summaries and the page: the replay summary of the run (as
// magcone-cli replay writes it; null before the start) under "summary", and "live": the
// source, the protocol, the phase and why it ended, the lines by kind and the skipped ones
// by reason, the start, the recording and its sidecar, the calibration verdict, the
// calibration (null until resolved) and what was sent.
io::Json live_run_to_json(const LiveRun& run);

}  // namespace magcone::lab
