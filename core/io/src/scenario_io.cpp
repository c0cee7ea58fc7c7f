// Scenario files, overrides, summary JSON and CSV (scenario_io.hpp).
#include "magcone/io/scenario_io.hpp"

#include "magcone/io/text.hpp"
#include "report_util.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <ostream>
#include <set>
#include <sstream>

namespace magcone::io {

namespace {

// Tracks the key path while nlohmann parses, so that a number the parser itself rejects
// (1e999 overflows to infinity: out_of_range 406) can be reported with its key path, and
// rejects what nlohmann would accept silently: a key given twice in one object (the last
// would win) and nesting deeper than any settings tree (its recursive copies would run out
// of stack long before memory).
class KeyPathTracker {
 public:
  explicit KeyPathTracker(std::string source) : source_(std::move(source)) {}

  bool operator()(int depth, Json::parse_event_t event, Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
      case Json::parse_event_t::array_start:
        if (depth >= kMaxJsonDepth)
          throw SettingsError(source_ + ": " + path() + ": nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
        stack_.push_back({event == Json::parse_event_t::array_start, "", 0, {}});
        break;
      case Json::parse_event_t::key:
        if (!stack_.empty()) {
          Level& l = stack_.back();
          l.key = parsed.get<std::string>();
          if (!l.keys.insert(l.key).second) throw SettingsError(source_ + ": " + path() + ": duplicate key (given twice)");
        }
        break;
      case Json::parse_event_t::value: element_done(); break;
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end:
        if (!stack_.empty()) stack_.pop_back();
        element_done();
        break;
    }
    return true;
  }
  std::string path() const {
    std::string p;
    for (const Level& l : stack_) p += l.array ? "[" + std::to_string(l.done) + "]" : (p.empty() ? "" : ".") + excerpt(l.key);
    return p.empty() ? "(top level)" : p;
  }

 private:
  struct Level {
    bool array;
    std::string key;
    std::size_t done;  // array elements completed so far = index of the one being parsed
    std::set<std::string> keys;
  };
  void element_done() {
    if (!stack_.empty() && stack_.back().array) ++stack_.back().done;
  }
  std::string source_;
  std::vector<Level> stack_;
};

}  // namespace

Json parse_json_text(const std::string& text, const std::string& source) {
  // nlohmann ends the document at a NUL byte: whatever follows would pass unread.
  const std::size_t nul = text.find('\0');
  if (nul != std::string::npos)
    throw SettingsError(source + ": byte " + std::to_string(nul + 1) + " is a NUL character (JSON text holds none)");
  KeyPathTracker tracker(source);
  try {
    return Json::parse(text, std::ref(tracker));
  } catch (const Json::parse_error& e) {
    throw MalformedJsonError(source + ": malformed JSON (byte " + std::to_string(e.byte) + "): " + e.what());
  } catch (const Json::out_of_range& e) {  // 1e999 and the like
    throw NonFiniteJsonError(source + ": " + tracker.path() + ": must be finite (" + e.what() + ")");
  }
}

Scenario parse_scenario(const std::string& text, const std::string& source) {
  const Json j = parse_json_text(text, source);
  Scenario s;
  try {
    s = from_json<Scenario>(j);
  } catch (const SettingsError& e) {
    throw SettingsError(source + ": " + e.what());
  }
  const auto problems = validate(s);
  if (!problems.empty()) {
    std::string msg = source + ": " + problems.front();
    for (std::size_t i = 1; i < problems.size(); ++i) msg += "\n" + source + ": " + problems[i];
    throw SettingsError(msg);
  }
  return s;
}

Scenario load_scenario(const std::string& path) {
  std::string text;
  const std::string problem = read_file(path, kMaxSettingsFileBytes, text);
  if (!problem.empty()) throw SettingsError(path + ": cannot open scenario file (" + problem + ")");
  return parse_scenario(text, path);
}

std::string scenario_to_string(const Scenario& s) { return to_json(s).dump(2) + "\n"; }

void save_scenario(const Scenario& s, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw SettingsError(path + ": cannot write scenario file");
  out << scenario_to_string(s);
  if (!out) throw SettingsError(path + ": write error");
}

namespace {

// Splits "a.b[2].c" into tokens: keys and array indices.
struct PathToken {
  std::string key;
  long index = -1;
};

std::vector<PathToken> split_path(const std::string& path) {
  std::vector<PathToken> out;
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '.') {
      ++i;
      continue;
    }
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos) throw SettingsError("--set " + path + ": missing ']'");
      const std::string digits = path.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos)
        throw SettingsError("--set " + excerpt(path, 160) + ": bad index [" + excerpt(digits) + "]");
      if (digits.size() > 9) throw SettingsError("--set " + excerpt(path, 160) + ": index [" + excerpt(digits) + "] is too large");
      out.push_back({"", std::stol(digits)});
      i = close + 1;
      continue;
    }
    const std::size_t end = path.find_first_of(".[", i);
    out.push_back({path.substr(i, end == std::string::npos ? std::string::npos : end - i), -1});
    i = end == std::string::npos ? path.size() : end;
  }
  return out;
}

}  // namespace

