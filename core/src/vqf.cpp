// VQF (Laidig and Seel 2023), ported from github.com/dlaidig/vqf (vqf.hpp: the model, the
// MIT licence of the original). Step by step it does what VQF::updateGyr, updateAcc and
// updateMag do, in the same order and with the same constants, on Eigen's fixed-size types:
// nothing is allocated per sample. Its atan2 and asin are fast_atan2 (within 4e-16 rad).
#include "magcone/vqf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "magcone/fast_atan2.hpp"

namespace magcone {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

double square(double x) { return x * x; }

// FRD <-> VQF's body axes (z up): a half turn about x, its own inverse.
Vec3 flu_from_frd(const Vec3& v) { return Vec3(v.x(), -v.y(), -v.z()); }

// VQF's gainFromTau: the share of the disagreement removed per sample of a first-order
// low-pass with time constant tau_s (negative: never; zero: all of it).
double gain_from_tau(double tau_s, double dt_s) {
  if (tau_s < 0.0) return 0.0;
  if (tau_s == 0.0) return 1.0;
  return 1.0 - std::exp(-dt_s / tau_s);
}

double wrap_once(double a) {
  if (a > kPi) return a - 2.0 * kPi;
  if (a < -kPi) return a + 2.0 * kPi;
  return a;
}

// C_nav_body from VQF's body-to-ENU quaternion: R_ned_enu swaps x and y and negates z, the
// FLU-to-FRD turn negates columns y and z; then the declination about nav down.
Mat3 nav_from_enu_flu(const Eigen::Quaterniond& q_enu_flu, double cos_d, double sin_d) {
  const Mat3 R = q_enu_flu.toRotationMatrix();
  Mat3 C;
  C << R(1, 0), -R(1, 1), -R(1, 2),
       R(0, 0), -R(0, 1), -R(0, 2),
       -R(2, 0), R(2, 1), R(2, 2);
  if (sin_d == 0.0) return C;
  Mat3 Rz;
  Rz << cos_d, -sin_d, 0.0, sin_d, cos_d, 0.0, 0.0, 0.0, 1.0;
  return Rz * C;
}

}  // namespace

// Butterworth coefficients by the bilinear transform (VQF's filterCoeffs, butterworth.hpp).
template <int N>
VqfLowPass<N>::VqfLowPass(double tau_s, double dt_s) : filter_(tau_s, dt_s), tau_s_(tau_s), dt_s_(dt_s) {
  reset();
}

template <int N>
void VqfLowPass<N>::reset() {
  running_ = false;
  count_ = 0.0;
  for (int i = 0; i < N; ++i) sum_[i] = z0_[i] = z1_[i] = 0.0;
}

// Inline: it runs for 25 channels per sample, where a call costs as much as the arithmetic.
template <int N>
inline void VqfLowPass<N>::step(const double* x, double* out) {
  if (!running_) {
    count_ += 1.0;
    for (int i = 0; i < N; ++i) {
      sum_[i] += x[i];
      out[i] = sum_[i] / count_;
    }
    if (count_ * dt_s_ >= tau_s_) {
      // Steady state for a constant input equal to the mean (scipy's lfilter_zi).
      for (int i = 0; i < N; ++i) filter_.steady_state(out[i], z0_[i], z1_[i]);
      running_ = true;
    }
    return;
  }
  // Transposed direct form II (scipy.signal.lfilter).
  for (int i = 0; i < N; ++i) out[i] = filter_.step(x[i], z0_[i], z1_[i]);
}

template class VqfLowPass<2>;
template class VqfLowPass<3>;
template class VqfLowPass<9>;

