// Replay settings and reports (replay_io.hpp).
#include "magcone/io/replay_io.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>

#include "magcone/io/scenario_io.hpp"
#include "magcone/io/text.hpp"
#include "report_util.hpp"

namespace magcone::io {

ReplaySettings load_replay_settings(const std::string& path, const ReplaySettings& base) {
  std::string text;
  const std::string problem = read_file(path, kMaxSettingsFileBytes, text);
  if (!problem.empty()) throw SettingsError(path + ": cannot open settings file (" + problem + ")");
  const Json j = parse_json_text(text, path);
  try {
    return from_json_over<ReplaySettings>(j, base);
  } catch (const SettingsError& e) {
    throw SettingsError(path + ": " + e.what());
  }
}

ReplaySettings apply_override(const ReplaySettings& s, const std::string& assignment) {
  const Json root = apply_override_json(to_json(s), assignment);
  try {
    return from_json<ReplaySettings>(root);
  } catch (const SettingsError& e) {
    throw SettingsError("--set " + excerpt(assignment, 160) + ": " + e.what());
  }
}

namespace {


Json share(const std::array<double, 3>& s) {
  Json j = Json::object();
  for (int i = 0; i < 3; ++i) j[case_name(static_cast<ObservabilityCase>(i))] = s[static_cast<std::size_t>(i)];
  return j;
}

}  // namespace

Json replay_summary_to_json(const ReplaySummary& s) {
  Json baselines = Json::object();
  for (const BaselineResult& b : s.baselines) {
    Json j{{"available", b.available},
           {"note", b.note},
           {"heading_rmse_deg", b.available ? detail::nullable(b.heading_rmse_deg) : Json(nullptr)},
           {"inclination_rmse_deg", b.available ? detail::nullable(b.inclination_rmse_deg) : Json(nullptr)}};
    if (s.broad_samples_scored > 0) {
      j["broad_heading_rmse_deg"] = b.available ? detail::nullable(b.broad_heading_rmse_deg) : Json(nullptr);
      j["broad_inclination_rmse_deg"] = b.available ? detail::nullable(b.broad_inclination_rmse_deg) : Json(nullptr);
    }
    if (b.name == "sphere_fit" || b.name == "ellipsoid_fit") {
      j["offset_uT"] = b.available ? detail::vec_json(b.offset_uT) : Json(nullptr);
      j["radius_uT"] = b.available ? Json(b.radius_uT) : Json(nullptr);
    }
    if (b.name == "ellipsoid_fit" && b.available) {
      Json rows = Json::array();
      for (int r = 0; r < 3; ++r) rows.push_back(detail::vec_json(b.soft_iron.row(r).transpose()));
      j["soft_iron"] = rows;
    }
    baselines[b.name] = j;
  }
  const GyroBiasReport& g = s.gyro_bias;
  Json bias{{"mode", gyro_bias_mode_choices().name_of(g.mode)},
            {"rest_period_found", g.found},
            {"bias_deg_s", detail::vec_json(g.bias_rad_s * kDegPerRad)},
            {"note", g.note}};
  if (g.found) {
    bias["rest_from_s"] = g.from_s;
    bias["rest_to_s"] = g.to_s;
    bias["rest_gyro_std_deg_s"] = detail::vec_json(g.rest_gyro_std_rad_s * kDegPerRad);
    bias["rest_mag_r_uT"] = g.rest_r_uT;
  }
  bias["rest_updates"] = g.rest_updates;
  bias["bias_end_deg_s"] = detail::vec_json(g.bias_end_rad_s * kDegPerRad);
  bias["bias_sigma_end_deg_s"] = g.bias_sigma_end_rad_s * kDegPerRad;
  if (g.rest_updates > 0) bias["last_rest_to_s"] = g.last_rest_to_s;
  Json out{{"source", utf8_escaped(s.source)},
              {"format", s.format},
              {"t_from_s", s.t_from_s},
              {"t_to_s", s.t_to_s},
              {"settle_s", s.settle_s},
              {"samples", s.samples},
              {"imu_samples", s.imu_samples},
              {"mag_samples", s.mag_samples},
              {"has_truth", s.has_truth},
              {"truth_samples_scored", s.truth_samples_scored},
              {"heading_rmse_deg", detail::nullable(s.heading_rmse_deg)},
              {"inclination_rmse_deg", detail::nullable(s.inclination_rmse_deg)},
              {"heading_rmse_raw_deg", detail::nullable(s.heading_rmse_raw_deg)},
              {"heading_rmse_filter_deg", detail::nullable(s.heading_rmse_filter_deg)},
              {"filter_heading_share", detail::nullable(s.filter_heading_share)},
              {"hard_iron_est_uT", detail::vec_json(s.hard_iron_est_uT)},
              {"hard_iron_3sigma_uT", detail::vec_json(s.hard_iron_3sigma_uT)},
              {"soft_iron_learnt", s.soft_iron_learnt},
              {"soft_iron_W", Json::array({Json::array({s.soft_iron_W(0, 0), s.soft_iron_W(0, 1), s.soft_iron_W(0, 2)}),
                                           Json::array({s.soft_iron_W(1, 0), s.soft_iron_W(1, 1), s.soft_iron_W(1, 2)}),
                                           Json::array({s.soft_iron_W(2, 0), s.soft_iron_W(2, 1), s.soft_iron_W(2, 2)})})},
              {"field_magnitude_est_uT", s.field_magnitude_est_uT},
              {"field_inclination_est_deg", detail::nullable(s.field_inclination_est_deg)},
              {"r_uT_used", s.r_uT_used},
              {"nis_mean", detail::nullable(s.nis_mean)},
              {"field_aid", s.field_aid},
              {"observability", observability_to_json(s.observability)},
              {"observability_rank_min", s.observability_rank_min},
              {"observability_rank_max", s.observability_rank_max},
              {"case_share", share(s.case_share)},
              {"dominant_case", case_name(s.dominant_case)},
              {"case_share_aided", share(s.case_share_aided)},
              {"dominant_case_aided", case_name(s.dominant_case_aided)},
              {"gyro_bias", bias},
              {"baselines", baselines}};
  const MagDelayEstimate& d = s.magnetometer_delay;
  Json delay{{"delay_s", d.delay_s}, {"note", d.note}};
  if (d.found) {
    delay["samples"] = d.samples;
    delay["fit_rms_at_delay_uT_s"] = d.rms_at_delay_uT_s;
    delay["fit_rms_at_zero_uT_s"] = d.rms_at_zero_uT_s;
  }
  out["magnetometer_delay"] = delay;
  out["device_profile"] = s.device_profile;
  Json claim{{"state", claim_state_name(s.calibration_claim.state)}, {"hard_iron_residual_uT", s.claim_uT}};
  if (s.calibration_claim.state == ClaimState::kConfirmed || s.calibration_claim.state == ClaimState::kReleased) {
    claim[s.calibration_claim.state == ClaimState::kReleased ? "released_at_s" : "confirmed_at_s"] = s.calibration_claim.at_s;
    claim["reason"] = s.calibration_claim.reason;
  }
  out["calibration_claim"] = claim;
  Json sources = Json::array();
  for (const HeadingSourceChange& c : s.heading_sources) sources.push_back(Json::array({c.t_s, heading_source_name(c.source)}));
  out["heading_source"] = Json{{"filter_share", detail::nullable(s.heading_filter_share_all)},
                               {"changes", s.heading_source_changes},
                               {"timeline", sources}};
  out["trusted_samples"] = s.trusted_samples;
  out["trusted_outside_3sigma_share"] = detail::nullable(s.trusted_outside_3sigma_share);
  out["mag_rejected"] = s.mag_rejected;
  out["hard_iron_changes"] = s.hard_iron_changes;
  // BROAD's metric: absent, with the reason, when the log cannot give it.
  out["broad_metric_note"] = s.broad_note;
  if (s.broad_samples_scored > 0) {
    out["broad_heading_rmse_deg"] = detail::nullable(s.broad_heading_rmse_deg);
    out["broad_inclination_rmse_deg"] = detail::nullable(s.broad_inclination_rmse_deg);
    out["broad_heading_rmse_filter_deg"] = detail::nullable(s.broad_heading_rmse_filter_deg);
    out["broad_samples_scored"] = s.broad_samples_scored;
  }
  return out;
}

void write_replay_csv_header(std::ostream& os) {
  os << "t_s,has_mag,yaw_est_deg,pitch_est_deg,roll_est_deg,heading_raw_deg,has_truth,yaw_true_deg,pitch_true_deg,"
        "roll_true_deg,heading_err_deg,inclination_err_deg,heading_err_raw_deg,heading_err_fused_deg,fused_uses_filter,"
        "heading_sigma_deg,nis,"
        "T_est_x_uT,T_est_y_uT,T_est_z_uT,T_3sigma_x_uT,T_3sigma_y_uT,T_3sigma_z_uT,"
        "dT_est_x_uT,dT_est_y_uT,dT_est_z_uT,dT_3sigma_x_uT,dT_3sigma_y_uT,dT_3sigma_z_uT,"
        "mag_x_uT,mag_y_uT,mag_z_uT,obs_rank,obs_rank_aided\n";
}

void write_replay_csv_row(std::ostream& os, const ReplaySnapshot& s, const ObservabilityResult& obs) {
  const double nan = std::nan("");
  const EulerZYX truth = euler_from_C_nav_body(s.C_nav_body_true);
  auto if_truth = [&](double v) { return s.has_truth ? v : nan; };
  detail::CsvRow row(os);
  row.num(s.t_s).integer(s.has_mag ? 1 : 0);
  row.num(deg(s.euler_est.yaw_rad)).num(deg(s.euler_est.pitch_rad)).num(deg(s.euler_est.roll_rad));
  row.num(deg(s.heading_raw_rad)).integer(s.has_truth ? 1 : 0);
  row.num(if_truth(deg(truth.yaw_rad))).num(if_truth(deg(truth.pitch_rad))).num(if_truth(deg(truth.roll_rad)));
  row.num(if_truth(deg(s.error.heading_rad))).num(if_truth(deg(s.error.inclination_rad)));
  row.num(if_truth(deg(s.error_raw.heading_rad))).num(if_truth(deg(s.error_fused.heading_rad)));
  row.integer(s.fused_uses_filter ? 1 : 0);
  row.num(deg(s.heading_sigma_rad)).num(s.has_mag ? s.nis : nan);
  row.vec(s.field_body_est_uT).vec(s.field_3sigma_uT).vec(s.hard_iron_body_est_uT).vec(s.hard_iron_3sigma_uT);
  row.vec(s.mag_body_uT).integer(obs.rank).integer(obs.rank_aided);
  row.end();
}

}  // namespace magcone::io