Json apply_override_json(Json root, const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) throw SettingsError("--set " + excerpt(assignment, 160) + ": expected key.path=value");
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  if (!valid_utf8(assignment)) throw SettingsError("--set " + excerpt(assignment, 160) + ": not valid UTF-8 text");
  Json value;
  const std::string source = "--set " + excerpt(assignment, 160);
  try {
    value = parse_json_text(text, source);
  } catch (const MalformedJsonError&) {
    value = text;  // a bare word such as first_order
  } catch (const NonFiniteJsonError&) {
    throw SettingsError(source + ": " + excerpt(path) + ": must be finite");
  }
  Json* node = &root;
  std::string walked;
  const auto tokens = split_path(path);
  if (tokens.empty()) throw SettingsError("--set " + excerpt(assignment, 160) + ": empty key");
  Json* parent = nullptr;
  for (std::size_t t = 0; t < tokens.size(); ++t) {
    const PathToken& tok = tokens[t];
    parent = node;
    if (tok.index >= 0) {
      walked += "[" + std::to_string(tok.index) + "]";
      if (!node->is_array()) throw SettingsError("--set " + excerpt(path, 160) + ": " + excerpt(walked) + " is not an array");
      if (tok.index >= static_cast<long>(node->size()))
        throw SettingsError("--set " + excerpt(path, 160) + ": index " + excerpt(walked) + " out of range (size " +
                            std::to_string(node->size()) + ")");
      node = &(*node)[static_cast<std::size_t>(tok.index)];
    } else {
      walked += (walked.empty() ? "" : ".") + tok.key;
      if (!node->is_object()) throw SettingsError("--set " + excerpt(path, 160) + ": " + excerpt(walked) + " is not an object");
      if (!node->contains(tok.key)) throw SettingsError("--set " + excerpt(path, 160) + ": unknown key " + excerpt(walked));
      node = &(*node)[tok.key];
    }
  }
  *node = value;
  // A segment's keys depend on its type: when the type changes, drop the keys the new type
  // does not use (written for the old type), so that e.g. "motion.segments[0].type=static"
  // works on a spin segment. A bad type name is left for from_json to report below.
  if (tokens.size() >= 3 && tokens.back().key == "type" && tokens[tokens.size() - 2].index >= 0 &&
      tokens[tokens.size() - 3].key == "segments" && parent->is_object()) {
    try {
      const Json keep = to_json(from_json<MotionSegment>(Json{{"type", value}}));
      for (auto it = parent->begin(); it != parent->end();) it = keep.contains(it.key()) ? std::next(it) : parent->erase(it);
    } catch (const SettingsError&) {
    }
  }
  return root;
}

Scenario apply_override(const Scenario& s, const std::string& assignment) {
  const Json root = apply_override_json(to_json(s), assignment);
  try {
    Scenario out = from_json<Scenario>(root);
    const auto problems = validate(out);
    if (!problems.empty()) throw SettingsError(problems.front());
    return out;
  } catch (const SettingsError& e) {
    throw SettingsError("--set " + excerpt(assignment, 160) + ": " + e.what());
  }
}

namespace {


template <std::size_t N>
Json arr(const std::array<double, N>& a) {
  Json j = Json::array();
  for (double v : a) j.push_back(v);
  return j;
}

Json directions(const std::vector<StateVec>& dirs) {
  Json j = Json::array();
  for (const StateVec& d : dirs) {
    // Sign is arbitrary; fix it so the largest component is positive.
    int imax = 0;
    for (int i = 1; i < state::kSize; ++i)
      if (std::abs(d[i]) > std::abs(d[imax])) imax = i;
    const StateVec e = d[imax] < 0 ? StateVec(-d) : d;
    Json row = Json::array();
    for (int i = 0; i < state::kSize; ++i) row.push_back(e[i]);
    j.push_back(row);
  }
  return j;
}


}  // namespace

Json observability_to_json(const ObservabilityResult& r) {
  return Json{{"valid", r.valid},
              {"window_samples", r.window_samples},
              {"threshold_sv", r.threshold_sv},
              {"threshold_deg", r.threshold_deg},
              {"rank", r.rank},
              {"case", case_name(r.observability_case)},
              {"case_description", case_description(r.observability_case)},
              {"singular_values", arr(r.singular_values)},
              {"spread_deg", arr(r.spread_deg)},
              {"resolution_uT", arr(r.resolution_uT)},
              {"unobservable_directions", directions(r.unobservable_directions)},
              {"rank_aided", r.rank_aided},
              {"singular_values_aided", arr(r.singular_values_aided)},
              {"unobservable_directions_aided", directions(r.unobservable_directions_aided)}};
}

