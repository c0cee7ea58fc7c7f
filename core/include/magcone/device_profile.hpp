// A device profile: what a datasheet or a calibration certificate states about one IMU, as
// 1-sigma sizes in the units the filter models it with. A profile holds sensor facts, never a
// threshold of the filter's own logic; a recording's layout (how its file is read) chooses
// no profile (every layout starts from `unknown`). apply_device_profile() turns the facts
// into the filter's model of that device:
//   gyro:          filter.gyro_model.noise_deg_s = gyro.noise_deg_s (per sample at the
//                  device's output rate; a rest period measures it when noise_from_rest),
//                  .bias_deg_s = gyro.bias_stability_deg_s (what is left once a rest
//                  period removed the bias), gyro_bias.unremoved_sigma_deg_s =
//                  gyro.turn_on_bias_deg_s (used when no rest period is found),
//                  .bias_walk_deg_s_sqrt_s, .scale_factor, .misalignment_rad as stated;
//   magnetometer:  filter.r_uT = magnetometer.noise_uT (a rest period measures it when
//                  noise_from_rest), filter.soft_iron_sigma = magnetometer.soft_iron (the
//                  gain and cross-axis error left unmodelled: R grows by (s B)^2), and
//                  filter.soft_iron_estimate = !magnetometer.soft_iron_calibrated (raw
//                  readings: that soft iron is the sensor's own, learnt);
//   calibration:   hard_iron_calibrated: the CLAIM that the hard iron left is at most
//                  hard_iron_residual_uT (1 sigma per axis): P0_dd = residual^2 E, which
//                  the replay tests against the readings and releases when they contradict
//                  it (CalibrationCheckSettings, replay.hpp). Not calibrated: P0_dd =
//                  p0_range_uT^2 E, nothing known.
#pragma once

#include <string>

#include "magcone/settings.hpp"

namespace magcone {

struct GyroSpec {
  double noise_deg_s = 0.05;                // white noise, 1 sigma per sample at the output rate
  double turn_on_bias_deg_s = 1.0;          // bias at power-up, 1 sigma per axis (a rest removes it)
  double bias_stability_deg_s = 0.005;      // how far the bias moves within a run, 1 sigma
  double bias_walk_deg_s_sqrt_s = 0.0;      // rate random walk
  double scale_factor = 0.0;                // sensitivity error left, 1 sigma per axis (0.01 = 1 %)
  double misalignment_rad = 0.0;            // cross-axis coupling left, 1 sigma per entry
};

template <class V>
void describe(V& v, GyroSpec& s) {
  v.field("noise_deg_s", s.noise_deg_s, Meta{"deg/s", 0.0, 100.0, "white noise, 1 sigma per sample at the device's output rate (noise density times the square root of the bandwidth)"});
  v.field("turn_on_bias_deg_s", s.turn_on_bias_deg_s, Meta{"deg/s", 0.0, 1000.0, "bias at power-up, 1 sigma per axis (zero-rate output; a rest period removes it)"});
  v.field("bias_stability_deg_s", s.bias_stability_deg_s, Meta{"deg/s", 0.0, 100.0, "how far the bias moves within a run once a rest period removed it, 1 sigma per axis"});
  v.field("bias_walk_deg_s_sqrt_s", s.bias_walk_deg_s_sqrt_s, Meta{"deg/s/sqrt(s)", 0.0, 10.0, "rate random walk"});
  v.field("scale_factor", s.scale_factor, Meta{"1", 0.0, 0.5, "sensitivity (scale-factor) error left, 1 sigma per axis (0.01 = 1 %)"});
  v.field("misalignment_rad", s.misalignment_rad, Meta{"rad", 0.0, 0.5, "cross-axis coupling left, 1 sigma per off-diagonal entry"});
}

struct MagnetometerSpec {
  double noise_uT = 0.5;    // white noise, 1 sigma per axis per sample
  double soft_iron = 0.03;  // gain and cross-axis error left, 1 sigma per matrix entry
  // The readings were corrected for the soft iron (a factory or ellipsoid calibration): what
  // soft_iron states is what that left. false: raw readings, soft_iron is the sensor's own
  // distortion, one constant matrix, which the filter then learns (filter.soft_iron_estimate).
  bool soft_iron_calibrated = true;
};

template <class V>
void describe(V& v, MagnetometerSpec& s) {
  v.field("noise_uT", s.noise_uT, Meta{"uT", 1e-4, 1000.0, "white noise, 1 sigma per axis per sample"});
  v.field("soft_iron", s.soft_iron, Meta{"1", 0.0, 1.0, "gain and cross-axis error left (soft iron, sensitivity), 1 sigma per matrix entry"});
  v.field("soft_iron_calibrated", s.soft_iron_calibrated, Meta{"", 0, 0, "the readings were corrected for the soft iron (false: raw readings, whose soft iron the filter learns)"});
}

struct CalibrationSpec {
  bool hard_iron_calibrated = false;   // a hard-iron calibration was done and holds
  double hard_iron_residual_uT = 0.0;  // what it leaves, 1 sigma per axis (calibrated)
};

template <class V>
void describe(V& v, CalibrationSpec& s) {
  v.field("hard_iron_calibrated", s.hard_iron_calibrated, Meta{"", 0, 0, "the magnetometer's hard iron was calibrated out (a claim the replay tests against the readings)"});
  v.field("hard_iron_residual_uT", s.hard_iron_residual_uT, Meta{"uT", 0.0, 1000.0, "hard iron left by that calibration, 1 sigma per axis"});
}

struct DeviceProfile {
  std::string name = "unknown";
  std::string summary;  // one line: the device
  std::string source;   // where the numbers come from
  GyroSpec gyro;
  MagnetometerSpec magnetometer;
  CalibrationSpec calibration;
};

template <class V>
void describe(V& v, DeviceProfile& s) {
  v.field("name", s.name, Meta{"", 0, 0, "short name (magcone-cli devices)"});
  v.field("summary", s.summary, Meta{"", 0, 0, "one line: the device"});
  v.field("source", s.source, Meta{"", 0, 0, "where the numbers come from (datasheet, calibration certificate)"});
  v.object("gyro", s.gyro, Meta{"", 0, 0, "gyro facts"});
  v.object("magnetometer", s.magnetometer, Meta{"", 0, 0, "magnetometer facts"});
  v.object("calibration", s.calibration, Meta{"", 0, 0, "what a calibration did"});
}

// Cross-field checks a per-field range cannot express (a calibrated magnetometer states what
// it left). One message per problem, naming the key; empty when usable.
std::vector<std::string> validate(const DeviceProfile& p);

}  // namespace magcone
