// A magnetometer calibration as JSON, a C header and MotionCal's packet (calibration_io.hpp).
#include "magcone/io/calibration_io.hpp"

#include <cstdio>
#include <stdexcept>

#include "magcone/io/text.hpp"

namespace magcone::io {

namespace {

constexpr const char* kFormat = "magcone-calibration";
constexpr int kVersion = 1;

Json vec_json(const Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); }

Json mat_json(const Mat3& m) {
  Json rows = Json::array();
  for (int r = 0; r < 3; ++r) rows.push_back(Json::array({m(r, 0), m(r, 1), m(r, 2)}));
  return rows;
}

std::string f(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", static_cast<double>(static_cast<float>(v)));  // the float it becomes, every digit
  std::string s = b;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s + "f";
}

}  // namespace

Vec3 hard_iron_sensor_uT(const MagCalibration& c) { return C_body_sensor(c.sensor_axes).transpose() * c.hard_iron_body_uT; }

Mat3 soft_iron_sensor(const MagCalibration& c) {
  const Mat3 C = C_body_sensor(c.sensor_axes);
  return C.transpose() * c.soft_iron_body * C;
}

MotionCalCalibration motioncal_calibration(const MagCalibration& c) {
  MotionCalCalibration m;
  m.hard_iron_sensor_uT = hard_iron_sensor_uT(c);
  m.soft_iron_sensor = soft_iron_sensor(c);
  m.field_uT = c.field_uT;
  return m;
}

Json calibration_to_json(const MagCalibration& c) {
  Json j = Json::object();
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["model"] = "m_corrected = soft_iron * (m - hard_iron)";
  const Json fields = to_json(c);
  for (auto it = fields.begin(); it != fields.end(); ++it) j[it.key()] = *it;
  j["hard_iron_sensor_uT"] = vec_json(hard_iron_sensor_uT(c));
  j["soft_iron_sensor"] = mat_json(soft_iron_sensor(c));
  return j;
}

MagCalibration calibration_from_json(const Json& j, const std::string& source) {
  const auto fail = [&](const std::string& what) { throw SettingsError(source + ": " + what); };
  if (!j.is_object()) fail("a calibration must be a JSON object");
  if (!j.contains("format") || j["format"] != kFormat) fail("format: must be \"" + std::string(kFormat) + "\"");
  if (!j.contains("version") || j["version"] != kVersion) fail("version: must be 1");
  Json body = j;
  for (const char* k : {"format", "version", "model", "hard_iron_sensor_uT", "soft_iron_sensor"}) body.erase(k);
  if (!j.contains("hard_iron_body_uT")) fail("hard_iron_body_uT: missing");
  MagCalibration c;
  try {
    c = from_json<MagCalibration>(body);
  } catch (const SettingsError& e) {
    fail(e.what());
  }
  // The derived sensor-axes values, when present, must agree with the body ones.
  const auto agree = [&](const char* key, const Json& want) {
    if (!j.contains(key)) return;
    const Json& got = j[key];
    const Json flat_want = want.flatten(), flat_got = got.flatten();
    bool ok = flat_got.size() == flat_want.size();
    for (auto it = flat_want.begin(); ok && it != flat_want.end(); ++it) {
      const auto g = flat_got.find(it.key());
      ok = g != flat_got.end() && g->is_number() && std::abs(g->get<double>() - it->get<double>()) <= 1e-6 * (1.0 + std::abs(it->get<double>()));
    }
    if (!ok) fail(std::string(key) + ": does not match the body-axes values through sensor_axes (edit the body ones; these are derived)");
  };
  agree("hard_iron_sensor_uT", vec_json(hard_iron_sensor_uT(c)));
  agree("soft_iron_sensor", mat_json(soft_iron_sensor(c)));
  return c;
}

MagCalibration load_calibration(const std::string& path) {
  std::string text;
  const std::string problem = read_file(path, 1 * kMiB, text);
  if (!problem.empty()) throw SettingsError(path + ": cannot open calibration file (" + problem + ")");
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw SettingsError(path + ": malformed JSON (" + std::string(e.what()) + ")");
  }
  return calibration_from_json(j, path);
}

