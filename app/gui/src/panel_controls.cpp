// Controls panel: presets and files, run control, and the scenario's settings. Every widget
// edits lab.edited(); a change is handed to Lab::edited_changed(), which applies it on the
// fly or restarts the run (tags "live" / "restart" say which, before the user tries).
#include <cstdio>
#include <string>
#include <vector>

#include "magcone/gui/panels.hpp"
#include "magcone/io/device_io.hpp"
#include "magcone/lab/filter_model.hpp"
#include "magcone/lab/presets.hpp"
#include "location_pad.hpp"
#include "panel_live.hpp"
#include "widgets.hpp"

namespace magcone::gui {

namespace {

bool vec3_sliders(UiState& ui, const char* what, Vec3& v, double lo, double hi, const char* fmt, Apply a,
                  const char* tooltip = nullptr) {
  bool changed = false;
  static const char* axis[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    char label[96], display[160];
    std::snprintf(label, sizeof label, "%s %s", what, axis[i]);
    std::snprintf(display, sizeof display, "%s %s", tr(what), axis[i]);
    double c = v[i];
    if (slider_as(ui, label, display, c, lo, hi, fmt, a, false, tooltip)) {
      v[i] = c;
      changed = true;
    }
  }
  return changed;
}

bool harmonic_angle(UiState& ui, const char* name, HarmonicAngle& h) {
  bool changed = false;
  char label[96];
  ImGui::PushID(name);
  ImGui::TextDisabled("%s", tr(name));
  std::snprintf(label, sizeof label, "%s##%s", tk("amplitude"), name);
  changed |= slider(ui, label, h.amplitude_deg, 0.0, 180.0, "%.0f deg", Apply::kRestart);
  std::snprintf(label, sizeof label, "%s##%s", tk("frequency"), name);
  changed |= slider(ui, label, h.frequency_hz, 0.0, 2.0, "%.2f Hz", Apply::kRestart);
  std::snprintf(label, sizeof label, "%s##%s", tk("rate"), name);
  changed |= slider(ui, label, h.rate_deg_s, -180.0, 180.0, "%.0f deg/s", Apply::kRestart);
  ImGui::PopID();
  return changed;
}

bool motion_section(UiState& ui, MotionSettings& m) {
  bool changed = false;
  const char* const initial[3] = {tk("initial yaw"), tk("initial pitch"), tk("initial roll")};
  for (int i = 0; i < 3; ++i) {
    double a = m.initial_euler_deg[i];
    if (slider(ui, initial[i], a, i == 1 ? -90.0 : -180.0, i == 1 ? 90.0 : 180.0, "%.0f deg", Apply::kRestart,
               false, tr("attitude at t = 0 (ZYX Euler angles)"))) {
      m.initial_euler_deg[i] = a;
      changed = true;
    }
  }
  int remove = -1;
  for (std::size_t i = 0; i < m.segments.size(); ++i) {
    MotionSegment& seg = m.segments[i];
    ImGui::PushID(static_cast<int>(i));
    ImGui::Separator();
    ImGui::Text(tr("Segment %zu"), i + 1);
    ImGui::SameLine();
    if (m.segments.size() > 1 && small_button(ui, tl("remove"))) remove = static_cast<int>(i);
    int type = static_cast<int>(seg.type);
    const char* types[] = {tr("static"), tr("spin (fixed axis)"), tr("tumble (axis changes)"), tr("harmonic (Euler sines)")};
    ImGui::SetNextItemWidth(value_width());
    if (ImGui::Combo("##type", &type, types, 4)) {
      seg.type = static_cast<SegmentType>(type);
      changed = true;
    }
    record_item(ui, "type");
    apply_tag(Apply::kRestart);
    ImGui::SameLine();
    ImGui::TextUnformatted(tr("motion"));
    const bool last = i + 1 == m.segments.size();
    changed |= slider(ui, "duration", seg.duration_s, 0.0, 120.0, "%.1f s", Apply::kRestart, false,
                      last ? tr("the last segment runs on to the end of the run") : tr("length of this segment"));
    switch (seg.type) {
      case SegmentType::kStatic:
        break;
      case SegmentType::kSpin:
        changed |= vec3_sliders(ui, "spin axis", seg.axis_body, -1.0, 1.0, "%.2f", Apply::kRestart,
                                tr("body axis of the spin (normalised)"));
        changed |= slider(ui, "spin rate", seg.rate_deg_s, -360.0, 360.0, "%.0f deg/s", Apply::kRestart);
        break;
      case SegmentType::kTumble:
        changed |= vec3_sliders(ui, "axis 1", seg.axis_body, -1.0, 1.0, "%.2f", Apply::kRestart,
                                tr("primary spin axis in body axes"));
        changed |= slider(ui, "rate 1", seg.rate_deg_s, -360.0, 360.0, "%.0f deg/s", Apply::kRestart);
        changed |= vec3_sliders(ui, "axis 2", seg.axis2_body, -1.0, 1.0, "%.2f", Apply::kRestart,
                                tr("axis that carries the primary spin round, so the rotation axis changes"));
        changed |= slider(ui, "rate 2", seg.rate2_deg_s, -360.0, 360.0, "%.0f deg/s", Apply::kRestart);
        break;
      case SegmentType::kHarmonic:
        changed |= harmonic_angle(ui, "yaw", seg.yaw);
        changed |= harmonic_angle(ui, "pitch", seg.pitch);
        changed |= harmonic_angle(ui, "roll", seg.roll);
        break;
    }
    ImGui::PopID();
  }
  if (remove >= 0) {
    m.segments.erase(m.segments.begin() + remove);
    changed = true;
  }
  if (m.segments.size() < 8 && ImGui::Button(tl("add segment"))) {
    m.segments.push_back(m.segments.back());
    changed = true;
  }
  return changed;
}

// in_use: the running scenario's field, already resolved by the Simulation (numbers or WMM2025).
bool earth_section(UiState& ui, EarthFieldSettings& f, const EarthFieldSettings& in_use) {
  bool changed = false;
  int src = f.source == FieldSource::kManual ? 0 : 1;
  if (ImGui::RadioButton(tl("manual"), &src, 0)) changed = true;
  ImGui::SameLine();
  if (ImGui::RadioButton(tl("WMM2025 at a place"), &src, 1)) changed = true;
  record_item(ui, "WMM2025 at a place");
  apply_tag(Apply::kRestart);
  f.source = src == 0 ? FieldSource::kManual : FieldSource::kWmm;
  if (f.source == FieldSource::kManual) {
    changed |= slider(ui, "magnitude B", f.magnitude_uT, 20.0, 70.0, "%.1f uT", Apply::kRestart);
    changed |= slider(ui, "inclination", f.inclination_deg, -90.0, 90.0, "%.1f deg", Apply::kRestart,
                      tr("dip below the horizontal, positive down"));
    changed |= slider(ui, "declination", f.declination_deg, -180.0, 180.0, "%.1f deg", Apply::kRestart,
                      tr("magnetic north east of true north"));
  } else {
    changed |= location_pad(ui, f, ImGui::GetContentRegionAvail().x);
    changed |= slider(ui, "latitude", f.latitude_deg, -90.0, 90.0, "%.2f deg", Apply::kRestart);
    changed |= slider(ui, "longitude", f.longitude_deg, -180.0, 180.0, "%.2f deg", Apply::kRestart);
    changed |= slider(ui, "altitude", f.altitude_m, -1000.0, 20000.0, "%.0f m", Apply::kRestart);
    changed |= slider(ui, "date", f.decimal_year, 2025.0, 2030.0, "%.2f yr", Apply::kRestart);
  }
  ImGui::TextDisabled(tr("in use: B %.1f uT, I %.1f deg, D %.1f deg"), in_use.magnitude_uT, in_use.inclination_deg,
                      in_use.declination_deg);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("%s", tr("the running field: magnitude, inclination (down) and declination (east)"));
  return changed;
}

// A double shown in another unit (percent, mrad) on a slider.
bool scaled_slider(UiState& ui, const char* label, double& v, double factor, double lo, double hi, const char* fmt, Apply a,
                   bool log, const char* tooltip) {
  double shown = v * factor;
  if (!slider(ui, label, shown, lo, hi, fmt, a, log, tooltip)) return false;
  v = shown / factor;
  return true;
}

// What the filter assumes and does beyond the paper (issue 10): the paper / consistent
// switch, then each part on its own. live: the marks of a running simulation (a replay
// applies everything by replaying again). rest_noise_deg_s > 0: a replay measured the
// gyro's white noise over its rest period, which replaces the model's noise.
bool filter_model_section(UiState& ui, MagFilterSettings& f, bool live, double rest_noise_deg_s = 0.0) {
  const Apply now = live ? Apply::kLive : Apply::kRestart;
  const Apply at_reset = live ? Apply::kAtReset : Apply::kRestart;
  bool changed = false;
  const lab::FilterModel model = lab::filter_model(f);
  int pick = model == lab::FilterModel::kPaper ? 0 : model == lab::FilterModel::kConsistent ? 1 : -1;
  const char* kSwitchTip = tr(
      "Paper's filter: Q = q E, every update learns, P0 = range^2 on T, a constant dT.\n"
      "Consistent model: Q from the gyro error model below, no learning along directions the motion has not "
      "resolved, the bounded prior on T, a slow dT walk.\n"
      "Sets those four together; the propagation form, q, R and the gyro model's sizes stay. The bounded prior "
      "only acts when the run starts again (Reset).");
  if (radio(ui, "Paper's filter", pick, 0, kSwitchTip)) {
    lab::set_filter_model(f, lab::FilterModel::kPaper);
    changed = true;
  }
  same_line_if_fits("Consistent model");
  if (radio(ui, "Consistent model", pick, 1, kSwitchTip)) {
    lab::set_filter_model(f, lab::FilterModel::kConsistent);
    changed = true;
  }
  apply_tag(now);
  if (model == lab::FilterModel::kMixed)
    wrapped_coloured(ImGui::GetColorU32(ImGuiCol_TextDisabled), tr("(mixed: the parts below match neither)"));

  int pm = f.process_model == ProcessModel::kConstant ? 0 : 1;
  const char* kQTip = tr(
      "Q = q E: the paper's constant process noise on T (and q E on G), tuned by tune-q for white gyro noise only.\n"
      "From gyro errors: Q of T and G derived from the gyro error model below, perpendicular to T, growing with |T| "
      "and the turn.");
  if (radio(ui, "Q = q E", pm, 0, kQTip)) changed = true;
  same_line_if_fits("Q from gyro errors");
  if (radio(ui, "Q from gyro errors", pm, 1, kQTip)) changed = true;
  apply_tag(now);
  f.process_model = pm == 0 ? ProcessModel::kConstant : ProcessModel::kGyroErrors;
  ImGui::BeginDisabled(f.process_model != ProcessModel::kConstant);
  changed |= slider(ui, "Q (q)", f.q_uT2, 1e-8, 1.0, "%.2e uT2", now, true,
                    tr("Q = q E on the T block (Q = q E only): one-step prediction error variance (magcone-cli tune-q)"));
  ImGui::EndDisabled();
  if (ImGui::TreeNodeEx(tl("Gyro error model (1-sigma)"), ImGuiTreeNodeFlags_DefaultOpen)) {
    wrapped_coloured(ImGui::GetColorU32(ImGuiCol_TextDisabled), tr("what the filter assumes; it estimates none of them"));
    if (rest_noise_deg_s > 0.0) {
      ImGui::TextDisabled(tr("noise: %.3f deg/s, measured at rest"), rest_noise_deg_s);
    } else {
      changed |= slider(ui, "noise##gm", f.gyro_model.noise_deg_s, 0.0, 1.0, "%.3f deg/s", now, true,
                        tr("white noise per sample (Q's white part, and the observability floor)"));
    }
    changed |= slider(ui, "bias##gm", f.gyro_model.bias_deg_s, 0.0, 1.0, "%.3f deg/s", now, true,
                      tr("bias left uncorrected, per axis: a constant rotation error that adds up"));
    changed |= slider(ui, "bias walk##gm", f.gyro_model.bias_walk_deg_s_sqrt_s, 0.0, 0.05, "%.4f deg/s/rt s", now, true,
                      tr("bias instability: the bias wanders by this per square root of a second"));
    changed |= scaled_slider(ui, "scale factor##gm", f.gyro_model.scale_factor, 100.0, 0.0, 5.0, "%.2f %%", now, false,
                             tr("scale-factor error per axis: a turn of 360 deg reads this much too far or short"));
    changed |= scaled_slider(ui, "misalignment##gm", f.gyro_model.misalignment_rad, 1000.0, 0.0, 50.0, "%.1f mrad", now,
                             false, tr("cross-axis coupling per off-diagonal entry: a turn about x leaks into y and z"));
    ImGui::TreePop();
  }
  changed |= checkbox(ui, "observable update", f.observable_update, now,
                      tr("no learning along the T/dT splits the observability window has not resolved: at rest or spinning "
                      "about one axis, gyro noise cannot pose as information"));
  changed |= checkbox(ui, "bounded prior", f.bounded_prior, at_reset,
                      tr("P0 of T from the largest Earth field (bound^2 / 3 E) instead of P0 range^2: the first reading "
                      "then splits into T and dT sensibly. Acts when the run starts again."));
  if (f.bounded_prior)
    changed |= slider(ui, "field bound", f.field_bound_uT, 20.0, 200.0, "%.0f uT", at_reset, false,
                      tr("no Earth field exceeds this (about 70 uT anywhere on Earth)"));
  changed |= slider(ui, "dT walk", f.hard_iron_walk_uT_sqrt_s, 0.0, 0.1, "%.4f uT/rt s", now, true,
                    tr("random walk of the hard iron, so a changed dT is relearnt (0: the paper's constant dT)"));
  changed |= scaled_slider(ui, "soft-iron sigma", f.soft_iron_sigma, 100.0, 0.0, 20.0, "%.1f %%", now, false,
                           tr("soft iron the filter does not model, per matrix entry: R grows by (sigma B)^2"));
  changed |= checkbox(ui, "soft iron as a constant", f.soft_iron_consider, now,
                      tr("the soft iron is one matrix, the same in every reading: the filter carries its correlation with T "
                         "and dT (a consider filter), so it does not average out and the 3-sigma owns up to it (off: white "
                         "noise on each reading)"));
  changed |= checkbox(ui, "learn the soft iron", f.soft_iron_estimate, now,
                      tr("estimate the soft iron with T and dT (a raw sensor's own distortion, which a calibration would "
                         "remove): learnt once T and dT are within a few uT, so the hard iron comes out as if there were "
                         "none; off for a calibrated magnetometer indoors, where it would learn the room's field"));
  changed |= slider(ui, "decl. sigma", f.declination_sigma_deg, 0.0, 20.0, "%.1f deg", now, false,
                    tr("how well the field's direction at the site is known (local anomaly, indoors): added to the heading "
                    "sigma, not to the fallback test"));
  if (ImGui::TreeNodeEx(tl("Real magnetometers (beyond the paper)"), ImGuiTreeNodeFlags_DefaultOpen)) {
    changed |= checkbox(ui, "innovation gate", f.gate.enabled, now,
                        tr("a reading whose NIS exceeds the gate (chi-square, 3 dof) is not used: a magnet passing by does not "
                        "enter T or dT, the gyro carries the heading. Readings that keep failing for longer than 'change "
                        "after' mean the hard iron changed: dT's covariance is re-inflated and the new one learnt."));
    ImGui::BeginDisabled(!f.gate.enabled);
    changed |= slider(ui, "gate (NIS)", f.gate.nis_gate, 7.8, 100.0, "%.1f", now, true,
                      tr("chi-square threshold, 3 dof: 7.8 is 95 %, 11.3 is 99 %, 16.3 is 99.9 %"));
    changed |= slider(ui, "change after", f.gate.change_after_s, 0.1, 30.0, "%.1f s", now, true,
                      tr("rejected this long (less twice the time accepted): the hard iron has changed"));
    ImGui::EndDisabled();
    changed |= slider(ui, "dT prior", f.hard_iron_prior_uT, 0.0, 100.0, "%.1f uT", at_reset, false,
                      tr("1-sigma of dT at the start for a calibrated magnetometer (0: the paper's P0 range, nothing known). "
                      "Acts when the run starts again."));
    changed |= checkbox(ui, "unresolved change to the field", f.unresolved_change_to_field, now,
                        tr("while the motion has not resolved a direction, a change of T + dT along it goes to T, the field "
                        "(the place's own field and the gyro's errors move it; the hard iron is fixed to the body), not half "
                        "to each as the paper's observable update does"));
    changed |= slider(ui, "fallback smoothing", f.fallback_smoothing_s, 0.0, 30.0, "%.1f s", now, false,
                      tr("while the filter cannot vouch for its heading, the fused heading is the uncompensated reading, "
                      "carried by the gyro and low-passed over this (0: the raw reading, the paper's fallback)"));
    changed |= slider(ui, "fallback at", f.heading_fallback_sigma_deg, 0.5, 45.0, "%.1f deg", now, false,
                      tr("the fused heading is the filter's while its own 1-sigma is below this"));
    ImGui::TreePop();
  }
  return changed;
}

// A time constant that 0 switches off (restart to apply): a checkbox, which sets on_s, and
// while it is on the constant's slider.
bool time_constant_toggle(UiState& ui, const char* toggle, const char* toggle_tip, const char* slider_label,
                          double& tau_s, double on_s, double lo_s, double hi_s, const char* slider_tip) {
  bool on = tau_s > 0.0, changed = false;
  if (checkbox(ui, toggle, on, Apply::kRestart, toggle_tip)) {
    tau_s = on ? on_s : 0.0;
    changed = true;
  }
  if (on) changed |= slider(ui, slider_label, tau_s, lo_s, hi_s, "%.2f s", Apply::kRestart, true, slider_tip);
  return changed;
}

const char* const kFormats[] = {"auto", "broad", "sunsided", "xio", "generic", "phyphox"};

// The device: what its sensors are (a profile's datasheet facts), not how its file reads.
// Choosing one while a recording plays replays it again with that device's model.
void device_picker(lab::Lab& lab, UiState& ui) {
  static const std::vector<DeviceProfile> devices = io::builtin_devices();
  ImGui::SetNextItemWidth(-1.0f);
  if (ImGui::BeginCombo("##device", format(tr("device: %s"), lab.device().c_str()).c_str())) {
    for (const DeviceProfile& d : devices) {
      if (ImGui::Selectable(d.name.c_str(), d.name == lab.device())) lab.set_device(d.name);
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", d.summary.c_str());
    }
    ImGui::EndCombo();
  }
  record_item(ui, "device");
}

// Loading a recording: its format (or auto) and, natively, a path; in the browser a file
// picker (one CSV, or a sunsided folder's imu_raw.csv and mag_raw.csv together).
void recording_section(lab::Lab& lab, UiState& ui) {
  const bool open = ImGui::CollapsingHeader(tl("Recording"));
  record_item(ui, "Recording");
  if (!open) return;
  ImGui::TextWrapped("%s", tr("Replay a sensor log through the same filter and panels, ground truth overlaid when the log has it."));
  ImGui::SetNextItemWidth(value_width());
  if (ImGui::BeginCombo("##format", ui.recording_format.c_str())) {
    for (const char* f : kFormats)
      if (selectable(ui, f, ui.recording_format == f)) ui.recording_format = f;
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  ImGui::TextUnformatted(tr("format"));
  device_picker(lab, ui);
  if (ui.browser_files) {
    if (ImGui::Button(tl("Open recording..."))) ui.file_requests.open_recording = true;
    record_item(ui, "Open recording...");
    ImGui::TextDisabled("%s", tr("or drop the CSV on the page"));
    // The recordings this site carries, fetched when asked for.
    SiteRecordings& site = ui.site;
    if (!site.names.empty()) {
      ImGui::Separator();
      ImGui::TextUnformatted(tr("Recordings on this site:"));
      site.picked = std::clamp(site.picked, 0, static_cast<int>(site.names.size()) - 1);
      ImGui::SetNextItemWidth(-1.0f);
      if (ImGui::BeginCombo("##site recording", site.names[static_cast<std::size_t>(site.picked)].c_str())) {
        for (std::size_t i = 0; i < site.names.size(); ++i) {
          if (selectable(ui, site.names[i].c_str(), static_cast<int>(i) == site.picked)) site.picked = static_cast<int>(i);
          record_item(ui, ("site recording " + site.names[i]).c_str());
        }
        ImGui::EndCombo();
      }
      record_item(ui, "site recording");
      if (!site.fetching.empty()) {
        fetch_progress(ui);
      } else {
        if (ImGui::Button(tl("Open from this site"))) site.request = site.names[static_cast<std::size_t>(site.picked)];
        record_item(ui, "Open from this site");
      }
    }
  } else {
    char buf[1024];
    std::snprintf(buf, sizeof buf, "%s", ui.recording_path.c_str());
    ImGui::SetNextItemWidth(-1.0f);
    if (ImGui::InputTextWithHint("##recording path", tr("path to a CSV (or a sunsided folder)"), buf, sizeof buf))
      ui.recording_path = buf;
    if (ImGui::Button(tl("Replay"))) lab.load_recording(ui.recording_path, ui.recording_format);
    record_item(ui, "Replay");
    ImGui::TextDisabled("%s", tr("or drop the CSV (or folder) on the window"));
  }
  ImGui::TextDisabled("%s", tr("formats: README, Recordings"));
}

// While a recording replays: what it is, the replay's settings (applied by replaying again)
// and the way back to the simulation.
void replay_section(lab::Lab& lab, UiState& ui) {
  const lab::RecordingRun& run = *lab.recording();
  const Recording& rec = run.recording();
  ImGui::TextColored(to_vec4(colour::kLive), "%s", tr("Replaying a recording"));
  ImGui::TextWrapped("%s", rec.source.c_str());
  ImGui::TextDisabled(tr("%s: %zu gyro, %zu magnetometer samples, %s"), rec.format.c_str(), rec.imu.size(), rec.mag.size(),
                      rec.truth.empty() ? tr("no reference") : tr("with reference attitude"));
  if (ImGui::Button(tl("Back to the simulation"))) {
    lab.close_recording();
    return;
  }
  record_item(ui, "Back to the simulation");
  ReplaySettings& rs = lab.replay_settings();
  bool changed = false;
  device_picker(lab, ui);
  if (!lab.replaying()) return;
  if (ImGui::CollapsingHeader(tl("Replay settings"), ImGuiTreeNodeFlags_DefaultOpen)) {
    const double lo = std::floor(run.recording().imu.empty() ? 0.0 : run.recording().imu.front().t_s);
    const double hi = std::ceil(run.recording().imu.empty() ? 1.0 : run.recording().imu.back().t_s);
    double from = std::clamp(rs.t_from_s, lo, hi), to = std::clamp(rs.t_to_s, lo, hi);
    if (slider(ui, "from", from, lo, hi, "%.1f s", Apply::kRestart, false, tr("start of the replay window"))) {
      rs.t_from_s = from;
      changed = true;
    }
    if (slider(ui, "to", to, lo, hi, "%.1f s", Apply::kRestart, false, tr("end of the replay window"))) {
      rs.t_to_s = to;
      changed = true;
    }
    changed |= slider(ui, "settle", rs.settle_s, 0.0, std::max(1.0, hi - lo), "%.0f s", Apply::kRestart, false,
                      tr("errors are scored from the window's start plus this"));
    int bias = rs.gyro_bias.mode == GyroBiasMode::kNone ? 0 : 1;
    if (ImGui::RadioButton(tl("gyro bias: none"), &bias, 0)) changed = true;
    same_line_if_fits("from a rest period");
    if (ImGui::RadioButton(tl("from a rest period"), &bias, 1)) changed = true;
    rs.gyro_bias.mode = bias == 0 ? GyroBiasMode::kNone : GyroBiasMode::kDetect;
    ImGui::BeginDisabled(rs.gyro_bias.mode == GyroBiasMode::kNone);
    changed |= checkbox(ui, "track the bias at every rest", rs.gyro_bias.track_rest, Apply::kRestart,
                        tr("re-estimate the gyro bias whenever the last 2 s are at rest (gyro, accelerometer and "
                        "magnetometer steady), not only at the first rest: a small Kalman update per rest window, "
                        "so a long recording with breaks does not drift"));
    changed |= checkbox(ui, "gyro noise from the rest", rs.noise_from_rest, Apply::kRestart,
                        tr("the filter's gyro noise (its Q and the observability floor) is the one measured over the "
                        "rest the bias comes from, not the setting's"));
    ImGui::EndDisabled();
    changed |= checkbox(ui, "|T| = B aid", rs.filter.field_aid.enabled, Apply::kRestart,
                        tr("the filter also knows the field magnitude B of the place below"));
    changed |= checkbox(ui, "estimate the magnetometer's lag", rs.magnetometer_delay.estimate, Apply::kRestart,
                        tr("a reading lags the gyro (the sensor's own filter, the bus): the lag that best fits dm/dt = -w x "
                        "(m - dT) over the recording, and every reading taken at its stamp minus it. A lag of 12 ms at "
                        "200 deg/s is a field error of 2 uT, which the filter would take for a hard iron."));
    changed |= slider(ui, "field variation", rs.filter.field_variation_uT, 0.0, 10.0, "%.1f uT", Apply::kRestart,
                      false,
                      tr("how much the field differs between the places the device moves through (indoors: steel, "
                      "wiring). With the soft iron the device's profile leaves, it is the error no averaging removes: a "
                      "turn shows the split of T and dT only to this error over the turn's size."));
    changed |= slider(ui, "split resolution", rs.observability.resolution_uT, 0.1, 20.0, "%.1f uT", Apply::kRestart, false,
                      tr("a direction of the split is learnt from the recent turns when they pin it to this despite the "
                      "errors no averaging removes, or better than the filter knows it now"));
  }
  if (ImGui::CollapsingHeader(tl("Earth field at the recording site"), ImGuiTreeNodeFlags_DefaultOpen)) {
    changed |= checkbox(ui, "the site's field is known", rs.earth_field_known, Apply::kRestart,
                        tr("the numbers below are the site's (measured, or the model at the place), not a default: a "
                        "calibration claim is tested against the first reading's magnitude and dip"));
    changed |= earth_section(ui, rs.earth_field, run.settings().earth_field);
  }
  const GyroBiasReport& b = run.gyro_bias();
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  if (b.found)
    ImGui::TextWrapped(tr("gyro bias removed: (%.2f, %.2f, %.2f) deg/s from rest %.1f-%.1f s"), deg(b.bias_rad_s.x()),
                       deg(b.bias_rad_s.y()), deg(b.bias_rad_s.z()), b.from_s, b.to_s);
  else
    ImGui::TextWrapped(tr("gyro bias: %s"), b.note.empty() ? tr("none removed") : b.note.c_str());
  const MagDelayEstimate& d = run.magnetometer_delay();
  if (d.found)
    ImGui::TextWrapped(tr("magnetometer lag: %.1f ms, estimated (%zu readings in fast turns)"), 1e3 * d.delay_s, d.samples);
  else if (d.delay_s != 0.0)
    ImGui::TextWrapped(tr("magnetometer lag: %.1f ms, given"), 1e3 * d.delay_s);
  else if (rs.magnetometer_delay.estimate)
    ImGui::TextWrapped(tr("magnetometer lag: none (%s)"), d.note.c_str());
  if (b.rest_updates > 0)
    ImGui::TextWrapped(tr("tracked at %d rest windows (the last ending %.1f s): (%.3f, %.3f, %.3f) +- %.4f deg/s now"),
                       b.rest_updates, b.last_rest_to_s, deg(b.bias_end_rad_s.x()), deg(b.bias_end_rad_s.y()),
                       deg(b.bias_end_rad_s.z()), deg(b.bias_sigma_end_rad_s));
  ImGui::PopStyleColor();
  if (ImGui::CollapsingHeader(tl("Filter##replay"), ImGuiTreeNodeFlags_DefaultOpen)) {
    wrapped_coloured(ImGui::GetColorU32(ImGuiCol_TextDisabled),
                     format(tr("the sensor model of the device profile %s (the file's layout, %s, only says how to read it)"),
                            lab.device().c_str(), rec.format.c_str())
                         .c_str());
    const double rest_noise = rs.noise_from_rest && b.found ? run.settings().filter.gyro_model.noise_deg_s : 0.0;
    changed |= filter_model_section(ui, rs.filter, false, rest_noise);
  }
  if (ImGui::CollapsingHeader(tl("Gravity channel##replay"), ImGuiTreeNodeFlags_DefaultOpen)) {
    GravityFilterSettings& g = rs.gravity_filter;
    changed |= slider(ui, "accel sigma", g.r_m_s2, 0.01, 5.0, "%.2f m/s2", Apply::kRestart, true,
                      tr("R = r^2 E: the accelerometer's noise and the small manoeuvres the filter takes as noise"));
    changed |= time_constant_toggle(
        ui, tk("low-pass the accelerometer in nav"),
        tr("the reading is gravity plus the body's own acceleration; low-passed in the gyro-propagated "
           "(nearly inertial) frame, gravity passes and the acceleration of a held or carried device, whose "
           "velocity stays bounded, averages out (with the update's own smoothing: a second-order low-pass, "
           "as VQF's). Off: every reading is taken as gravity plus noise."),
        tk("low-pass tau"), g.accel_lowpass_s, 1.0, 0.05, 10.0,
        tr("time constant of the low-pass in the nav frame: longer removes slower accelerations and lets "
           "more of the gyro's drift in"));
    changed |= time_constant_toggle(
        ui, tk("report the low-passed tilt"),
        tr("the tilt shown and scored is that of the accelerometer low-passed (second order) in the gyro "
           "frame, as VQF's; G still levels the field, and the attitude is tilted onto that down direction "
           "about a horizontal axis, so the heading is kept. Off: the tilt is G's."),
        tk("tilt low-pass tau"), g.tilt_lowpass_s, 2.5, 0.1, 20.0,
        tr("time constant of the reported tilt's low-pass: longer removes slower accelerations and lets "
           "more of the gyro's drift in"));
    changed |= checkbox(ui, "R grows with linear acceleration", g.accel_adaptive, Apply::kRestart,
                        tr("the reading is gravity plus the body's own acceleration: R grows by what the reading shows "
                        "of it beyond 3 r (| |a| - g | and the innovation across gravity), held and decaying, so pushes, "
                        "taps and vibration are not taken for gravity. The tilt then leans on the gyro: on BROAD it "
                        "helps fast translation, and hurts fast rotation, where the gyro's own errors take over."));
    ImGui::BeginDisabled(!g.accel_adaptive);
    changed |= slider(ui, "accel release", g.accel_release_s, 0.01, 10.0, "%.2f s", Apply::kRestart, true,
                      tr("how long the size of a seen acceleration is remembered (it decays with this time constant)"));
    changed |= slider(ui, "accel correlation", g.accel_correlation_s, 0.0, 1.0, "%.3f s", Apply::kRestart, false,
                      tr("samples of one push count as one per this time: its variance is weighted max(1, 2 tau / dt) "
                      "(0: every sample counts alone)"));
    ImGui::EndDisabled();
  }
  if (changed) lab.reload_recording();
}

}  // namespace

void draw_run_buttons(lab::Lab& lab, UiState& ui) {
  const bool playing = lab.playing();
  if (ImGui::Button(playing ? tl("Pause##play") : tl("Play##play"), ImVec2(ImGui::GetFontSize() * 4.0f, 0))) lab.toggle_playing();
  record_item(ui, "play");
  ImGui::SameLine();
  if (ImGui::Button(tl("Step"))) lab.step_once();
  record_item(ui, "step");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tr("One sample (pauses). Shortcut: S or Right arrow"));
  ImGui::SameLine();
  if (ImGui::Button(tl("Reset"))) lab.restart();
  record_item(ui, "reset");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tr("Back to t = 0 with the same settings and seed. Shortcut: R"));
  ImGui::SameLine();
  const double span = std::max(1e-9, lab.end_s() - lab.begin_s());
  const float frac = lab.done() ? 1.0f : static_cast<float>(std::clamp((lab.time_s() - lab.begin_s()) / span, 0.0, 1.0));
  char prog[64];
  std::snprintf(prog, sizeof prog, "%.1f / %.0f s", lab.time_s(), lab.end_s());
  ImGui::ProgressBar(frac, ImVec2(-1.0f, 0), prog);
}

