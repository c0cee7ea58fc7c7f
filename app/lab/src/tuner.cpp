// Tuning in slices (tuner.hpp): the same core calls as magcone-cli tune-q and tune-r.
#include "magcone/lab/tuner.hpp"

#include <algorithm>
#include <cmath>
#include <exception>

namespace magcone::lab {

double Histogram::peak() const {
  double p = 0.0;
  for (double d : density) p = std::max(p, d);
  return p;
}

Histogram make_histogram(const std::vector<double>& values, double lo, double hi, int bins) {
  Histogram h;
  h.lo = lo;
  h.hi = hi;
  h.density.assign(static_cast<std::size_t>(std::max(bins, 1)), 0.0);
  h.samples = values.size();
  if (!(hi > lo) || values.empty()) return h;
  const double width = (hi - lo) / h.density.size();
  for (double v : values) {
    const double k = std::floor((v - lo) / width);
    if (!(k >= 0.0 && k < static_cast<double>(h.density.size()))) {
      ++h.outside;
      continue;
    }
    h.density[static_cast<std::size_t>(k)] += 1.0;
  }
  for (double& d : h.density) d /= static_cast<double>(values.size()) * width;
  return h;
}

void Tuner::start(TuneKind kind, const Scenario& scenario) {
  Job& j = job(kind);
  j = Job{};
  j.scenario_name = scenario.name;
  try {
    if (kind == TuneKind::kQ) {
      q_run_.reset();
      // The field the run would use, as tune-q resolves it.
      const EarthFieldSettings field = resolve_earth_field(scenario.earth_field);
      q_run_ = std::make_unique<QTuneRun>(scenario.tuning, scenario.gyro, field, scenario.filter.propagation,
                                          settings_.max_recorded);
    } else {
      r_sim_.reset();
      // tune-r's simulated record: the scenario with its motion replaced by rest.
      Scenario rest = scenario;
      MotionSegment segment;
      segment.type = SegmentType::kStatic;
      rest.motion.segments = {segment};
      r_sim_ = std::make_unique<Simulation>(rest);
      r_acc_ = RTuneAccumulator{};
      r_total_ = r_sim_->total_samples();
      r_stride_ = std::max<std::size_t>(1, (r_total_ + settings_.max_recorded - 1) / settings_.max_recorded);
      r_recorded_.clear();
    }
    j.state = TuneState::kRunning;
  } catch (const std::exception& e) {
    j.state = TuneState::kFailed;
    j.error = e.what();
  }
}

void Tuner::cancel(TuneKind kind) {
  Job& j = job(kind);
  if (j.state == TuneState::kRunning) j.state = TuneState::kCancelled;
}

std::size_t Tuner::slice() {
  std::size_t taken = 0;
  if (q_.state == TuneState::kRunning) {
    const std::size_t n = q_run_->step(settings_.q_steps_per_slice);
    taken += n;
    if (q_run_->done()) q_.state = TuneState::kDone;
    if (n > 0) update_q_histogram();
  }
  if (r_.state == TuneState::kRunning) {
    std::size_t n = 0;
    try {
      while (n < settings_.r_steps_per_slice && r_sim_->step()) {
        ++n;
        const Snapshot& snap = r_sim_->snapshot();
        if (!snap.sensors.has_mag) continue;
        if (r_acc_.samples() % r_stride_ == 0) r_recorded_.push_back(snap.sensors.mag_body_uT);
        r_acc_.add(snap.sensors.mag_body_uT);
      }
      if (r_sim_->done()) {
        r_.state = r_acc_.samples() >= 2 ? TuneState::kDone : TuneState::kFailed;
        if (r_.state == TuneState::kFailed)
          r_.error = "the static record has fewer than 2 magnetometer samples (a longer duration_s?)";
      }
    } catch (const std::exception& e) {
      r_.state = TuneState::kFailed;
      r_.error = e.what();
    }
    taken += n;
    if (n > 0) update_r_histogram();
  }
  return taken;
}

std::size_t Tuner::steps_done(TuneKind kind) const {
  if (kind == TuneKind::kQ) return q_run_ ? q_run_->steps_done() : 0;
  return r_sim_ ? r_sim_->samples() : 0;
}

std::size_t Tuner::steps_total(TuneKind kind) const {
  if (kind == TuneKind::kQ) return q_run_ ? q_run_->steps_total() : 0;
  return r_sim_ ? r_total_ : 0;
}

double Tuner::progress(TuneKind kind) const {
  const std::size_t total = steps_total(kind);
  return total > 0 ? static_cast<double>(steps_done(kind)) / static_cast<double>(total) : 0.0;
}

std::optional<QTuneResult> Tuner::q_result() const {
  if (!q_run_ || q_run_->trajectories_done() < 1 || q_.state == TuneState::kFailed) return std::nullopt;
  return q_run_->result();
}

std::optional<RTuneResult> Tuner::r_result() const {
  if (!r_sim_ || r_acc_.samples() < 2 || r_.state == TuneState::kFailed) return std::nullopt;
  return r_acc_.result();
}

void Tuner::update_q_histogram() {
  const std::vector<Vec3>& e = q_run_->recorded_errors();
  if (e.empty()) return;
  std::vector<double> values;
  values.reserve(3 * e.size());
  double sum_sq = 0.0;
  for (const Vec3& v : e)
    for (int k = 0; k < 3; ++k) {
      values.push_back(v[k]);
      sum_sq += v[k] * v[k];
    }
  // +-4.5 sigma of the errors so far: the Gaussian of q fits inside with its tails.
  const double half = 4.5 * std::sqrt(sum_sq / values.size());
  q_.histogram = make_histogram(values, -half, half, settings_.bins);
}

void Tuner::update_r_histogram() {
  if (r_acc_.samples() < 2 || r_recorded_.empty()) return;
  const RTuneResult r = r_acc_.result();
  std::vector<double> values;
  values.reserve(3 * r_recorded_.size());
  for (const Vec3& m : r_recorded_)
    for (int k = 0; k < 3; ++k) values.push_back(m[k] - r.mean_uT[k]);
  // A little beyond the largest deviation, so the +-3 sigma lines (at +-3 r) stay inside.
  const double half = std::max(1.2 * 3.0 * r.r_uT, 1e-9);
  r_.histogram = make_histogram(values, -half, half, settings_.bins);
}

}  // namespace magcone::lab