std::string calibration_c_header(const MagCalibration& c) {
  const Vec3 b = hard_iron_sensor_uT(c);
  const Mat3 W = soft_iron_sensor(c);
  std::string h;
  h += "/* Magnetometer calibration from magcone (" + std::string(kFormat) + " " + std::to_string(kVersion) + ")";
  if (!c.source.empty()) {
    std::string from = utf8_escaped(c.source).substr(0, 200);
    for (std::size_t at; (at = from.find("*/")) != std::string::npos;) from.replace(at, 2, "* /");  // the comment must not end
    h += ", learnt from " + from;
  }
  h += ".\n";
  h += " * In the device's sensor axes (" + std::string(sensor_axes_choices().name_of(c.sensor_axes)) +
       "), applied to a raw reading m in uT:\n"
       " *   m_corrected[i] = sum_j soft_iron[i][j] * (m[j] - hard_iron_uT[j]);  |m_corrected| ~ field_uT\n */\n"
       "#ifndef MAGCONE_MAG_CALIBRATION_H\n#define MAGCONE_MAG_CALIBRATION_H\n\n"
       "typedef struct {\n  float hard_iron_uT[3];\n  float soft_iron[3][3];\n  float field_uT;\n} magcone_mag_calibration_t;\n\n"
       "static const magcone_mag_calibration_t magcone_mag_calibration = {\n";
  h += "  {" + f(b.x()) + ", " + f(b.y()) + ", " + f(b.z()) + "},\n  {";
  for (int r = 0; r < 3; ++r)
    h += std::string(r ? ", " : "") + "{" + f(W(r, 0)) + ", " + f(W(r, 1)) + ", " + f(W(r, 2)) + "}";
  h += "},\n  " + f(c.field_uT) + ",\n};\n\n#endif\n";
  return h;
}

CalibrationVerdict calibration_verdict(const ObservabilityResult& latest, bool field_aid, const Vec3& sigma3,
                                       const CalibrationGate& gate) {
  CalibrationVerdict v;
  v.observability_valid = latest.valid;
  v.rank = field_aid ? latest.rank_aided : latest.rank;
  v.observability_case = latest.observability_case;
  v.worst_3sigma_uT = sigma3.maxCoeff();
  v.bound_uT = gate.max_hard_iron_3sigma_uT;
  v.resolved = v.observability_valid && v.rank == 6 && v.worst_3sigma_uT <= v.bound_uT;
  return v;
}

CalibrationVerdict calibration_verdict(const ReplaySummary& s, const CalibrationGate& gate) {
  return calibration_verdict(s.observability, s.field_aid, s.hard_iron_3sigma_uT, gate);
}

std::string calibration_verdict_text(const CalibrationVerdict& v) {
  char b[256];
  if (!v.observability_valid) return "not resolved: no observability verdict yet";
  std::snprintf(b, sizeof b, "%s: rank %d (%s), hard iron 3-sigma %.3g uT %s %.3g uT", v.resolved ? "resolved" : "not resolved",
                v.rank, case_name(v.observability_case), v.worst_3sigma_uT, v.worst_3sigma_uT <= v.bound_uT ? "<=" : ">",
                v.bound_uT);
  return b;
}

MagCalibration calibration_from_summary(const ReplaySummary& s, SensorAxes axes, bool ellipsoid_soft_iron) {
  MagCalibration c;
  c.hard_iron_body_uT = s.hard_iron_est_uT;
  c.hard_iron_3sigma_body_uT = s.hard_iron_3sigma_uT;
  c.field_uT = s.field_magnitude_est_uT;
  c.sensor_axes = axes;
  c.source = "magcone filter (" + s.source + ", device " + s.device_profile + ")";
  if (ellipsoid_soft_iron) {
    const BaselineResult* e = nullptr;
    for (const BaselineResult& b : s.baselines)
      if (b.name == "ellipsoid_fit") e = &b;
    if (!e || !e->available)
      throw std::invalid_argument("no ellipsoid fit for the soft iron" + std::string(e && !e->note.empty() ? ": " + e->note : ""));
    c.soft_iron_body = 0.5 * (e->soft_iron + e->soft_iron.transpose());
    c.field_uT = e->radius_uT;
    c.source += ", soft iron of the ellipsoid fit";
  } else if (s.soft_iron_learnt) {
    // The filter's model of the reading, m = W T + dT: m_corrected = W^-1 (m - dT) is T, of
    // magnitude field_magnitude_est_uT (W symmetric, so is W^-1).
    const Mat3 Wi = s.soft_iron_W.inverse();
    c.soft_iron_body = 0.5 * (Wi + Wi.transpose());
    c.source += ", soft iron learnt by the filter";
  }
  return c;
}

}  // namespace magcone::io
