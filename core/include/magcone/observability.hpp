// Observability of x = [T; dT] over a sliding window of the last N magnetometer instants k,
// seen from the current state x_e:  O = [H Phi(k, e)]_k,  H Phi(k, e) = [R_k, E],
// R_k = Pi_k Pi_e^T, where Pi_k is the product of the exact gyro rotations up to instant k.
// Because every R_k is a rotation, the Gramian is
//   O^T O / N = [[E, Sbar^T], [Sbar, E]],   Sbar = (1/N) sum_k R_k = U diag(c_i) V^T,
// with eigenvalues 1 + c_i and 1 - c_i (eigenvectors [v_i; +-u_i] / sqrt 2). So the
// singular values of O / sqrt(N) are s = sqrt(1 +- c_i): three are always >= 1 (the sum
// T + dT is always seen); the other three measure how far the body turned, as a spread
//   spread_i = acos(c_i)   (0: no turning perpendicular to v_i; 90 deg: a full turn).
// With magnetometer noise sigma_M, one window pins the combination [v_i; -u_i] to
//   resolution_i = sigma_M / (sqrt(N) s_i),
// and the direction counts as observable when s_i exceeds the threshold
//   s_th = max( sigma_M / (sqrt(N) resolution_uT),  sqrt(1 - cos(spread_floor)) ),
//   spread_floor = max(min_spread, noise_factor * faked),
//   faked = sigma_w dt sqrt(M) + sqrt(b^2 + walk^2 t) W + (s + sqrt(2) m) Theta_W,
// i.e. the window resolves it to resolution_uT and the turn exceeds what the filter's gyro
// error model (GyroErrorModel) could fake over the window: white noise sigma_w per sample
// over its M gyro steps, the residual bias (b, and the walk grown over the elapsed time
// t) over its span W, and scale-factor s and misalignment m errors, which tilt the axis of
// a turn by up to (s + sqrt(2) m) per radian turned, over the window's total turn Theta_W.
// rank = 3 + the number of observable weak directions.
// With the |T| = B aid every instant also measures t^T T (t = T/|T|, constant along the
// window since R_k is a rotation), weighted by w = sigma_M / sigma_B relative to the
// magnetometer rows:  O_aid^T O_aid / N = O^T O / N + w^2 [[t t^T, 0], [0, 0]]; its
// singular values are compared with the same s_th.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "magcone/conventions.hpp"
#include "magcone/mag_filter.hpp"
#include "magcone/settings.hpp"

namespace magcone {

enum class ObservabilityCase { kNoRotation, kSingleAxis, kChangingAxis };

const char* case_name(ObservabilityCase c);         // "no_rotation", "single_axis", "changing_axis"
const char* case_description(ObservabilityCase c);  // a sentence for people
ObservabilityCase case_from_rank(int rank);

// The spread floor's terms, each times noise_factor (deg): what white noise, the residual
// bias (with its walk) and the scale-factor and misalignment errors could fake over the
// window. total_deg = max(min_spread, their sum) = spread_floor_deg.
struct SpreadFloor {
  double noise_deg = 0.0;
  double bias_deg = 0.0;
  double scale_misalignment_deg = 0.0;
  double window_span_s = 0.0;  // W, the window's time span
  double total_deg = 0.0;
};

struct ObservabilityResult {
  bool valid = false;   // at least two instants in the window
  int window_samples = 0;
  double threshold_sv = 0.0;   // s_th
  double threshold_deg = 0.0;  // the spread that s_th corresponds to: acos(1 - s_th^2)
  double spread_floor_deg = 0.0;  // the gyro-error floor in it
  double turned_deg = 0.0;        // total turn over the window (Theta_W)
  SpreadFloor floor;              // what the floor is made of
  // Without the aid.
  int rank = 3;
  ObservabilityCase observability_case = ObservabilityCase::kNoRotation;
  std::array<double, 6> singular_values{};  // of O / sqrt(N), descending
  std::array<double, 3> spread_deg{};       // of the three weak directions, descending
  std::array<double, 3> resolution_uT{};    // of the same directions, ascending
  std::vector<StateVec> unobservable_directions;  // unit [T part; dT part] in current body axes
  // Those whose turn is within what the gyro's errors fake (the spread floor alone, not the
  // window's resolution): the filter learns nothing along them (observable_update).
  std::vector<StateVec> unexcited_directions;
  // With the |T| = B aid.
  int rank_aided = 3;  // the motion's case stays as above; the aid only adds rank
  std::array<double, 6> singular_values_aided{};
  std::vector<StateVec> unobservable_directions_aided;
  std::vector<StateVec> unexcited_directions_aided;
};

// The most instants a window holds (72 MB of rotations); more is refused.
constexpr int kMaxObservabilityWindowInstants = 1000000;

class ObservabilityMonitor {
 public:
  // gyro_dt_s: gyro step; mag_rate_hz: measurement rate (sets N = window_s * mag_rate_hz;
  // std::invalid_argument when N exceeds kMaxObservabilityWindowInstants);
  // mag_noise_uT: sigma_M; gyro: the error model behind the spread floor;
  // aid_weight = sigma_M / sigma_B (0 without an aid).
  ObservabilityMonitor(const ObservabilitySettings& settings, double gyro_dt_s, double mag_rate_hz,
                       double mag_noise_uT, const GyroErrorModel& gyro, double aid_weight);

  void reset();
  // Live change of the noise levels, the gyro error model and the aid's weight (window kept).
  void set_noise(double mag_noise_uT, const GyroErrorModel& gyro, double aid_weight);
  // One gyro step. The exact rotation is used whatever the filter's propagation form, so
  // that the first-order form's growth of |T| does not pose as rotation.
  void push_gyro(const Vec3& gyro_body_rad_s, double dt_s);
  // A magnetometer instant: the current attitude joins the window.
  void push_measurement();
  // True when eval_interval_s has passed since the last evaluate().
  bool due(double t_s) const { return t_s + 1e-9 >= next_eval_s_; }
  ObservabilityResult evaluate(double t_s, const Vec3& field_body_estimate_uT);

  // The floor for the window as it is now (its span, turn and the elapsed time).
  double spread_floor_deg() const { return spread_floor().total_deg; }
  SpreadFloor spread_floor() const;
  // s_th for a window holding n instants, with the floor as it is now.
  double threshold_sv(int n) const;
  int capacity() const { return capacity_; }

 private:
  ObservabilitySettings settings_;
  double gyro_dt_s_;
  double mag_noise_uT_;
  double aid_weight_;
  GyroErrorModel gyro_;
  int capacity_;
  struct Instant {
    Mat3 Pi;            // attitude change from the start, at the instant
    double t_s;         // elapsed gyro time
    double turned_rad;  // total angle turned since the start
  };
  std::vector<Instant> ring_;
  int head_ = 0;
  int count_ = 0;
  Mat3 sum_ = Mat3::Zero();
  Mat3 Pi_ = Mat3::Identity();
  double t_s_ = 0.0, turned_rad_ = 0.0;
  double next_eval_s_ = 0.0;
};

}  // namespace magcone
