// Plot history (history.hpp).
#include "magcone/lab/history.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "magcone/lab/chi_square.hpp"

namespace magcone::lab {

History::History(double gyro_rate_hz, const HistorySettings& settings)
    : record_every_(std::max(1, static_cast<int>(std::ceil(gyro_rate_hz / settings.max_rate_hz - 1e-9)))),
      window_s_(settings.consistency_window_s) {
  const auto capacity = static_cast<std::size_t>(std::ceil(settings.span_s * gyro_rate_hz / record_every_)) + 1;
  t_s_ = RingBuffer<float>(capacity);
  for (auto& s : series_) s = RingBuffer<float>(capacity);
}

void History::clear() {
  step_count_ = 0;
  rejected_since_record_ = change_since_record_ = false;
  t_s_.clear();
  for (auto& s : series_) s.clear();
  nees_.clear();
  nis_.clear();
}

void History::WindowMean::push(double t_s, double v, double window_s) {
  if (std::isfinite(v)) {
    values_.emplace_back(t_s, v);
    sum_ += v;
  }
  while (!values_.empty() && values_.front().first < t_s - window_s - 1e-9) {
    sum_ -= values_.front().second;
    values_.pop_front();
    ++dropped_;
  }
  // Rebuilt once per window's worth of removals (amortised O(1)): a huge value that left
  // the window takes its rounding with it.
  if (dropped_ >= std::max<std::size_t>(values_.size(), 1)) {
    sum_ = 0.0;
    for (const auto& tv : values_) sum_ += tv.second;
    dropped_ = 0;
  }
}

void History::WindowMean::clear() {
  values_.clear();
  sum_ = 0.0;
  dropped_ = 0;
}

double History::WindowMean::mean() const {
  return values_.empty() ? std::numeric_limits<double>::quiet_NaN() : sum_ / static_cast<double>(values_.size());
}

void History::on_step(const Snapshot& s, const ObservabilityResult& obs, bool field_aid_enabled, bool mag_updated) {
  nees_.push(s.t_s, s.nees, window_s_);
  if (mag_updated) nis_.push(s.t_s, s.nis, window_s_);
  rejected_since_record_ = rejected_since_record_ || (mag_updated && s.mag_rejected);
  change_since_record_ = change_since_record_ || (mag_updated && s.hard_iron_changed);
  if (step_count_++ % static_cast<std::size_t>(record_every_) != 0) return;
  auto put = [&](Series k, double v) { series_[static_cast<int>(k)].push(static_cast<float>(v)); };
  t_s_.push(static_cast<float>(s.t_s));
  put(Series::kHeadingErrFilterDeg, deg(s.errors.heading_rad));
  put(Series::kHeadingErrRawDeg, deg(s.errors.heading_raw_rad));
  put(Series::kHeadingErrFusedDeg, deg(s.heading_fused_err_rad));
  put(Series::kHeadingSigmaDeg, deg(s.heading_sigma_rad));
  put(Series::kPitchErrDeg, deg(s.errors.pitch_rad));
  put(Series::kRollErrDeg, deg(s.errors.roll_rad));
  for (int i = 0; i < 3; ++i) {
    put(static_cast<Series>(static_cast<int>(Series::kHardIronEstXuT) + i), s.hard_iron_body_est_uT[i]);
    put(static_cast<Series>(static_cast<int>(Series::kHardIronTrueXuT) + i), s.hard_iron_body_true_uT[i]);
    put(static_cast<Series>(static_cast<int>(Series::kHardIron3SigmaXuT) + i), s.hard_iron_3sigma_uT[i]);
    put(static_cast<Series>(static_cast<int>(Series::kInnovationXuT) + i), s.innovation_uT[i]);
  }
  put(Series::kPTraceuT2, s.P_trace_uT2);
  put(Series::kRank, obs.rank);
  put(Series::kRankAided, field_aid_enabled ? obs.rank_aided : obs.rank);
  put(Series::kNees, s.nees);
  put(Series::kNeesMean, nees_.mean());
  put(Series::kNis, s.nis);
  put(Series::kNisMean, nis_.mean());
  const Band95 band = chi_square_mean_band95(3.0, nis_.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  put(Series::kNisMeanLo, nis_.size() ? band.lo : nan);
  put(Series::kNisMeanHi, nis_.size() ? band.hi : nan);
  put(Series::kMagRejected, rejected_since_record_ ? 1.0 : 0.0);
  put(Series::kHardIronChange, change_since_record_ ? 1.0 : 0.0);
  rejected_since_record_ = change_since_record_ = false;
}

}  // namespace magcone::lab
