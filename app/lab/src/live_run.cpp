// A live device replayed as its recording grows (live_run.hpp).
#include "magcone/lab/live_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "magcone/io/live_json.hpp"
#include "magcone/io/motioncal.hpp"
#include "magcone/io/replay_io.hpp"

namespace magcone::lab {

namespace {

template <class Record>
double median_interval(const std::vector<Record>& v) {
  std::vector<double> d;
  d.reserve(v.size());
  for (std::size_t i = 1; i < v.size(); ++i) d.push_back(v[i].t_s - v[i - 1].t_s);
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

std::string fixed(const char* fmt, double a, double b = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

}  // namespace

const char* live_phase_name(LivePhase p) {
  switch (p) {
    case LivePhase::kWaiting: return "waiting";
    case LivePhase::kRunning: return "running";
    case LivePhase::kEnded: return "ended";
  }
  return "?";
}

LiveRun::LiveRun(std::unique_ptr<io::LiveSource> source, const ReplaySettings& base, const LiveRunSettings& settings)
    : source_(std::move(source)), base_(base), settings_(settings), recording_(std::make_shared<Recording>()) {
  source_name_ = source_ ? source_->name() : "";
  recording_->source = "live " + source_name_;
  recording_->format = "generic";
}

std::string LiveRun::sidecar_path(const std::string& csv_path) {
  const std::string ext = ".csv";
  if (csv_path.size() > ext.size() && csv_path.compare(csv_path.size() - ext.size(), ext.size(), ext) == 0)
    return csv_path.substr(0, csv_path.size() - ext.size()) + ".replay.json";
  return csv_path + ".replay.json";
}

bool LiveRun::record_to(const std::string& path, std::string& why) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    why = path + ": cannot open for writing";
    return false;
  }
  csv_ = std::move(out);
  csv_path_ = path;
  record_error_.clear();
  recorder_ = std::make_unique<io::LiveRecorder>(csv_);
  // What was taken before: the live recording holds each sample's magnetometer reading at
  // the sample's own time stamp.
  std::size_t k = 0;
  const Recording& r = *recording_;
  for (const ImuRecord& imu : r.imu) {
    io::LiveSample s;
    s.t_s = imu.t_s;
    s.gyro_body_rad_s = imu.gyro_body_rad_s;
    s.accel_body_m_s2 = imu.accel_body_m_s2;
    if (k < r.mag.size() && r.mag[k].t_s == imu.t_s) {
      s.has_mag = true;
      s.mag_body_uT = r.mag[k++].mag_body_uT;
    }
    recorder_->write(s);
  }
  csv_.flush();
  if (run_) write_sidecar();
  return true;
}

void LiveRun::write_sidecar() {
  if (csv_path_.empty()) return;
  const std::string path = sidecar_path(csv_path_);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << io::to_json(effective_settings()).dump(2) << "\n";
  if (!out) record_error_ = path + ": cannot write";
}

bool LiveRun::set_soft_iron_learnt(bool learn) {
  if (run_) return false;
  base_.filter.soft_iron_estimate = learn;
  return true;
}

bool LiveRun::take_started() {
  const bool s = just_started_;
  just_started_ = false;
  return s;
}

double LiveRun::data_span_s() const {
  const auto& imu = recording_->imu;
  return imu.size() < 2 ? 0.0 : imu.back().t_s - imu.front().t_s;
}

io::SensorAxes LiveRun::sensor_axes() const {
  return protocol_ == io::LineProtocol::kGeneric ? io::SensorAxes::kFrd : io::SensorAxes::kZUp;
}

std::size_t LiveRun::poll() {
  if (!source_) return 0;
  batch_.clear();
  const bool open = source_->poll(batch_);
  std::size_t taken = 0;
  if (phase_ != LivePhase::kEnded) {
    for (const io::LiveSample& s : batch_) {
      // The decoder's stamps increase; a sample that would not (a source of another kind)
      // cannot join a recording.
      if (!recording_->imu.empty() && !(s.t_s > recording_->imu.back().t_s)) continue;
      io::append_live_sample(*recording_, s);
      if (recorder_) recorder_->write(s);
      ++taken;
    }
    if (taken && recorder_) {
      csv_.flush();
      if (!csv_) record_error_ = csv_path_ + ": write error";
    }
    if (run_ && taken) run_->extend();
    if (!run_ && taken) try_start(false);
  }
  protocol_ = source_->protocol() != io::LineProtocol::kAuto ? source_->protocol() : protocol_;
  stats_ = source_->stats();
  if (sent_ && !sent_->confirmed && io::echo_confirms(source_->calibration_echo(), sent_->packet)) sent_->confirmed = true;
  if (!open) {
    const std::string why = source_->end_message();
    source_.reset();
    if (phase_ != LivePhase::kEnded) {
      ended_by_device_ = true;
      stop(why);
    }
  }
  return taken;
}

void LiveRun::stop(const std::string& why) {
  if (phase_ == LivePhase::kEnded) return;
  if (!run_) try_start(true);
  phase_ = LivePhase::kEnded;
  end_message_ = why;
  if (recorder_) {
    csv_.flush();
    if (!csv_) record_error_ = csv_path_ + ": write error";
  }
}

void LiveRun::try_start(bool at_end) {
  const Recording& r = *recording_;
  if (r.imu.size() < 10 || r.mag.size() < 10) return;
  const double span = data_span_s();
  if (!at_end && span < settings_.min_start_s) return;
  ReplaySettings s = base_;
  const GyroBiasSettings& g = base_.gyro_bias;
  switch (g.mode) {
    case GyroBiasMode::kDetect: {
      const auto rest = find_rest_period(r, g);
      if (rest) {
        s.gyro_bias.mode = GyroBiasMode::kWindow;
        s.gyro_bias.window_from_s = rest->first;
        s.gyro_bias.window_to_s = rest->second;
        start_note_ = fixed("gyro bias from the rest %.2f-%.2f s", rest->first, rest->second);
      } else if (at_end || span >= settings_.rest_wait_s) {
        s.gyro_bias.mode = GyroBiasMode::kNone;
        start_note_ = fixed("no rest period in the first %.1f s: gyro bias not removed", span);
      } else {
        return;
      }
      break;
    }
    case GyroBiasMode::kWindow:
      if (!at_end && r.imu.back().t_s <= g.window_to_s) return;
      start_note_ = fixed("gyro bias from the given window %.2f-%.2f s", g.window_from_s, g.window_to_s);
      break;
    case GyroBiasMode::kValue: start_note_ = "gyro bias: the given value"; break;
    case GyroBiasMode::kNone: start_note_ = "no gyro bias removed"; break;
  }
  // Lines without time are stamped by the clock, whose step errors act on the gyro as a
  // scale-factor error (SampleClock::step_error_rms): the filter's gyro model holds it.
  if (protocol_ == io::LineProtocol::kRaw || protocol_ == io::LineProtocol::kUni) {
    double& sf = s.filter.gyro_model.scale_factor;
    sf = std::hypot(sf, io::SampleClock::step_error_rms());
  }
  // What a replay would take from the whole recording, fixed now (see the header).
  s.magnetometer_delay.estimate = false;
  if (!(s.nominal_gyro_dt_s > 0.0)) s.nominal_gyro_dt_s = median_interval(r.imu);
  if (!(s.nominal_mag_dt_s > 0.0)) s.nominal_mag_dt_s = median_interval(r.mag);
  try {
    run_ = std::make_unique<RecordingRun>(recording_, s);
  } catch (const std::exception& e) {
    start_note_ = std::string("cannot start: ") + e.what();
    run_.reset();
    phase_ = LivePhase::kEnded;
    end_message_ = start_note_;
    return;
  }
  // The sidecar: the settings as the run resolved them (R and the gyro noise from the rest
  // as values; the bias as the window, its value beside it for a reader, unused there).
  effective_ = run_->settings();
  if (effective_.noise_from_rest && run_->gyro_bias().found) effective_.noise_from_rest = false;
  if (run_->gyro_bias().found) effective_.gyro_bias.value_deg_s = run_->gyro_bias().bias_rad_s / kRadPerDeg;
  phase_ = LivePhase::kRunning;
  just_started_ = true;
  write_sidecar();
}

ReplaySettings LiveRun::effective_settings() const { return run_ ? effective_ : base_; }

io::CalibrationVerdict LiveRun::calibration_verdict() const {
  if (!run_) return io::CalibrationVerdict{};
  const MagFilter& m = run_->estimator().mag();
  return io::calibration_verdict(run_->observability(), run_->settings().filter.field_aid.enabled, m.hard_iron_3sigma_uT(),
                                 settings_.calibration);
}

io::MagCalibration LiveRun::calibration(bool soft_iron) {
  if (!run_) throw std::invalid_argument("the live run has not started");
  if (soft_iron) run_->refit_baselines();
  io::MagCalibration c = io::calibration_from_summary(run_->summary(), sensor_axes(), soft_iron);
  c.source = "magcone live run (" + source_name_ + ", device " + run_->settings().device + ")" +
             (soft_iron ? ", soft iron of the ellipsoid fit" : run_->summary().soft_iron_learnt ? ", soft iron learnt by the filter" : "");
  return c;
}

bool LiveRun::send_calibration(bool soft_iron, std::string& why) {
  if (!source_) {
    why = "the device is gone";
    return false;
  }
  const io::CalibrationVerdict v = calibration_verdict();
  if (!v.resolved) {
    why = io::calibration_verdict_text(v);
    return false;
  }
  SentCalibration sent;
  io::MotionCalPacketBytes bytes;
  try {
    sent.calibration = calibration(soft_iron);
    sent.packet = io::motioncal_calibration(sent.calibration);
    bytes = io::encode_motioncal_packet(sent.packet);
  } catch (const std::exception& e) {
    why = e.what();
    return false;
  }
  if (!source_->write(bytes.data(), bytes.size())) {
    why = source_name_ + ": cannot send the packet";
    return false;
  }
  sent.t_s = run_->time_s();
  sent_ = sent;
  return true;
}

io::Json live_run_to_json(const LiveRun& run) {
  using io::Json;
  auto vec = [](const Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); };
  Json live = Json::object();
  live["source"] = run.source_name();
  live["protocol"] = io::line_protocol_choices().name_of(run.protocol());
  live["sensor_axes"] = io::sensor_axes_choices().name_of(run.sensor_axes());
  live["phase"] = live_phase_name(run.phase());
  live["ended"] = run.end_message();
  live["ended_by_device"] = run.ended_by_device();
  live["lines"] = io::line_stats_to_json(run.line_stats());
  live["recorded_samples"] = run.recording().imu.size();
  live["data_span_s"] = run.data_span_s();
  live["start"] = run.start_note();
  live["recording"] = run.record_path();
  live["recorded_rows"] = run.recorded_rows();
  live["settings_file"] = run.record_path().empty() ? "" : LiveRun::sidecar_path(run.record_path());
  if (!run.record_error().empty()) live["record_error"] = run.record_error();
  const io::CalibrationVerdict v = run.calibration_verdict();
  live["calibration_verdict"] = {{"resolved", v.resolved}, {"rank", v.rank}, {"case", case_name(v.observability_case)},
                                 {"worst_3sigma_uT", v.worst_3sigma_uT}, {"bound_uT", v.bound_uT},
                                 {"text", io::calibration_verdict_text(v)}};
  Json j = Json::object();
  j["summary"] = nullptr;
  live["calibration"] = nullptr;
  if (const RecordingRun* r = run.run()) {
    const ReplaySummary s = r->summary();
    j["summary"] = io::replay_summary_to_json(s);
    if (v.resolved) live["calibration"] = io::calibration_to_json(io::calibration_from_summary(s, run.sensor_axes()));
  }
  if (const auto& sent = run.sent_calibration()) {
    live["calibration_sent"] = {{"t_s", sent->t_s},
                                {"hard_iron_sensor_uT", vec(sent->packet.hard_iron_sensor_uT)},
                                {"field_uT", sent->packet.field_uT},
                                {"soft_iron_sensor", Json::array({vec(sent->packet.soft_iron_sensor.row(0).transpose()),
                                                                  vec(sent->packet.soft_iron_sensor.row(1).transpose()),
                                                                  vec(sent->packet.soft_iron_sensor.row(2).transpose())})},
                                {"calibration", io::calibration_to_json(sent->calibration)},
                                {"confirmed", sent->confirmed}};
  } else {
    live["calibration_sent"] = nullptr;
  }
  j["live"] = live;
  return j;
}

}  // namespace magcone::lab
