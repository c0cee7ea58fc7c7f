// Tuning: the paper's procedures for the filter's Q and R (tuning.hpp), run in the lab on
// the running scenario as magcone-cli tune-q / tune-r run them, in slices across frames
// (lab::Tuner): q by the Fig. 3 Monte Carlo of one-step prediction errors of T, R by the
// three-sigma rule on a simulated static record. Each shows its distribution and offers to
// apply the value to the filter.
#include <cmath>
#include <cstdio>

#include "magcone/gui/panels.hpp"
#include "plot.hpp"
#include "widgets.hpp"

namespace magcone::gui {

namespace {

using lab::TuneKind;
using lab::TuneState;

// Run / Cancel and the progress bar; the state's words when it is not running.
void run_controls(lab::Lab& lab, UiState& ui, TuneKind kind, const char* run_label, const char* unit_words) {
  const lab::Tuner& t = lab.tuner();
  if (t.running(kind)) {
    if (ImGui::Button(kind == TuneKind::kQ ? tl("Cancel##q") : tl("Cancel##r"))) lab.tuner().cancel(kind);
    record_item(ui, kind == TuneKind::kQ ? "cancel q" : "cancel r");
  } else {
    if (ImGui::Button(tl(run_label))) lab.start_tuning(kind);
    record_item(ui, kind == TuneKind::kQ ? "run q" : "run r");
  }
  ImGui::SameLine();
  char overlay[96];
  std::snprintf(overlay, sizeof overlay, "%zu / %zu %s", t.steps_done(kind), t.steps_total(kind), tr(unit_words));
  ImGui::ProgressBar(static_cast<float>(t.progress(kind)), ImVec2(-1.0f, 0.0f), overlay);
  record_item(ui, kind == TuneKind::kQ ? "progress q" : "progress r");
  switch (t.state(kind)) {
    case TuneState::kCancelled: ImGui::TextColored(to_vec4(colour::kRestart), "%s", tr("Cancelled (the value below is partial).")); break;
    case TuneState::kFailed: ImGui::TextColored(to_vec4(colour::kWarn), tr("Failed: %s"), t.error(kind).c_str()); break;
    case TuneState::kDone: ImGui::TextDisabled(tr("Done, on scenario \"%s\"."), t.scenario_name(kind).c_str()); break;
    default: break;
  }
}

void q_section(lab::Lab& lab, UiState& ui) {
  const Scenario& s = lab.running();
  const QTuningSettings& q = s.tuning;
  const EarthFieldSettings field = resolve_earth_field(s.earth_field);
  ImGui::TextDisabled(tr("%d trajectories x %.0f s, gyro noise %.3g deg/s"), q.trajectories, q.duration_s, s.gyro.noise_deg_s);
  char about[1024];
  std::snprintf(about, sizeof about, tr(
      "%d random trajectories of %.0f s (Euler angles as sines, amplitudes up to %.0f / %.0f / %.0f deg, frequencies up "
      "to %.2f Hz) read by the scenario's gyro (%.0f Hz, noise %.3g deg/s), |T| = %.1f uT: T is predicted one gyro step "
      "and q is the mean square of the prediction errors (magcone-cli tune-q)."),
      q.trajectories, q.duration_s, q.max_amplitude_deg[0], q.max_amplitude_deg[1], q.max_amplitude_deg[2],
      q.max_frequency_hz, s.gyro.rate_hz, s.gyro.noise_deg_s, field.magnitude_uT);
  help_marker(about);
  run_controls(lab, ui, TuneKind::kQ, tk("Run Monte Carlo"), tk("gyro steps"));
  const lab::Tuner& t = lab.tuner();
  const std::optional<QTuneResult> r = t.q_result();
  if (r) {
    ImGui::TextWrapped(tr("q = %.3g uT^2 (spread %.2g, %zu of %d trajectories)"), r->q_uT2, r->spread_uT2, r->per_trajectory_uT2.size(),
                q.trajectories);
    record_item(ui, "q result");
  } else if (t.state(TuneKind::kQ) != TuneState::kIdle) {
    ImGui::TextDisabled("%s", tr("q: after the first trajectory"));
  }
  ImGui::TextDisabled(tr("The filter's q now: %.3g uT^2"), lab.edited().filter.q_uT2);
  HistogramSpec spec;
  spec.title = tk("one-step prediction errors of T (x, y, z)");
  spec.unit = "uT";
  spec.gauss_sigma = r ? std::sqrt(r->q_uT2) : 0.0;
  spec.gauss_colour = colour::kReading;
  spec.gauss_label = "N(0, q)";
  draw_histogram(t.histogram(TuneKind::kQ), spec, ui, ImVec2(ImGui::GetContentRegionAvail().x, 120.0f * ui.scale()));

  const bool constant = lab.edited().filter.process_model == ProcessModel::kConstant;
  const bool ready = t.state(TuneKind::kQ) == TuneState::kDone && !lab.replaying();
  if (constant)
    wrapped_coloured(ImGui::GetColorU32(ImGuiCol_TextDisabled),
                     tr("The filter uses Q = q E, so Apply takes effect at once."));
  else
    wrapped_coloured(colour::kRestart,
                     tr("q is used only by the constant process model Q = q E (the paper's). The filter now derives Q from "
                     "the gyro error model and ignores q: Apply stores it; \"Apply and use Q = q E\" also switches."));
  ImGui::BeginDisabled(!ready);
  if (ImGui::Button(tl("Apply q"))) lab.apply_tuned(TuneKind::kQ, false);
  record_item(ui, "apply q");
  if (!constant) {
    ImGui::SameLine();
    if (ImGui::Button(tl("Apply and use Q = q E"))) lab.apply_tuned(TuneKind::kQ, true);
    record_item(ui, "apply q constant");
  }
  ImGui::EndDisabled();
}

void r_section(lab::Lab& lab, UiState& ui) {
  const Scenario& s = lab.running();
  ImGui::TextDisabled(tr("static record of %.0f s, magnetometer noise %.3g uT"), s.duration_s, s.magnetometer.noise_uT);
  char about[1024];
  std::snprintf(about, sizeof about, tr(
      "A static record of %.0f s from the scenario's magnetometer (%.0f Hz, noise %.3g uT), the motion replaced by rest: "
      "sigma per axis = max |m - mean| / 3, and R's sigma is the largest of the three (magcone-cli tune-r)."),
      s.duration_s, s.magnetometer.rate_hz, s.magnetometer.noise_uT);
  help_marker(about);
  run_controls(lab, ui, TuneKind::kR, tk("Record static stretch"), tk("samples"));
  const lab::Tuner& t = lab.tuner();
  const std::optional<RTuneResult> r = t.r_result();
  if (r) {
    ImGui::TextWrapped(tr("R sigma = %.3g uT (axes %.3g %.3g %.3g; sample std %.3g)"), r->r_uT, r->sigma_three_sigma_uT.x(),
                r->sigma_three_sigma_uT.y(), r->sigma_three_sigma_uT.z(), r->sample_std_uT.maxCoeff());
    record_item(ui, "r result");
  }
  ImGui::TextDisabled(tr("The filter's R sigma now: %.3g uT"), lab.edited().filter.r_uT);
  HistogramSpec spec;
  spec.title = tk("readings minus their mean (x, y, z)");
  spec.unit = "uT";
  spec.gauss_sigma = r ? r->r_uT : 0.0;
  spec.gauss_colour = colour::kReading;
  spec.gauss_label = "N(0, R)";
  if (r) spec.lines = {-3.0 * r->r_uT, 3.0 * r->r_uT};
  spec.line_colour = colour::kWarn;
  spec.line_label = tk("+-3 sigma");
  draw_histogram(t.histogram(TuneKind::kR), spec, ui, ImVec2(ImGui::GetContentRegionAvail().x, 120.0f * ui.scale()));
  ImGui::BeginDisabled(t.state(TuneKind::kR) != TuneState::kDone || lab.replaying());
  if (ImGui::Button(tl("Apply R"))) lab.apply_tuned(TuneKind::kR);
  record_item(ui, "apply r");
  ImGui::EndDisabled();
}

}  // namespace

void draw_tuning(lab::Lab& lab, UiState& ui) {
  ImGui::TextWrapped(tr("The paper's Q and R for \"%s\" (a slice per frame: the lab stays live)."), lab.running().name.c_str());
  if (lab.replaying())
    wrapped_coloured(colour::kRestart,
                     tr("A recording is loaded: the runs use the simulation's scenario, and Apply is off (the replay's "
                     "filter has its own settings)."));
  if (ImGui::CollapsingHeader(tl("Q by the Fig. 3 Monte Carlo"), ImGuiTreeNodeFlags_DefaultOpen)) q_section(lab, ui);
  if (ImGui::CollapsingHeader(tl("R by the three-sigma rule"), ImGuiTreeNodeFlags_DefaultOpen)) r_section(lab, ui);
}

}  // namespace magcone::gui