Vqf::Vqf(const VqfSettings& settings, double gyro_dt_s, double accel_dt_s, double mag_dt_s, double declination_rad)
    : settings_(settings),
      gyro_dt_s_(gyro_dt_s),
      accel_dt_s_(accel_dt_s),
      mag_dt_s_(mag_dt_s),
      cos_declination_(std::cos(declination_rad)),
      sin_declination_(std::sin(declination_rad)) {
  for (const auto& [what, dt] : {std::pair<const char*, double>{"gyro", gyro_dt_s}, {"accelerometer", accel_dt_s},
                                 {"magnetometer", mag_dt_s}})
    if (!(dt > 0.0) || !std::isfinite(dt))
      throw std::invalid_argument(std::string("VQF: the ") + what + " sample interval must be positive, got " + std::to_string(dt));
  const VqfSettings& p = settings_;
  acc_lp_ = VqfLowPass<3>(p.tau_acc_s, accel_dt_s_);
  motion_R_lp_ = VqfLowPass<9>(p.tau_acc_s, accel_dt_s_);
  motion_bias_lp_ = VqfLowPass<2>(p.tau_acc_s, accel_dt_s_);
  rest_gyro_lp_ = VqfLowPass<3>(p.rest_filter_tau_s, gyro_dt_s_);
  rest_acc_lp_ = VqfLowPass<3>(p.rest_filter_tau_s, accel_dt_s_);
  if (p.mag_current_tau_s > 0.0) mag_norm_dip_lp_ = VqfLowPass<2>(p.mag_current_tau_s, mag_dt_s_);
  k_mag_ = gain_from_tau(p.tau_mag_s, mag_dt_s_);
  k_mag_ref_ = gain_from_tau(p.mag_ref_tau_s, mag_dt_s_);
  bias_p0_ = square(p.bias_sigma_init_deg_s * 100.0);
  // Process noise: the variance grows from 0 to (0.1 deg/s)^2 in bias_forgetting_time_s.
  bias_v_ = square(0.1 * 100.0) * accel_dt_s_ / p.bias_forgetting_time_s;
  // W such that the steady state of P += V; P -= P^2 / (P + W) is the sigma asked for.
  const double p_motion = square(p.bias_sigma_motion_deg_s * 100.0);
  bias_motion_w_ = square(p_motion) / bias_v_ + p_motion;
  bias_vertical_w_ = bias_motion_w_ / std::max(p.bias_vertical_forgetting_factor, 1e-10);
  const double p_rest = square(p.bias_sigma_rest_deg_s * 100.0);
  bias_rest_w_ = square(p_rest) / bias_v_ + p_rest;
  bias_clip_rad_s_ = rad(p.bias_clip_deg_s);
  reset();
}

void Vqf::reset() {
  q_inertial_flu_ = Eigen::Quaterniond::Identity();
  q_earth6_inertial_ = Eigen::Quaterniond::Identity();
  delta_rad_ = 0.0;
  rest_detected_ = false;
  mag_disturbed_ = true;
  acc_lp_inertial_.setZero();
  acc_lp_.reset();
  k_mag_init_ = 1.0;
  bias_flu_rad_s_.setZero();
  bias_P_ = bias_p0_ * Mat3::Identity();
  motion_R_lp_.reset();
  motion_bias_lp_.reset();
  rest_t_s_ = 0.0;
  rest_gyro_lp_flu_.setZero();
  rest_acc_lp_flu_.setZero();
  rest_gyro_lp_.reset();
  rest_acc_lp_.reset();
  mag_ref_norm_ = mag_ref_dip_rad_ = 0.0;
  mag_undisturbed_t_s_ = 0.0;
  mag_reject_t_s_ = settings_.mag_max_rejection_time_s;
  mag_candidate_norm_ = -1.0;
  mag_candidate_dip_rad_ = 0.0;
  mag_candidate_t_s_ = 0.0;
  mag_norm_dip_lp_.reset();
}

void Vqf::update_gyro(const Vec3& gyro_body_rad_s) {
  const Vec3 w = flu_from_frd(gyro_body_rad_s);
  // Rest detection: the gyro near its own low-pass, and that low-pass a plausible bias (a
  // steady turn is no rest). The magnetometer's acceptance test needs the low-pass too.
  if (settings_.rest_bias_estimation || settings_.mag_disturbance_rejection) {
    rest_gyro_lp_.step(w.data(), rest_gyro_lp_flu_.data());
    const double deviation2 = (w - rest_gyro_lp_flu_).squaredNorm();
    if (deviation2 >= square(rad(settings_.rest_th_gyro_deg_s)) || rest_gyro_lp_flu_.cwiseAbs().maxCoeff() > bias_clip_rad_s_) {
      rest_t_s_ = 0.0;
      rest_detected_ = false;
    }
  }
  const Vec3 w_unbiased = w - bias_flu_rad_s_;
  if (w_unbiased.norm() > kEps)
    q_inertial_flu_ = (q_inertial_flu_ * quaternion_from_rotvec(w_unbiased * gyro_dt_s_)).normalized();
}

