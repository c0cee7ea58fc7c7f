// Tuning in the lab: the tune-q Monte Carlo (QTuneRun) and the tune-r static record
// (RTuneAccumulator over a Simulation of the scenario at rest), each run in slices of a
// fixed number of steps per frame, so the UI never waits on them. Slices are the one code
// path natively and in the browser (no threads). The inputs are taken from a scenario as
// magcone-cli tune-q / tune-r take them, so the lab's q and R equal the CLI's:
//   q: tuning settings, gyro, the resolved Earth field (WMM2025 when the scenario says so),
//      the filter's propagation form;
//   R: the scenario with its motion replaced by one static segment, every magnetometer
//      sample of the whole duration.
// The histograms are of what each rule reads: the one-step prediction errors' components
// (q is their mean square) and the readings' deviations from their per-axis mean (r is the
// largest / 3), from a strided sample of at most max_recorded values, kept in bounded memory.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "magcone/settings.hpp"
#include "magcone/simulation.hpp"
#include "magcone/tuning.hpp"

namespace magcone::lab {

enum class TuneKind { kQ, kR };
enum class TuneState { kIdle, kRunning, kDone, kCancelled, kFailed };

struct TunerSettings {
  std::size_t q_steps_per_slice = 4000;  // gyro steps of the Monte Carlo per frame
  std::size_t r_steps_per_slice = 600;   // simulation samples of the static record per frame
  std::size_t max_recorded = 30000;      // values kept for a histogram
  int bins = 61;
};

// Bins over [lo, hi]; density = count / (samples * bin width), comparable with a pdf.
// Values outside are counted in `outside`.
struct Histogram {
  double lo = 0.0, hi = 0.0;
  std::vector<double> density;
  std::size_t samples = 0, outside = 0;
  double peak() const;
};
Histogram make_histogram(const std::vector<double>& values, double lo, double hi, int bins);

class Tuner {
 public:
  explicit Tuner(const TunerSettings& settings = TunerSettings{}) : settings_(settings) {}

  // Starts (or restarts) a run over the scenario; on bad input the state is kFailed and
  // error() says why.
  void start(TuneKind kind, const Scenario& scenario);
  void cancel(TuneKind kind);
  // One frame's work: at most the per-slice budget of each running job. Returns the steps
  // taken (both jobs).
  std::size_t slice();

  TuneState state(TuneKind kind) const { return job(kind).state; }
  bool running(TuneKind kind) const { return state(kind) == TuneState::kRunning; }
  std::size_t steps_done(TuneKind kind) const;
  std::size_t steps_total(TuneKind kind) const;
  double progress(TuneKind kind) const;
  const std::string& error(TuneKind kind) const { return job(kind).error; }
  const std::string& scenario_name(TuneKind kind) const { return job(kind).scenario_name; }
  // The result so far (q: over the finished trajectories; R: over the samples so far); none
  // before there is one.
  std::optional<QTuneResult> q_result() const;
  std::optional<RTuneResult> r_result() const;
  const Histogram& histogram(TuneKind kind) const { return job(kind).histogram; }
  const TunerSettings& settings() const { return settings_; }

 private:
  struct Job {
    TuneState state = TuneState::kIdle;
    std::string error, scenario_name;
    Histogram histogram;
  };
  const Job& job(TuneKind k) const { return k == TuneKind::kQ ? q_ : r_; }
  Job& job(TuneKind k) { return k == TuneKind::kQ ? q_ : r_; }
  void update_q_histogram();
  void update_r_histogram();

  TunerSettings settings_;
  Job q_, r_;
  std::unique_ptr<QTuneRun> q_run_;
  std::unique_ptr<Simulation> r_sim_;
  RTuneAccumulator r_acc_;
  std::size_t r_total_ = 0, r_stride_ = 1;
  std::vector<Vec3> r_recorded_;
};

}  // namespace magcone::lab