void draw_controls(lab::Lab& lab, UiState& ui) {
  Scenario& s = lab.edited();
  bool changed = false;

  // Presets and files.
  const auto& presets = lab::embedded_presets();
  const std::string current = lab.preset_name().empty() ? std::string(tr("(edited)")) : lab.preset_name();
  ImGui::SetNextItemWidth(-1.0f);
  if (ImGui::BeginCombo("##preset", format(tr("preset: %s"), current.c_str()).c_str())) {
    for (const auto& p : presets) {
      const bool selected = lab.preset_name() == p.name;
      if (selectable(ui, p.name, selected)) lab.load_preset(p.name);
    }
    ImGui::EndCombo();
  }
  record_item(ui, "preset");
  if (!lab.replaying() && !lab.running().description.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    ImGui::TextWrapped("%s", preset_description(lab.running(), ui_language()).c_str());
    ImGui::PopStyleColor();
  }

  // Run control.
  if (!ui.narrow) draw_run_buttons(lab, ui);
  double speed = lab.speed();
  ImGui::SetNextItemWidth(value_width());
  const double smin = lab.settings().min_speed, smax = lab.settings().max_speed;
  if (ImGui::SliderScalar("##speed", ImGuiDataType_Double, &speed, &smin, &smax, "%.1fx", ImGuiSliderFlags_Logarithmic))
    lab.set_speed(speed);
  record_item(ui, "speed");
  record_touch(ui, TouchKind::kSlider, "speed", speed);
  if (take_typed_value(ui, "speed", speed, smin, smax)) lab.set_speed(speed);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tr("Simulated seconds per wall-clock second. Shortcuts: + and -"));
  ImGui::SameLine();
  ImGui::TextUnformatted(tr("speed"));

  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted(tr("Marks:"));
  apply_tag(Apply::kLive);
  ImGui::SameLine(0, 2);
  ImGui::TextDisabled("%s", tr("live"));
  apply_tag(Apply::kRestart);
  ImGui::SameLine(0, 2);
  ImGui::TextDisabled("%s", tr("restarts"));
  apply_tag(Apply::kAtReset);
  ImGui::SameLine(0, 2);
  ImGui::TextDisabled("%s", tr("at Reset"));
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("%s", ui.touch_ui ? tr("hold a finger on a mark for what it means") : tr("hover a mark for what it means"));

  // The settings scroll under the run controls; on a narrow screen, whose panel is short
  // when held on its side, the whole panel scrolls instead.
  const bool child = !ui.narrow;
  if (child) ImGui::BeginChild("settings", ImVec2(0, 0), false);
  if (ui.item_rects) {  // the scrolling region: a widget outside it is clipped (tests scroll into it)
    const ImVec2 p = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
    (*ui.item_rects)["settings panel"] = ItemRect{p.x, p.y, p.x + size.x, p.y + size.y};
  }
  if (lab.live()) {
    live_run_section(lab, ui);
    ImGui::EndChild();
    return;
  }
  if (lab.replaying()) {
    replay_section(lab, ui);
    if (child) ImGui::EndChild();
    return;
  }
  open_if_highlighted(ui, "Run");
  if (ImGui::CollapsingHeader(tl("Run"), ImGuiTreeNodeFlags_DefaultOpen)) {
    changed |= slider(ui, "duration", s.duration_s, 5.0, 300.0, "%.0f s", Apply::kRestart);
    int seed = static_cast<int>(s.seed % 100000);
    if (slider_int(ui, "seed", seed, 0, 99999, Apply::kRestart, tr("random seed of the sensor noise"))) {
      s.seed = static_cast<std::uint64_t>(seed);
      changed = true;
    }
  }
  open_if_highlighted(ui, "Hard and soft iron");
  if (ImGui::CollapsingHeader(tl("Hard and soft iron"), ImGuiTreeNodeFlags_DefaultOpen)) {
    changed |= vec3_sliders(ui, "hard iron", s.magnetometer.hard_iron_uT, -100.0, 100.0, "%.1f uT", Apply::kLive,
                            tr("the vehicle's own constant field dT in body axes (FRD)"));
    if (ImGui::TreeNode(tl("soft iron W (rows)"))) {
      for (int r = 0; r < 3; ++r) {
        ImGui::PushID(r);
        float row[3] = {static_cast<float>(s.magnetometer.soft_iron(r, 0)), static_cast<float>(s.magnetometer.soft_iron(r, 1)),
                        static_cast<float>(s.magnetometer.soft_iron(r, 2))};
        ImGui::SetNextItemWidth(value_width());
        if (ImGui::DragFloat3("##row", row, 0.002f, -2.0f, 2.0f, "%.3f")) {
          for (int c = 0; c < 3; ++c) s.magnetometer.soft_iron(r, c) = row[c];
          changed = true;
        }
        record_touch(ui, TouchKind::kHorizontal);
        apply_tag(Apply::kLive);
        ImGui::PopID();
      }
      if (small_button(ui, tl("identity (no soft iron)"))) {
        s.magnetometer.soft_iron = Mat3::Identity();
        changed = true;
      }
      ImGui::TextDisabled("%s", tr("The filter does not model soft iron:\nwatch what it does to the estimate."));
      ImGui::TreePop();
    }
  }
  open_if_highlighted(ui, "Motion");
  if (ImGui::CollapsingHeader(tl("Motion"), ImGuiTreeNodeFlags_DefaultOpen)) changed |= motion_section(ui, s.motion);
  open_if_highlighted(ui, "Sensor noise");
  if (ImGui::CollapsingHeader(tl("Sensor noise"))) {
    changed |= slider(ui, "mag noise", s.magnetometer.noise_uT, 0.0, 5.0, "%.2f uT", Apply::kLive,
                      tr("magnetometer white noise sigma per axis"));
    changed |= slider(ui, "gyro noise", s.gyro.noise_deg_s, 0.0, 2.0, "%.3f deg/s", Apply::kLive,
                      tr("gyro white noise sigma per sample"));
    changed |= vec3_sliders(ui, "gyro bias", s.gyro.bias_deg_s, -5.0, 5.0, "%.2f deg/s", Apply::kLive,
                            tr("constant gyro bias; the paper's filter does not estimate it"));
    changed |= slider(ui, "bias walk", s.gyro.bias_walk_deg_s_sqrt_s, 0.0, 0.5, "%.3f deg/s/rt s", Apply::kLive, false,
                      tr("the true bias wanders by this per square root of a second"));
    Vec3 sf = s.gyro.scale_factor_error * 100.0;
    if (vec3_sliders(ui, "gyro scale", sf, -5.0, 5.0, "%.2f %%", Apply::kLive,
                     tr("true scale-factor error per axis (1 % reads a turn 1 % too far)"))) {
      s.gyro.scale_factor_error = sf / 100.0;
      changed = true;
    }
    ImGui::TextDisabled("%s", tr("cross-axis coupling: JSON only (gyro.misalignment)"));
    changed |= slider(ui, "accel noise", s.accelerometer.noise_m_s2, 0.0, 2.0, "%.2f m/s2", Apply::kLive);
    changed |= slider(ui, "gyro rate", s.gyro.rate_hz, 10.0, 1000.0, "%.0f Hz", Apply::kRestart, true,
                      tr("gyro sample rate = filter step rate"));
    changed |= slider(ui, "mag rate", s.magnetometer.rate_hz, 1.0, s.gyro.rate_hz, "%.0f Hz", Apply::kRestart, true);
  }
  open_if_highlighted(ui, "Earth field");
  const bool earth_open = ImGui::CollapsingHeader(tl("Earth field"));
  record_item(ui, "Earth field");
  if (earth_open) changed |= earth_section(ui, s.earth_field, lab.running().earth_field);
  open_if_highlighted(ui, "Filter");
  if (ImGui::CollapsingHeader(tl("Filter"), ImGuiTreeNodeFlags_DefaultOpen)) {
    MagFilterSettings& f = s.filter;
    int prop = f.propagation == Propagation::kExact ? 0 : 1;
    if (ImGui::RadioButton(tl("exact Phi"), &prop, 0)) changed = true;
    ImGui::SameLine();
    if (ImGui::RadioButton(tl("first order (paper)"), &prop, 1)) changed = true;
    record_item(ui, "propagation");
    apply_tag(Apply::kLive);
    f.propagation = prop == 0 ? Propagation::kExact : Propagation::kFirstOrder;
    changed |= filter_model_section(ui, f, true);
    changed |= slider(ui, "R (sigma)", f.r_uT, 0.01, 10.0, "%.3f uT", Apply::kLive, true,
                      tr("R = sigma^2 E: the magnetometer noise the filter assumes"));
    if (small_button(ui, tl("Tune Q and R..."))) {
      ui.right_tab = RightTab::kTuning;
      ui.tab_request = true;
    }
    record_item(ui, "tune button");
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("%s", tr("The paper's procedures: q by the Fig. 3 Monte Carlo, R by the three-sigma rule (the Tuning tab)"));
    changed |= slider(ui, "P0 range", f.p0_range_uT, 1.0, 2000.0, "%.0f uT", Apply::kRestart, true,
                      tr("P0 = range^2 E with x0 = 0"));
    changed |= checkbox(ui, "|T| = B aid", f.field_aid.enabled, Apply::kLive,
                        tr("magnetic-map aid: the filter also knows the field magnitude B here"));
    if (f.field_aid.enabled) {
      changed |= slider(ui, "aid sigma", f.field_aid.sigma_uT, 0.01, 10.0, "%.2f uT", Apply::kLive, true);
      changed |= slider(ui, "map error", f.field_aid.map_error_uT, -10.0, 10.0, "%.1f uT", Apply::kLive, false,
                        tr("the map's B minus the true B"));
    }
    changed |= slider(ui, "fallback at", f.heading_fallback_sigma_deg, 0.1, 20.0, "%.1f deg", Apply::kLive, true,
                      tr("the fused heading uses the filter while its own 1-sigma is below this"));
  }
  if (ui.browser_files && ImGui::CollapsingHeader(tl("File and link"), ImGuiTreeNodeFlags_DefaultOpen)) {
    if (ImGui::Button(tl("Copy link"))) ui.file_requests.copy_link = true;
    record_item(ui, "Copy link");
    help_marker(tr("the page's address carries this scenario: send it and it opens the same case"));
    ImGui::SameLine();
    if (ImGui::Button(tl("Download JSON"))) ui.file_requests.download = true;
    record_item(ui, "Download JSON");
    ImGui::SameLine();
    if (ImGui::Button(tl("Open JSON..."))) ui.file_requests.open_picker = true;
    record_item(ui, "Open JSON...");
    ImGui::TextDisabled("%s", tr("Ctrl+O / Ctrl+S; or drop a .json on the page"));
  } else if (!ui.browser_files && ImGui::CollapsingHeader(tl("File"))) {
    char buf[512];
    std::snprintf(buf, sizeof buf, "%s", ui.file_path.c_str());
    ImGui::SetNextItemWidth(-1.0f);
    if (ImGui::InputText("##path", buf, sizeof buf)) ui.file_path = buf;
    if (ImGui::Button(tl("Load JSON"))) lab.load_file(ui.file_path);
    ImGui::SameLine();
    if (ImGui::Button(tl("Save JSON"))) lab.save_file(ui.file_path);
    ImGui::TextDisabled("%s", tr("Ctrl+O / Ctrl+S; or drop a .json on the window"));
  }
  recording_section(lab, ui);
  live_connect_section(lab, ui);
  if (child) ImGui::EndChild();

  if (changed) lab.edited_changed();
}

}  // namespace magcone::gui