void Vqf::update_accel(const Vec3& accel_body_m_s2) {
  if (accel_body_m_s2 == Vec3::Zero()) return;
  const Vec3 a = flu_from_frd(accel_body_m_s2);
  if (settings_.rest_bias_estimation) {
    rest_acc_lp_.step(a.data(), rest_acc_lp_flu_.data());
    if ((a - rest_acc_lp_flu_).squaredNorm() >= square(settings_.rest_th_accel_m_s2)) {
      rest_t_s_ = 0.0;
      rest_detected_ = false;
    } else {
      rest_t_s_ += accel_dt_s_;
      if (rest_t_s_ >= settings_.rest_min_t_s) rest_detected_ = true;
    }
  }

  // Low-pass in the almost-inertial frame, where gravity stays put while the body turns.
  const Vec3 a_inertial = q_inertial_flu_ * a;
  acc_lp_.step(a_inertial.data(), acc_lp_inertial_.data());
  Vec3 a_earth6 = q_earth6_inertial_ * acc_lp_inertial_;
  const double a_norm = a_earth6.norm();
  if (a_norm >= kEps) a_earth6 /= a_norm;

  // The smallest rotation taking a_earth6 onto e_z (about a horizontal axis).
  Eigen::Quaterniond correction(0.0, 1.0, 0.0, 0.0);  // a_earth6 within 1e-4 deg of -e_z
  const double c_w = std::sqrt((a_earth6.z() + 1.0) / 2.0);
  if (c_w > 1e-6) correction = Eigen::Quaterniond(c_w, 0.5 * a_earth6.y() / c_w, -0.5 * a_earth6.x() / c_w, 0.0);
  q_earth6_inertial_ = (correction * q_earth6_inertial_).normalized();

  if (!settings_.motion_bias_estimation && !settings_.rest_bias_estimation) return;
  // Gyro bias. In motion, the correction rate (-a_y, a_x) / dt about earth6's x and y is
  // what a bias b would cause: R b's horizontal part, R = R(q_earth6_flu). R and R b are
  // low-passed like the accelerometer, so that measurement and model see the same delay.
  Mat3 R = q_earth6_flu().toRotationMatrix();
  double bias_lp[2] = {R.row(0).dot(bias_flu_rad_s_), R.row(1).dot(bias_flu_rad_s_)};
  motion_R_lp_.step(R.data(), R.data());
  motion_bias_lp_.step(bias_lp, bias_lp);

  Vec3 e, w;
  bool update = true;
  if (rest_detected_ && settings_.rest_bias_estimation) {
    e = rest_gyro_lp_flu_ - bias_flu_rad_s_;
    R.setIdentity();
    w.setConstant(bias_rest_w_);
  } else if (settings_.motion_bias_estimation) {
    e = Vec3(-a_earth6.y() / accel_dt_s_ + bias_lp[0] - R.row(0).dot(bias_flu_rad_s_),
             a_earth6.x() / accel_dt_s_ + bias_lp[1] - R.row(1).dot(bias_flu_rad_s_),
             -R.row(2).dot(bias_flu_rad_s_));
    w = Vec3(bias_motion_w_, bias_motion_w_, bias_vertical_w_);
  } else {
    update = false;
  }

  // The covariance grows without a measurement too (up to its initial value).
  for (int i = 0; i < 3; ++i)
    if (bias_P_(i, i) < bias_p0_) bias_P_(i, i) += bias_v_;
  if (!update) return;
  // The clipped innovation also bounds what the first inclination correction can do.
  e = e.cwiseMax(-bias_clip_rad_s_).cwiseMin(bias_clip_rad_s_);
  // K = P R^T S^-1, S = W + R P R^T, P <- P - K R P, with P symmetric: A = R P gives
  // P R^T = A^T and K R P = K A, three 3x3 products where the plain form takes seven. S is
  // symmetric and, with W > 0, positive definite: its adjugate inverse exists.
  const Mat3 A = R * bias_P_;
  Mat3 S = A * R.transpose();
  S.diagonal() += w;
  const Mat3 K = A.transpose() * symmetric_inverse3(S);
  bias_flu_rad_s_ += K * e;
  bias_P_ -= K * A;
  bias_flu_rad_s_ = bias_flu_rad_s_.cwiseMax(-bias_clip_rad_s_).cwiseMin(bias_clip_rad_s_);
}

