// Lesson checks (lesson.hpp): one number per check, measured on the run as it goes, held
// against the check's bound.
#include "magcone/lesson.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace magcone {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();


std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

double component(const Vec3& v, const std::string& axis) {
  if (axis == "x") return std::abs(v.x());
  if (axis == "y") return std::abs(v.y());
  if (axis == "z") return std::abs(v.z());
  return v.norm();
}

}  // namespace

std::string LessonAction::override_assignment() const {
  switch (kind) {
    case ActionKind::kSlider: {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", headless_value);
      return key + "=" + buf;
    }
    case ActionKind::kToggle: return key + "=" + value_json;
    default: return "";
  }
}

std::vector<std::string> check_stats(CheckKind kind) {
  switch (kind) {
    case CheckKind::kRank: return {"min", "max", "constant", "first_reach_s"};
    case CheckKind::kHeadingError: return {"rms", "max"};
    case CheckKind::kHardIronError: return {"max", "min", "final"};
    case CheckKind::kCone:
      return {"residual_deg", "candidates", "unique_heading_error_deg", "candidate_heading_error_deg"};
    case CheckKind::kConsistency: return {"nees_mean", "nis_mean", "outside_3sigma_share", "fused_filter_share"};
    case CheckKind::kTuneQ: return {"ratio_to_white_noise"};
    case CheckKind::kTuneR: return {"r_over_noise"};
    case CheckKind::kReplay:
      return {"heading_rmse_deg", "broad_heading_rmse_deg", "heading_rmse_filter_deg", "broad_inclination_rmse_deg"};
  }
  return {};
}

std::string check_unit(const LessonCheck& c) {
  const std::string& s = c.stat;
  if (!c.compare_set.empty() && c.compare_as == "ratio") return "x";
  switch (c.kind) {
    case CheckKind::kRank: return s == "first_reach_s" ? "s" : "";
    case CheckKind::kHeadingError: return "deg";
    case CheckKind::kHardIronError: return "uT";
    case CheckKind::kCone: return s == "candidates" ? "" : "deg";
    case CheckKind::kReplay: return c.relative_to.empty() ? "deg" : "x";
    default: return "";
  }
}

std::string bound_text(const LessonCheck& c) {
  if (c.min && c.max) return *c.min == *c.max ? "= " + number(*c.min) : "in [" + number(*c.min) + ", " + number(*c.max) + "]";
  if (c.min) return ">= " + number(*c.min);
  if (c.max) return "<= " + number(*c.max);
  return "(no bound)";
}

CheckResult judge(const LessonCheck& c, double value, const std::string& unit) {
  CheckResult r;
  r.value = value;
  r.unit = unit;
  r.passed = std::isfinite(value) && (c.min || c.max) && (!c.min || value >= *c.min) && (!c.max || value <= *c.max);
  return r;
}

CheckTracker::CheckTracker(const LessonCheck& check) : check_(check) {
  if (check_.stat.empty()) check_.stat = check_stats(check_.kind).front();
}

void CheckTracker::observe(const Simulation& sim) {
  const Snapshot& s = sim.snapshot();
  const double t = s.t_s;
  if (check_.kind == CheckKind::kCone) {
    if (cone_done_ || t + 1e-9 < check_.at_s) return;
    cone_done_ = true;
    const bool compensated = check_.reading == "compensated";
    const ConeAnalysis a = sim.cone(compensated ? ConeReading::kCompensated : ConeReading::kRaw);
    const std::string& st = check_.stat;
    if (st == "candidates") {
      cone_value_ = a.candidates.count;
    } else if (st == "residual_deg") {
      // Every attitude on the cone must turn the nav field into the reading's direction.
      const Vec3 reading = compensated ? Vec3(s.mag_body_uT - s.hard_iron_body_est_uT) : s.mag_body_uT;
      const Vec3 m_hat = reading.normalized();
      const Vec3 t_nav = sim.field_nav_uT().normalized();
      double worst = 0.0;
      for (const Mat3& C : a.cone.attitudes) worst = std::max(worst, angle_between(C.transpose() * t_nav, m_hat));
      cone_value_ = a.cone.attitudes.empty() ? kNaN : deg(worst);
    } else if (st == "unique_heading_error_deg") {
      cone_value_ = std::abs(deg(heading_error(a.unique_euler, s.C_nav_body_true)));
    } else {
      cone_value_ = kNaN;
      for (int i = 0; i < a.candidates.count; ++i) {
        const double e = std::abs(deg(heading_error(a.candidates.euler[i], s.C_nav_body_true)));
        cone_value_ = std::isnan(cone_value_) ? e : std::min(cone_value_, e);
      }
      if (a.candidates.count == 0) note_ = "the estimated pitch does not cut this cone";
    }
    return;
  }
  if (t + 1e-9 < check_.from_s || t > check_.to_s + 1e-9) return;
  auto add = [this](double v) {
    lo_ = std::min(lo_, v);
    hi_ = std::max(hi_, v);
    sum_ += v;
    sum_sq_ += v * v;
    ++n_;
  };
  switch (check_.kind) {
    case CheckKind::kRank: {
      if (!s.observability_updated || !sim.observability().valid) return;
      const int rank = check_.aided ? sim.observability().rank_aided : sim.observability().rank;
      add(rank);
      if (std::isnan(first_time_s_) && rank >= check_.reach) first_time_s_ = t - check_.from_s;
      break;
    }
    case CheckKind::kHeadingError: {
      const double e = check_.heading == "filter" ? s.errors.heading_rad
                       : check_.heading == "raw"  ? s.errors.heading_raw_rad
                                                  : s.heading_fused_err_rad;
      add(std::abs(deg(e)));
      break;
    }
    case CheckKind::kHardIronError:
      add(component(s.hard_iron_body_est_uT - s.hard_iron_body_true_uT, check_.axis));
      final_ = component(s.hard_iron_body_est_uT - s.hard_iron_body_true_uT, check_.axis);
      break;
    case CheckKind::kConsistency: {
      const std::string& st = check_.stat;
      add(st == "nees_mean"              ? s.nees
          : st == "nis_mean"             ? s.nis
          : st == "outside_3sigma_share" ? (s.heading_outside_3sigma ? 1.0 : 0.0)
                                         : (s.fused_uses_filter ? 1.0 : 0.0));
      break;
    }
    case CheckKind::kTuneR:
      if (s.sensors.has_mag) r_tune_.add(s.sensors.mag_body_uT);
      mag_noise_uT_ = sim.scenario().magnetometer.noise_uT;
      break;
    default: break;
  }
}

