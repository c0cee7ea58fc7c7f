// Observability of x = [T; dT] over the attitudes visited, seen from the current state x_e.
// A measurement at instant k sees H Phi(k, e) = [R_k, E] with R_k = Pi_k Pi_e^T the gyro's
// rotation from now back to k. Every instant counts with the weight lambda_k =
// exp(-(t_e - t_k) / window_s) (the memory; reset when the hard iron changes, so the
// information counts since it last changed), W = sum lambda_k instants in all, and because
// every R_k is a rotation the normalised Gramian is
//   O^T Lambda O / W = [[E, Sbar^T], [Sbar, E]],   Sbar = (1/W) sum_k lambda_k R_k = U diag(c_i) V^T,
// with eigenvalues 1 + c_i and 1 - c_i (eigenvectors [v_i; +-u_i] / sqrt 2). Sbar is carried
// in the current body axes: at every gyro step with transition A (= exp(-[w x] dt)),
// M <- M A^T, and at every magnetometer instant M <- lambda M + E, W <- lambda W + 1,
// Sbar = M / W: a constant cost per sample, whatever the memory. The singular values of the
// weighted O / sqrt(W) are s = sqrt(1 +- c_i): three are always >= 1 (the sum T + dT is always
// seen); the other three measure how far apart the attitudes visited lie, as a spread
//   spread_i = acos(c_i)   (0: one attitude about v_i; 90 deg: attitudes all round it).
// With magnetometer noise sigma_M, the instants pin the combination [v_i; -u_i] to
//   resolution_i = sigma_M / (sqrt(W) s_i),
// and the direction counts as observable when s_i exceeds the threshold
//   s_th = max( sigma_M / (sqrt(W) resolution_uT),  sqrt(1 - cos(spread_floor)) ),
//   spread_floor = max(min_spread, noise_factor * faked),
//   faked = sigma_w dt sqrt(n) + sqrt(b^2 + walk^2 t) a + (s + sqrt(2) m) Theta + eps,
// i.e. the instants resolve it to resolution_uT and the spread exceeds what the model's
// errors could fake between an instant and now, averaged with the instants' weights: the
// gyro's white noise sigma_w over the n gyro steps in between, its residual bias (b, and the
// walk grown over the elapsed time t) over the age a, its scale-factor s and misalignment m
// errors, which tilt a turn's axis by up to (s + sqrt(2) m) per radian turned, over the turn
// Theta in between, and the magnetometer's model error eps (a fraction of the field: the soft
// iron left unmodelled and the field's variation over the places the device moves through),
// which bends the field as a turn of eps radians would. rank = 3 + the observable weak
// directions. What the filter may learn from is judged on the recent attitudes alone
// (window_s: a carried device's place, and so its field, changes), and there the model's
// errors also do not average out over the instants: a direction is learnt from only where
// eps B / s_i (what its spread can show of the split) is within resolution_uT, or within
// what the filter knows of the split now (estimator.hpp). A slowly precessing spin therefore reads changing_axis once its axis has moved
// further than the floor, however slowly; a hand-held turn about one axis, whose wobble the
// floor covers, stays single-axis.
// With the |T| = B aid every instant also measures t^T T (t = T/|T|, constant along the
// instants since R_k is a rotation), weighted by w = sigma_M / sigma_B relative to the
// magnetometer rows:  O_aid^T O_aid / W = O^T O / W + w^2 [[t t^T, 0], [0, 0]]; its
// singular values are compared with the same s_th.
#pragma once

#include <array>
#include <limits>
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
// bias (with its walk), the scale-factor and misalignment errors and the magnetometer's model
// error could fake between an instant and now (weighted over the instants).
// total_deg = max(min_spread, their sum) = spread_floor_deg.
struct SpreadFloor {
  double noise_deg = 0.0;
  double bias_deg = 0.0;
  double scale_misalignment_deg = 0.0;
  double magnetometer_deg = 0.0;
  double window_span_s = 0.0;  // the instants' weighted mean age a
  double total_deg = 0.0;
};

struct ObservabilityResult {
  bool valid = false;   // at least two instants counted
  int window_samples = 0;  // W, the weighted number of instants (rounded)
  double threshold_sv = 0.0;   // s_th
  double threshold_deg = 0.0;  // the spread that s_th corresponds to: acos(1 - s_th^2)
  double spread_floor_deg = 0.0;  // the model-error floor in it
  double turned_deg = 0.0;        // the instants' weighted mean turn since (Theta)
  SpreadFloor floor;              // what the floor is made of
  // Without the aid.
  int rank = 3;
  ObservabilityCase observability_case = ObservabilityCase::kNoRotation;
  std::array<double, 6> singular_values{};  // of O / sqrt(N), descending
  std::array<double, 3> spread_deg{};       // of the three weak directions, descending
  std::array<double, 3> resolution_uT{};    // of the same directions, ascending
  std::vector<StateVec> unobservable_directions;  // unit [T part; dT part] in current body axes
  // Those whose spread is within what the model's errors fake, or that the model's errors
  // alone (eps B, not the white noise the filter weighs itself) keep from resolution_uT:
  // the filter learns nothing along them (observable_update).
  std::vector<StateVec> unexcited_directions;
  // All three weak directions [v_i; -u_i] / sqrt 2 with their s_i, strongest first: the
  // estimator weighs the split along each against what the model's errors allow.
  std::array<StateVec, 3> weak_directions{};
  std::array<double, 3> weak_sv{};
  double weight = 0.0;          // W
  double s_spread = 0.0;        // the spread floor as a singular value: sqrt(1 - cos(floor))
  double systematic_uT = 0.0;   // eps B
  // The recent attitudes (window_s), what the filter learns from: their weak directions and
  // s, the floor as a singular value and how many beat it (and eps B / resolution_uT).
  std::array<StateVec, 3> recent_weak_directions{};
  std::array<double, 3> recent_weak_sv{};
  double recent_s_spread = 0.0;
  int recent_rank = 3;      // 3 + those the filter may learn along
  int recent_turned = 0;    // those whose spread beats what the model's errors fake (the body turns)
  // With the |T| = B aid.
  int rank_aided = 3;  // the motion's case stays as above; the aid only adds rank
  std::array<double, 6> singular_values_aided{};
  std::vector<StateVec> unobservable_directions_aided;
  std::vector<StateVec> unexcited_directions_aided;
};

