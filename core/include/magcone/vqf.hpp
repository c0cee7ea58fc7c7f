// VQF, the orientation filter of Laidig and Seel, "VQF: Highly Accurate IMU Orientation
// Estimation with Bias Estimation and Magnetic Disturbance Rejection", Information Fusion 91
// (2023) 187-204: a port of the full online filter of github.com/dlaidig/vqf (vqf.cpp, release
// 2.0.1), with its default parameters, as a replay baseline. Ported from:
//
//   Copyright (c) 2021 Daniel Laidig <laidig@control.tu-berlin.de>
//   SPDX-License-Identifier: MIT
//
//   Permission is hereby granted, free of charge, to any person obtaining a copy of this
//   software and associated documentation files (the "Software"), to deal in the Software
//   without restriction, including without limitation the rights to use, copy, modify, merge,
//   publish, distribute, sublicense, and/or sell copies of the Software, and to permit persons
//   to whom the Software is furnished to do so, subject to the following conditions:
//
//   The above copyright notice and this permission notice shall be included in all copies or
//   substantial portions of the Software.
//
//   THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR IMPLIED,
//   INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY, FITNESS FOR A PARTICULAR
//   PURPOSE AND NONINFRINGEMENT. IN NO EVENT SHALL THE AUTHORS OR COPYRIGHT HOLDERS BE LIABLE
//   FOR ANY CLAIM, DAMAGES OR OTHER LIABILITY, WHETHER IN AN ACTION OF CONTRACT, TORT OR
//   OTHERWISE, ARISING FROM, OUT OF OR IN CONNECTION WITH THE SOFTWARE OR THE USE OR OTHER
//   DEALINGS IN THE SOFTWARE.
//
// VQF works in its own frames: body "flu" = the core's FRD body turned half a turn about x
// (v_flu = (x, -y, -z), z up when level), "inertial" = the almost-inertial frame I_i the gyro
// integrates into, "earth6" = E_i (z up, heading free), "enu" = E (z up, y magnetic north).
// With fixed sample intervals dt_gyro_s, dt_accel_s, dt_mag_s:
//   strapdown:    q_inertial_flu <- q_inertial_flu * exp((w_flu - b_flu) dt_gyro_s / 2)
//   inclination:  a_inertial = LP(q_inertial_flu a_flu), LP = 2nd-order Butterworth with
//                 f_c = sqrt(2) / (2 pi tau_acc_s); a = unit(q_earth6_inertial a_inertial);
//                 q_earth6_inertial <- (the rotation taking a onto e_z) * q_earth6_inertial
//   heading:      m = q_earth6_flu m_flu (q_earth6_flu = q_earth6_inertial q_inertial_flu);
//                 delta <- delta + k_mag wrap(atan2(m_x, m_y) - delta),
//                 k_mag = 1 - exp(-dt_mag_s / tau_mag_s); q_enu_flu = Rz(delta) q_earth6_flu,
//                 so the field's horizontal part points along +y (magnetic north)
//   disturbance:  |m| and dip(m) (low-passed over mag_current_tau_s) against a reference that
//                 follows them over mag_ref_tau_s; outside mag_norm_th or mag_dip_th the field
//                 is disturbed: k_mag = 0 for up to mag_max_rejection_time_s, then
//                 k_mag / mag_rejection_factor; a new field is accepted after mag_new_time_s
//                 (mag_new_first_time_s for the first) within the thresholds while turning
//                 faster than mag_new_min_gyro_deg_s
//   rest:         |w - LP(w)| < rest_th_gyro and |a - LP(a)| < rest_th_accel (LP over
//                 rest_filter_tau_s) and |LP(w)| per axis under bias_clip, for rest_min_t_s
//   bias:         Kalman update of b_flu with covariance P: at rest y = LP(w), H = E; in
//                 motion the inclination correction's rate in earth6's horizontal axes,
//                 H = LP(rows x, y of R(q_earth6_flu)), plus a weak zero measurement along
//                 the vertical row (the magnetometer is deliberately not used); P grows by
//                 (0.1 deg/s)^2 per bias_forgetting_time_s; b and the innovation clipped to
//                 bias_clip_deg_s
//   core axes:    C_nav_body = Rz(D) R_ned_enu R(q_enu_flu) R_flu_frd, D = declination.
#pragma once