void Vqf::update_mag(const Vec3& mag_body) {
  if (mag_body == Vec3::Zero()) return;
  const Vec3 m_earth6 = q_earth6_flu() * flu_from_frd(mag_body);
  const VqfSettings& p = settings_;

  if (p.mag_disturbance_rejection) {
    double norm_dip[2];
    // dip = -asin(z / |m|), as the angle of (h, z) with h the horizontal part's length.
    const double h2 = m_earth6.x() * m_earth6.x() + m_earth6.y() * m_earth6.y();
    norm_dip[0] = std::sqrt(h2 + m_earth6.z() * m_earth6.z());
    norm_dip[1] = -fast_atan2(m_earth6.z(), std::sqrt(h2));
    if (p.mag_current_tau_s > 0.0) mag_norm_dip_lp_.step(norm_dip, norm_dip);
    const double dip_th_rad = rad(p.mag_dip_th_deg);

    // Disturbed while norm or dip leave the reference's band; the reference follows the
    // field slowly once it has been undisturbed for a while.
    if (std::abs(norm_dip[0] - mag_ref_norm_) < p.mag_norm_th * mag_ref_norm_ &&
        std::abs(norm_dip[1] - mag_ref_dip_rad_) < dip_th_rad) {
      mag_undisturbed_t_s_ += mag_dt_s_;
      if (mag_undisturbed_t_s_ >= p.mag_min_undisturbed_time_s) {
        mag_disturbed_ = false;
        mag_ref_norm_ += k_mag_ref_ * (norm_dip[0] - mag_ref_norm_);
        mag_ref_dip_rad_ += k_mag_ref_ * (norm_dip[1] - mag_ref_dip_rad_);
      }
    } else {
      mag_undisturbed_t_s_ = 0.0;
      mag_disturbed_ = true;
    }

    // A different but homogeneous field becomes the reference after long enough within a
    // candidate's band while turning (at rest a disturbance would look homogeneous too).
    if (std::abs(norm_dip[0] - mag_candidate_norm_) < p.mag_norm_th * mag_candidate_norm_ &&
        std::abs(norm_dip[1] - mag_candidate_dip_rad_) < dip_th_rad) {
      if (rest_gyro_lp_flu_.norm() >= rad(p.mag_new_min_gyro_deg_s)) mag_candidate_t_s_ += mag_dt_s_;
      mag_candidate_norm_ += k_mag_ref_ * (norm_dip[0] - mag_candidate_norm_);
      mag_candidate_dip_rad_ += k_mag_ref_ * (norm_dip[1] - mag_candidate_dip_rad_);
      if (mag_disturbed_ && (mag_candidate_t_s_ >= p.mag_new_time_s ||
                             (mag_ref_norm_ == 0.0 && mag_candidate_t_s_ >= p.mag_new_first_time_s))) {
        mag_ref_norm_ = mag_candidate_norm_;
        mag_ref_dip_rad_ = mag_candidate_dip_rad_;
        mag_disturbed_ = false;
        mag_undisturbed_t_s_ = p.mag_min_undisturbed_time_s;
      }
    } else {
      mag_candidate_t_s_ = 0.0;
      mag_candidate_norm_ = norm_dip[0];
      mag_candidate_dip_rad_ = norm_dip[1];
    }
  }

  // Heading the reading gives (the angle that turns its horizontal part onto +y) minus delta.
  const double disagreement = wrap_once(fast_atan2(m_earth6.x(), m_earth6.y()) - delta_rad_);
  double k = k_mag_;
  if (p.mag_disturbance_rejection) {
    if (mag_disturbed_) {
      if (mag_reject_t_s_ <= p.mag_max_rejection_time_s) {
        mag_reject_t_s_ += mag_dt_s_;
        k = 0.0;
      } else {
        k /= p.mag_rejection_factor;
      }
    } else {
      mag_reject_t_s_ = std::max(mag_reject_t_s_ - p.mag_rejection_factor * mag_dt_s_, 0.0);
    }
  }
  // Fast start: the gain is at least 1/n on the n-th reading, until tau_mag_s has passed.
  if (k_mag_init_ != 0.0) {
    k = std::max(k, k_mag_init_);
    k_mag_init_ = k_mag_init_ / (k_mag_init_ + 1.0);
    if (k_mag_init_ * p.tau_mag_s < mag_dt_s_) k_mag_init_ = 0.0;
  }
  delta_rad_ = wrap_once(delta_rad_ + k * disagreement);
}

Eigen::Quaterniond Vqf::q_enu_flu() const {
  const SinCos half = sin_cos(0.5 * delta_rad_);
  const Eigen::Quaterniond turn(half.cos, 0.0, 0.0, half.sin);
  return turn * q_earth6_flu();
}

Mat3 Vqf::C_nav_body() const { return nav_from_enu_flu(q_enu_flu(), cos_declination_, sin_declination_); }

Mat3 Vqf::C_nav_body_6d() const { return nav_from_enu_flu(q_earth6_flu(), cos_declination_, sin_declination_); }

Vec3 Vqf::gyro_bias_body_rad_s() const { return flu_from_frd(bias_flu_rad_s_); }

double Vqf::gyro_bias_sigma_rad_s() const {
  // Gershgorin: the largest absolute row sum bounds the largest eigenvalue; at most P0.
  const double p = std::min(bias_P_.cwiseAbs().rowwise().sum().maxCoeff(), bias_p0_);
  return rad(std::sqrt(p) / 100.0);
}

}  // namespace magcone