// What evaluate(t, field, verdict) leaves out of its result, to be filled in by
// ObservabilityMonitor::complete() when it is read: the verdict's threshold (threshold_sv,
// threshold_deg, s_spread) and decomposition (rank, observability_case, singular_values,
// spread_deg, resolution_uT, weak_directions, weak_sv, unobservable_directions, and without
// the aid the *_aided copies of them and of unexcited_directions), from Sbar, W and the floor
// as they were at the evaluation.
struct PendingVerdict {
  bool pending = false;
  bool aided_is_verdict = false;  // no aid: the *_aided fields copy the unaided ones
  Mat3 Sbar = Mat3::Zero();
  double weight = 0.0, floor_deg = 0.0, mag_noise_uT = 0.0, resolution_uT = 0.0;
};

class ObservabilityMonitor {
 public:
  // gyro_dt_s: gyro step (for the noise term); mag_rate_hz: the measurement rate (unused by
  // the weights, kept for the caller's checks: finite and positive); mag_noise_uT: sigma_M;
  // gyro: the error model behind the spread floor; aid_weight = sigma_M / sigma_B (0
  // without an aid); mag_model_error: eps, the magnetometer's model error as a fraction of
  // the field. std::invalid_argument for a non-finite or non-positive rate.
  ObservabilityMonitor(const ObservabilitySettings& settings, double gyro_dt_s, double mag_rate_hz,
                       double mag_noise_uT, const GyroErrorModel& gyro, double aid_weight,
                       double mag_model_error = 0.0);

  // Forgets every instant (a new start).
  void reset();
  // The hard iron changed: the verdict forgets the attitudes before (what the recent ones
  // say of the motion stays).
  void forget_before_change() { total_ = Accumulation{}; }
  // Live change of the noise levels, the gyro error model, the aid's weight and eps (the
  // instants kept).
  // field_uT: B, which turns eps into the systematic error eps B.
  void set_noise(double mag_noise_uT, const GyroErrorModel& gyro, double aid_weight, double mag_model_error = 0.0,
                 double field_uT = 0.0);
  // One gyro step. The exact rotation is used whatever the filter's propagation form, so
  // that the first-order form's growth of |T| does not pose as rotation.
  void push_gyro(const Vec3& gyro_body_rad_s, double dt_s);
  // The same with that exact rotation given: At = rotation_from_rotvec(gyro_body_rad_s *
  // dt_s), the transpose of the exact transition (the estimator has it already).
  void push_gyro(const Vec3& gyro_body_rad_s, double dt_s, const Mat3& At);
  // A magnetometer instant: the current attitude joins, the older ones fade by exp(-dt / window_s).
  void push_measurement();
  // True when eval_interval_s has passed since the last evaluate().
  bool due(double t_s) const { return t_s + 1e-9 >= next_eval_s_; }
  ObservabilityResult evaluate(double t_s, const Vec3& field_body_estimate_uT);
  // The same without the verdict's decomposition (PendingVerdict), which nothing in a step
  // needs: complete(result, verdict) fills it in, bit for bit as evaluate() would have, when
  // the result is read. A result whose verdict is pending has every other field set.
  ObservabilityResult evaluate(double t_s, const Vec3& field_body_estimate_uT, PendingVerdict& verdict);
  static void complete(ObservabilityResult& result, PendingVerdict& verdict);

  // The floor for the instants as they are now (their weighted age, turn and the elapsed time).
  double spread_floor_deg() const { return spread_floor().total_deg; }
  SpreadFloor spread_floor() const;
  // s_th for w weighted instants, with the floor as it is now.
  double threshold_sv(double w) const;
  double weight() const { return total_.weight; }
  const ObservabilitySettings& settings() const { return settings_; }

 private:
  ObservabilitySettings settings_;
  double gyro_dt_s_;
  double mag_noise_uT_;
  double aid_weight_;
  double mag_model_error_;
  double systematic_uT_ = 0.0;  // eps B
  GyroErrorModel gyro_;
  // Sbar's numerator in current body axes, the weight, and the weighted means over the
  // instants of what happened since each: gyro steps, time, angle turned. recent_ fades with
  // window_s (what the filter learns from), total_ with memory_s (the verdict).
  struct Accumulation {
    Mat3 M = Mat3::Zero();
    double weight = 0.0;
    double mean_steps = 0.0, mean_age_s = 0.0, mean_turn_rad = 0.0;
    void turn(const Mat3& At, double dt_s, double angle_rad);
    void join(double fade);
  };
  SpreadFloor floor_of(const Accumulation& a) const;
  Accumulation recent_, total_;
  double t_s_ = 0.0, t_last_instant_s_ = 0.0;  // elapsed gyro time, and at the last instant
  // exp(-since / window_s) and exp(-since / memory_s) of the last instant, and what they
  // were computed from.
  double fade_since_s_ = std::numeric_limits<double>::quiet_NaN(), fade_window_s_ = 0.0, fade_recent_ = 0.0;
  double fade_memory_s_ = 0.0, fade_total_ = 1.0;
  double next_eval_s_ = 0.0;
};

}  // namespace magcone
