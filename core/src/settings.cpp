// Cross-field checks of a scenario (settings.hpp).
#include "magcone/settings.hpp"

#include <cmath>

#include "magcone/wmm.hpp"

namespace magcone {

EarthFieldSettings resolve_earth_field(const EarthFieldSettings& f) {
  if (f.source == FieldSource::kManual) return f;
  const GeomagneticField g = wmm2025(f.latitude_deg, f.longitude_deg, f.altitude_m, f.decimal_year);
  EarthFieldSettings out = f;
  out.magnitude_uT = g.magnitude_uT;
  out.inclination_deg = g.inclination_deg;
  out.declination_deg = g.declination_deg;
  return out;
}

std::vector<std::string> validate(const Scenario& s) {
  std::vector<std::string> p;
  if (s.accelerometer.rate_hz > s.gyro.rate_hz + 1e-9)
    p.push_back("accelerometer.rate_hz: must not exceed gyro.rate_hz (the step rate)");
  if (s.magnetometer.rate_hz > s.gyro.rate_hz + 1e-9)
    p.push_back("magnetometer.rate_hz: must not exceed gyro.rate_hz (the step rate)");
  if (s.motion.segments.empty()) p.push_back("motion.segments: at least one segment is needed");
  for (std::size_t i = 0; i < s.motion.segments.size(); ++i) {
    const MotionSegment& g = s.motion.segments[i];
    const std::string at = "motion.segments[" + std::to_string(i) + "].";
    if ((g.type == SegmentType::kSpin || g.type == SegmentType::kTumble) && g.axis_body.norm() < 1e-9)
      p.push_back(at + "axis_body: must not be the zero vector");
    if (g.type == SegmentType::kTumble && g.axis2_body.norm() < 1e-9)
      p.push_back(at + "axis2_body: must not be the zero vector");
  }
  if (std::abs(s.magnetometer.soft_iron.determinant()) < 1e-3)
    p.push_back("magnetometer.soft_iron: matrix is singular (|det| < 1e-3)");
  if (s.observability.window_s * s.magnetometer.rate_hz < 2.0 - 1e-9)
    p.push_back("observability.window_s: must span at least 2 magnetometer samples");
  if (s.tuning.duration_s * s.gyro.rate_hz < 1.0)
    p.push_back("tuning.duration_s: shorter than one gyro step");
  if (s.duration_s * s.gyro.rate_hz > 2e9) p.push_back("duration_s: more than 2e9 samples");
  return p;
}

}  // namespace magcone