double CheckTracker::value() const {
  const std::string& st = check_.stat;
  switch (check_.kind) {
    case CheckKind::kCone: return cone_value_;
    case CheckKind::kRank:
      if (n_ == 0) return kNaN;
      if (st == "min") return lo_;
      if (st == "max") return hi_;
      if (st == "constant") return lo_ == hi_ ? lo_ : kNaN;
      return first_time_s_;
    case CheckKind::kHeadingError:
      if (n_ == 0) return kNaN;
      return st == "max" ? hi_ : std::sqrt(sum_sq_ / static_cast<double>(n_));
    case CheckKind::kHardIronError:
      if (n_ == 0) return kNaN;
      return st == "max" ? hi_ : st == "min" ? lo_ : final_;
    case CheckKind::kConsistency: return n_ == 0 ? kNaN : sum_ / static_cast<double>(n_);
    case CheckKind::kTuneR:
      if (r_tune_.samples() < 2 || !(mag_noise_uT_ > 0.0)) return kNaN;
      return r_tune_.result().r_uT / mag_noise_uT_;
    default: return kNaN;
  }
}

std::string CheckTracker::note() const {
  if (!note_.empty()) return note_;
  if (check_.kind == CheckKind::kRank && check_.stat == "constant" && n_ > 0 && lo_ != hi_)
    return "rank not constant: " + number(lo_) + " to " + number(hi_);
  if (check_.kind == CheckKind::kRank && check_.stat == "first_reach_s" && n_ > 0 && std::isnan(first_time_s_))
    return "rank " + std::to_string(check_.reach) + " not reached (highest " + number(hi_) + ")";
  if (check_.kind != CheckKind::kCone && check_.kind != CheckKind::kTuneQ && check_.kind != CheckKind::kReplay && n_ == 0 &&
      !(check_.kind == CheckKind::kTuneR && r_tune_.samples() >= 2))
    return "no sample in the span";
  return "";
}

double tune_q_value(const Scenario& scenario) {
  const EarthFieldSettings field = resolve_earth_field(scenario.earth_field);
  const QTuneResult q = tune_q_monte_carlo(scenario.tuning, scenario.gyro, field, scenario.filter.propagation);
  const double sigma_w_rad_s = scenario.gyro.noise_deg_s * kRadPerDeg;
  const double dt_s = 1.0 / scenario.gyro.rate_hz;
  const double white = 2.0 / 3.0 * field.magnitude_uT * field.magnitude_uT * std::pow(sigma_w_rad_s * dt_s, 2);
  return white > 0.0 ? q.q_uT2 / white : kNaN;
}

double measure_simulated(const LessonCheck& check, const Scenario& scenario, std::string& note) {
  if (check.kind == CheckKind::kTuneQ) return tune_q_value(scenario);
  Simulation sim(scenario);
  CheckTracker tracker(check);
  const double stop_s = check.kind == CheckKind::kCone ? check.at_s : check.to_s;
  while (sim.step()) {
    tracker.observe(sim);
    if (sim.time_s() > stop_s + 1e-9) break;
  }
  note = tracker.note();
  return tracker.value();
}

double replay_value(const LessonCheck& check, const ReplaySummary& s, std::string& note) {
  const std::string st = check.stat.empty() ? check_stats(CheckKind::kReplay).front() : check.stat;
  const bool broad = st == "broad_heading_rmse_deg" || st == "broad_inclination_rmse_deg";
  const double own = st == "heading_rmse_deg"             ? s.heading_rmse_deg
                     : st == "heading_rmse_filter_deg"    ? s.heading_rmse_filter_deg
                     : st == "broad_inclination_rmse_deg" ? s.broad_inclination_rmse_deg
                                                          : s.broad_heading_rmse_deg;
  if (broad && !s.broad_note.empty()) note = s.broad_note;  // NaN (no movement column) or what was scored
  if (check.relative_to.empty()) return own;
  for (const BaselineResult& b : s.baselines) {
    if (b.name != check.relative_to) continue;
    if (!b.available) {
      note = "baseline " + b.name + " not available: " + b.note;
      return kNaN;
    }
    const double theirs = st == "broad_heading_rmse_deg"       ? b.broad_heading_rmse_deg
                          : st == "broad_inclination_rmse_deg" ? b.broad_inclination_rmse_deg
                                                               : b.heading_rmse_deg;
    return theirs > 0.0 ? own / theirs : kNaN;
  }
  note = "no baseline named " + check.relative_to;
  return kNaN;
}

}  // namespace magcone
