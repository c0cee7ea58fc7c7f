// Plot history of a run: one ring buffer per series, all sampled at the same instants t_s
// (every record_every-th simulation step, so a fast gyro still keeps ~max_rate_hz points),
// holding the last span_s seconds. Angles in degrees, fields in uT, as the plots show them.
#pragma once

#include <array>
#include <cstddef>

#include "magcone/lab/ring_buffer.hpp"
#include "magcone/observability.hpp"
#include "magcone/simulation.hpp"

namespace magcone::lab {

enum class Series : int {
  kHeadingErrFilterDeg,  // filter heading minus truth (swing-twist, wrapped)
  kHeadingErrRawDeg,     // uncompensated magnetometer heading minus truth
  kHeadingErrFusedDeg,   // fused heading minus truth
  kHeadingSigmaDeg,      // the filter heading's own 1-sigma
  kPitchErrDeg,
  kRollErrDeg,
  kHardIronEstXuT, kHardIronEstYuT, kHardIronEstZuT,
  kHardIronTrueXuT, kHardIronTrueYuT, kHardIronTrueZuT,
  kHardIron3SigmaXuT, kHardIron3SigmaYuT, kHardIron3SigmaZuT,
  kPTraceuT2,
  kInnovationXuT, kInnovationYuT, kInnovationZuT,
  kRank, kRankAided,
  kCount
};
constexpr int kSeriesCount = static_cast<int>(Series::kCount);

struct HistorySettings {
  double span_s = 120.0;        // how far back the plots can look
  double max_rate_hz = 200.0;   // record at most this often
};

class History {
 public:
  // gyro_rate_hz: the simulation's step rate.
  History(double gyro_rate_hz, const HistorySettings& settings = HistorySettings{});

  void clear();
  // Called after every simulation step; records every record_every-th one.
  void on_step(const Snapshot& s, const ObservabilityResult& obs, bool field_aid_enabled);

  std::size_t size() const { return t_s_.size(); }
  std::size_t capacity() const { return t_s_.capacity(); }
  int record_every() const { return record_every_; }
  const RingBuffer<float>& t_s() const { return t_s_; }
  const RingBuffer<float>& series(Series s) const { return series_[static_cast<int>(s)]; }

 private:
  int record_every_;
  std::size_t step_count_ = 0;
  RingBuffer<float> t_s_;
  std::array<RingBuffer<float>, kSeriesCount> series_;
};

}  // namespace magcone::lab