#include <Eigen/Geometry>

#include "magcone/butterworth.hpp"
#include "magcone/conventions.hpp"
#include "magcone/settings.hpp"

namespace magcone {

// VQF's parameters (VQFParams), its defaults. They do not depend on the sample rate.
struct VqfSettings {
  double tau_acc_s = 3.0;                       // accelerometer low-pass time constant
  double tau_mag_s = 9.0;                       // heading correction time constant
  bool motion_bias_estimation = true;           // gyro bias from the inclination correction
  bool rest_bias_estimation = true;             // rest detection, gyro bias at rest
  bool mag_disturbance_rejection = true;        // magnetic disturbance detection and rejection
  double bias_sigma_init_deg_s = 0.5;           // initial bias uncertainty
  double bias_forgetting_time_s = 100.0;        // P grows from 0 to (0.1 deg/s)^2 over this
  double bias_clip_deg_s = 2.0;                 // largest bias expected
  double bias_sigma_motion_deg_s = 0.1;         // converged bias uncertainty in motion
  double bias_vertical_forgetting_factor = 1e-4;  // weight of the zero measurement vertically
  double bias_sigma_rest_deg_s = 0.03;          // converged bias uncertainty at rest
  double rest_min_t_s = 1.5;                    // rest after this long within the thresholds
  double rest_filter_tau_s = 0.5;               // low-pass the rest detection compares with
  double rest_th_gyro_deg_s = 2.0;              // gyro deviation threshold for rest
  double rest_th_accel_m_s2 = 0.5;              // accelerometer deviation threshold for rest
  double mag_current_tau_s = 0.05;              // low-pass of the current norm and dip
  double mag_ref_tau_s = 20.0;                  // the reference norm and dip follow this slowly
  double mag_norm_th = 0.1;                     // disturbed when |m| is off the reference by this share
  double mag_dip_th_deg = 10.0;                 // disturbed when the dip is off by this
  double mag_new_time_s = 20.0;                 // a new field is accepted after this long
  double mag_new_first_time_s = 5.0;            // the first field after this long
  double mag_new_min_gyro_deg_s = 20.0;         // only time turning at least this fast counts
  double mag_min_undisturbed_time_s = 0.5;      // undisturbed again after this long within
  double mag_max_rejection_time_s = 60.0;       // longest full rejection
  double mag_rejection_factor = 2.0;            // then the heading gain is divided by this
};

template <class V>
void describe(V& v, VqfSettings& s) {
  v.field("tau_acc_s", s.tau_acc_s, Meta{"s", 1e-3, 1e4, "accelerometer low-pass (2nd-order Butterworth, f_c = sqrt(2)/(2 pi tau)): small trusts the accelerometer"});
  v.field("tau_mag_s", s.tau_mag_s, Meta{"s", -1.0, 1e4, "heading correction time constant: small trusts the magnetometer (0: every reading sets the heading; negative: no heading correction)"});
  v.field("motion_bias_estimation", s.motion_bias_estimation, Meta{"", 0, 0, "estimate the gyro bias in motion from the inclination correction"});
  v.field("rest_bias_estimation", s.rest_bias_estimation, Meta{"", 0, 0, "detect rest and estimate the gyro bias there"});
  v.field("mag_disturbance_rejection", s.mag_disturbance_rejection, Meta{"", 0, 0, "detect magnetic disturbances (norm and dip) and pause or slow the heading correction"});
  v.field("bias_sigma_init_deg_s", s.bias_sigma_init_deg_s, Meta{"deg/s", 1e-6, 100.0, "initial gyro-bias uncertainty (1-sigma)"});
  v.field("bias_forgetting_time_s", s.bias_forgetting_time_s, Meta{"s", 1e-3, 1e9, "the bias variance grows from 0 to (0.1 deg/s)^2 in this time (process noise)"});
  v.field("bias_clip_deg_s", s.bias_clip_deg_s, Meta{"deg/s", 1e-6, 100.0, "largest bias expected: clips the estimate and the innovation; a steady rate above it is no rest"});
  v.field("bias_sigma_motion_deg_s", s.bias_sigma_motion_deg_s, Meta{"deg/s", 1e-6, 100.0, "converged bias uncertainty in motion (trust in the motion update)"});
  v.field("bias_vertical_forgetting_factor", s.bias_vertical_forgetting_factor, Meta{"", 0.0, 1.0, "relative weight of a zero measurement of the vertical bias in motion (unobservable without the magnetometer)"});
  v.field("bias_sigma_rest_deg_s", s.bias_sigma_rest_deg_s, Meta{"deg/s", 1e-6, 100.0, "converged bias uncertainty at rest (trust in the rest update)"});
  v.field("rest_min_t_s", s.rest_min_t_s, Meta{"s", 0.0, 1e6, "rest once gyro and accelerometer stayed within their thresholds this long"});
  v.field("rest_filter_tau_s", s.rest_filter_tau_s, Meta{"s", 1e-3, 1e4, "time constant of the low-pass the rest detection compares with"});
  v.field("rest_th_gyro_deg_s", s.rest_th_gyro_deg_s, Meta{"deg/s", 0.0, 1000.0, "rest: largest |gyro - low-passed gyro|"});
  v.field("rest_th_accel_m_s2", s.rest_th_accel_m_s2, Meta{"m/s^2", 0.0, 1000.0, "rest: largest |accelerometer - low-passed accelerometer|"});
  v.field("mag_current_tau_s", s.mag_current_tau_s, Meta{"s", -1.0, 1e4, "low-pass of the current field norm and dip (robustness to noise and sampling; negative: none)"});
  v.field("mag_ref_tau_s", s.mag_ref_tau_s, Meta{"s", 0.0, 1e6, "the reference norm and dip follow the undisturbed field with this time constant"});
  v.field("mag_norm_th", s.mag_norm_th, Meta{"", 0.0, 10.0, "disturbed when the norm is off the reference by more than this share of it"});
  v.field("mag_dip_th_deg", s.mag_dip_th_deg, Meta{"deg", 0.0, 180.0, "disturbed when the dip is off the reference by more than this"});
  v.field("mag_new_time_s", s.mag_new_time_s, Meta{"s", 0.0, 1e6, "a different homogeneous field is accepted after this long within the thresholds (while turning)"});
  v.field("mag_new_first_time_s", s.mag_new_first_time_s, Meta{"s", 0.0, 1e6, "the first field is accepted after this long (while turning)"});
  v.field("mag_new_min_gyro_deg_s", s.mag_new_min_gyro_deg_s, Meta{"deg/s", 0.0, 1e5, "only time turning at least this fast counts towards accepting a field"});
  v.field("mag_min_undisturbed_time_s", s.mag_min_undisturbed_time_s, Meta{"s", 0.0, 1e6, "undisturbed again after this long within the thresholds"});
  v.field("mag_max_rejection_time_s", s.mag_max_rejection_time_s, Meta{"s", 0.0, 1e6, "longest full rejection (no heading correction); then it is slowed"});
  v.field("mag_rejection_factor", s.mag_rejection_factor, Meta{"", 1e-3, 1e6, "the heading gain is divided by this after the full rejection; undisturbed time counts this much faster"});
}

// Second-order Butterworth low-pass over N channels (VQF's filterVec): for the first tau_s
// the output is the running mean of the input, which then starts the filter in steady state,
// so the output does not hang on a single first sample.
template <int N>
class VqfLowPass {
 public:
  VqfLowPass() = default;
  VqfLowPass(double tau_s, double dt_s);
  void reset();
  void step(const double* x, double* out);  // out may be x

