// Plot history of a run: one ring buffer per series, all sampled at the same instants t_s
// (every record_every-th simulation step, so a fast gyro still keeps ~max_rate_hz points),
// holding the last span_s seconds. Angles in degrees, fields in uT, as the plots show them.
// The consistency means are taken over every step, not only the recorded ones: the NEES
// mean over the steps of the last consistency_window_s, the NIS mean over the magnetometer
// updates in it, with the 95 % band such a mean of independent chi-square(3) samples has
// (chi_square.hpp); a consistent filter's innovations are white, its NEES samples are not
// (the estimation error drifts slowly), so the NEES mean gets no band.
#pragma once

#include <array>
#include <cstddef>
#include <deque>
#include <utility>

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
  kNees,                     // 6-dof NEES of [T; dT] (NaN without a true state: recordings)
  kNeesMean,                 // its mean over the last consistency_window_s
  kNis,                      // 3-dof NIS of the latest magnetometer update
  kNisMean,                  // mean over the updates of the last consistency_window_s
  kNisMeanLo, kNisMeanHi,    // 95 % band of that mean for a consistent filter
  kMagRejected,              // 1: a reading since the last record failed the gate, else 0
  kHardIronChange,           // 1: the gate declared a hard-iron change since the last record
  kCount
};
constexpr int kSeriesCount = static_cast<int>(Series::kCount);

struct HistorySettings {
  double span_s = 120.0;        // how far back the plots can look
  double max_rate_hz = 200.0;   // record at most this often
  double consistency_window_s = 10.0;  // running means of NEES and NIS
};

class History {
 public:
  // gyro_rate_hz: the simulation's step rate.
  History(double gyro_rate_hz, const HistorySettings& settings = HistorySettings{});

  void clear();
  // Called after every simulation step; records every record_every-th one. mag_updated:
  // this step corrected the filter with a magnetometer reading (its NIS is new).
  void on_step(const Snapshot& s, const ObservabilityResult& obs, bool field_aid_enabled, bool mag_updated);

  std::size_t size() const { return t_s_.size(); }
  std::size_t capacity() const { return t_s_.capacity(); }
  int record_every() const { return record_every_; }
  double consistency_window_s() const { return window_s_; }
  std::size_t nis_mean_count() const { return nis_.size(); }  // updates in the NIS mean now
  const RingBuffer<float>& t_s() const { return t_s_; }
  const RingBuffer<float>& series(Series s) const { return series_[static_cast<int>(s)]; }

 private:
  // Mean of the finite values pushed over the last window_s seconds.
  class WindowMean {
   public:
    void push(double t_s, double v, double window_s);
    void clear();
    double mean() const;
    std::size_t size() const { return values_.size(); }

   private:
    std::deque<std::pair<double, double>> values_;  // (t_s, value), oldest first
    double sum_ = 0.0;
    std::size_t dropped_ = 0;  // since the sum was last rebuilt
  };

  int record_every_;
  double window_s_;
  WindowMean nees_, nis_;
  std::size_t step_count_ = 0;
  bool rejected_since_record_ = false, change_since_record_ = false;  // flags between records
  RingBuffer<float> t_s_;
  std::array<RingBuffer<float>, kSeriesCount> series_;
};

}  // namespace magcone::lab
