// Plot history (history.hpp).
#include "magcone/lab/history.hpp"

#include <algorithm>
#include <cmath>

namespace magcone::lab {

History::History(double gyro_rate_hz, const HistorySettings& settings)
    : record_every_(std::max(1, static_cast<int>(std::ceil(gyro_rate_hz / settings.max_rate_hz - 1e-9)))) {
  const auto capacity = static_cast<std::size_t>(std::ceil(settings.span_s * gyro_rate_hz / record_every_)) + 1;
  t_s_ = RingBuffer<float>(capacity);
  for (auto& s : series_) s = RingBuffer<float>(capacity);
}

void History::clear() {
  step_count_ = 0;
  t_s_.clear();
  for (auto& s : series_) s.clear();
}

void History::on_step(const Snapshot& s, const ObservabilityResult& obs, bool field_aid_enabled) {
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
}

}  // namespace magcone::lab