 private:
  Butterworth2 filter_;
  double tau_s_ = 0.0, dt_s_ = 0.0;
  bool running_ = false;
  double count_ = 0.0;
  double sum_[N] = {};
  double z0_[N] = {}, z1_[N] = {};  // the two delays, channel by channel (vectorises)
};

class Vqf {
 public:
  // The fixed sample intervals of the three streams (VQF's gyrTs, accTs, magTs): the
  // filter's gains and timers are computed from them. declination_rad: magnetic north east
  // of true north, so that C_nav_body's yaw is the true heading. Throws
  // std::invalid_argument for intervals that are not positive and finite.
  Vqf(const VqfSettings& settings, double gyro_dt_s, double accel_dt_s, double mag_dt_s, double declination_rad = 0.0);

  void reset();
  // Readings in the core's body axes (FRD); the magnetometer in any unit (uT here). VQF's
  // order per sample: gyro, then accelerometer, then magnetometer. All-zero accelerometer
  // and magnetometer readings are skipped (VQF's marker for a missing sample).
  void update_gyro(const Vec3& gyro_body_rad_s);
  void update_accel(const Vec3& accel_body_m_s2);
  void update_mag(const Vec3& mag_body);

  // With the magnetometer (9D) and without (6D, heading free), in the core's frames.
  Mat3 C_nav_body() const;
  Mat3 C_nav_body_6d() const;
  EulerZYX euler() const { return euler_from_C_nav_body(C_nav_body()); }
  // VQF's own outputs: body (FLU) to ENU with y towards magnetic north, and its heading
  // offset delta (rad).
  Eigen::Quaterniond q_enu_flu() const;
  Eigen::Quaterniond q_earth6_flu() const { return q_earth6_inertial_ * q_inertial_flu_; }
  double delta_rad() const { return delta_rad_; }
  Vec3 gyro_bias_body_rad_s() const;  // FRD
  // VQF's bound on the bias estimate's 1-sigma (largest absolute row sum of P).
  double gyro_bias_sigma_rad_s() const;
  bool rest_detected() const { return rest_detected_; }
  bool mag_disturbance_detected() const { return mag_disturbed_; }
  double mag_ref_norm() const { return mag_ref_norm_; }
  double mag_ref_dip_rad() const { return mag_ref_dip_rad_; }
  const VqfSettings& settings() const { return settings_; }