Json summary_to_json(const Summary& s) {
  return Json{{"final_window_s", s.final_window_s},
              {"heading_err_final_rms_deg", detail::nullable(s.heading_err_final_rms_deg)},
              {"heading_err_raw_final_rms_deg", detail::nullable(s.heading_err_raw_final_rms_deg)},
              {"heading_err_fused_final_rms_deg", detail::nullable(s.heading_err_fused_final_rms_deg)},
              {"fused_filter_share", detail::nullable(s.fused_filter_share)},
              {"pitch_err_final_rms_deg", detail::nullable(s.pitch_err_final_rms_deg)},
              {"roll_err_final_rms_deg", detail::nullable(s.roll_err_final_rms_deg)},
              {"tilt_err_final_rms_deg", detail::nullable(s.tilt_err_final_rms_deg)},
              {"nees_final_mean", detail::nullable(s.nees_final_mean)},
              {"consistency_from_s", s.consistency_from_s},
              {"nees_mean", detail::nullable(s.nees_mean)},
              {"nis_mean", detail::nullable(s.nis_mean)},
              {"heading_nees_mean", detail::nullable(s.heading_nees_mean)},
              {"heading_outside_3sigma_share", detail::nullable(s.heading_outside_3sigma_share)},
              {"hard_iron_true_uT", detail::vec_json(s.hard_iron_true_uT)},
              {"hard_iron_est_uT", detail::vec_json(s.hard_iron_est_uT)},
              {"hard_iron_3sigma_uT", detail::vec_json(s.hard_iron_3sigma_uT)},
              {"hard_iron_err_uT", s.hard_iron_err_uT},
              {"convergence_threshold_deg", s.convergence_threshold_deg},
              {"convergence_time_s", s.converged ? Json(s.convergence_time_s) : Json(nullptr)},
              {"observability", observability_to_json(s.observability)},
              {"samples", s.samples}};
}

void write_csv_header(std::ostream& os) {
  os << "t_s,segment,yaw_true_deg,pitch_true_deg,roll_true_deg,yaw_est_deg,pitch_est_deg,roll_est_deg,"
        "heading_raw_deg,heading_fused_deg,heading_sigma_deg,fused_uses_filter,heading_err_deg,heading_err_raw_deg,"
        "heading_err_fused_deg,pitch_err_deg,roll_err_deg,tilt_err_deg,"
        "T_true_x_uT,T_true_y_uT,T_true_z_uT,T_est_x_uT,T_est_y_uT,T_est_z_uT,"
        "T_3sigma_x_uT,T_3sigma_y_uT,T_3sigma_z_uT,"
        "dT_true_x_uT,dT_true_y_uT,dT_true_z_uT,dT_est_x_uT,dT_est_y_uT,dT_est_z_uT,"
        "dT_3sigma_x_uT,dT_3sigma_y_uT,dT_3sigma_z_uT,hard_iron_err_uT,"
        "mag_x_uT,mag_y_uT,mag_z_uT,innovation_x_uT,innovation_y_uT,innovation_z_uT,P_trace_uT2,nees,nis,"
        "obs_rank,obs_rank_aided,obs_case,obs_sv1,obs_sv2,obs_sv3,obs_sv4,obs_sv5,obs_sv6,"
        "obs_spread1_deg,obs_spread2_deg,obs_spread3_deg\n";
}

void write_csv_row(std::ostream& os, const Snapshot& s, const ObservabilityResult& obs) {
  detail::CsvRow row(os);
  row.num(s.t_s).integer(s.segment);
  row.num(deg(s.euler_true.yaw_rad)).num(deg(s.euler_true.pitch_rad)).num(deg(s.euler_true.roll_rad));
  row.num(deg(s.euler_est.yaw_rad)).num(deg(s.euler_est.pitch_rad)).num(deg(s.euler_est.roll_rad));
  row.num(deg(s.heading_raw_rad)).num(deg(s.heading_fused_rad)).num(deg(s.heading_sigma_rad));
  row.integer(s.fused_uses_filter ? 1 : 0);
  row.num(deg(s.errors.heading_rad)).num(deg(s.errors.heading_raw_rad)).num(deg(s.heading_fused_err_rad));
  row.num(deg(s.errors.pitch_rad)).num(deg(s.errors.roll_rad)).num(deg(s.errors.tilt_rad));
  row.vec(s.field_body_true_uT).vec(s.field_body_est_uT).vec(s.field_3sigma_uT);
  row.vec(s.hard_iron_body_true_uT).vec(s.hard_iron_body_est_uT).vec(s.hard_iron_3sigma_uT);
  row.num(s.hard_iron_err_uT).vec(s.mag_body_uT).vec(s.innovation_uT).num(s.P_trace_uT2).num(s.nees).num(s.nis);
  row.integer(obs.rank).integer(obs.rank_aided).text(case_name(obs.observability_case));
  for (double v : obs.singular_values) row.num(v);
  for (double v : obs.spread_deg) row.num(v);
  row.end();
}

}  // namespace magcone::io