 private:
  VqfSettings settings_;
  double gyro_dt_s_, accel_dt_s_, mag_dt_s_;
  double cos_declination_, sin_declination_;
  // Coefficients (VQFCoefficients). P is kept in (0.01 deg/s)^2 as VQF keeps it, so that its
  // numbers and those of the measurement weights W stay near 1.
  double k_mag_ = 0.0, k_mag_ref_ = 0.0;
  double bias_p0_ = 0.0, bias_v_ = 0.0;
  double bias_motion_w_ = 0.0, bias_vertical_w_ = 0.0, bias_rest_w_ = 0.0;
  double bias_clip_rad_s_ = 0.0;
  VqfLowPass<3> acc_lp_, rest_gyro_lp_, rest_acc_lp_;
  VqfLowPass<9> motion_R_lp_;
  VqfLowPass<2> motion_bias_lp_, mag_norm_dip_lp_;

  // State (VQFState).
  Eigen::Quaterniond q_inertial_flu_ = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond q_earth6_inertial_ = Eigen::Quaterniond::Identity();
  double delta_rad_ = 0.0;
  bool rest_detected_ = false;
  bool mag_disturbed_ = true;
  Vec3 acc_lp_inertial_ = Vec3::Zero();
  double k_mag_init_ = 1.0;
  Vec3 bias_flu_rad_s_ = Vec3::Zero();
  Mat3 bias_P_ = Mat3::Zero();
  double rest_t_s_ = 0.0;
  Vec3 rest_gyro_lp_flu_ = Vec3::Zero();
  Vec3 rest_acc_lp_flu_ = Vec3::Zero();
  double mag_ref_norm_ = 0.0, mag_ref_dip_rad_ = 0.0;
  double mag_undisturbed_t_s_ = 0.0, mag_reject_t_s_ = 0.0;
  double mag_candidate_norm_ = -1.0, mag_candidate_dip_rad_ = 0.0, mag_candidate_t_s_ = 0.0;
};

}  // namespace magcone
