// The live device in the Controls panel and the Lesson tab (panel_live.hpp).
#include "panel_live.hpp"

#include <algorithm>
#include <cstdio>
#include <string>

#include "magcone/io/calibration_io.hpp"
#include "widgets.hpp"

namespace magcone::gui {

namespace {

// The skip reasons' names (line_protocol.hpp's skip_reason_name) in words.
const char* reason_label(io::SkipReason r) {
  switch (r) {
    case io::SkipReason::kUnparsable: return tr("not a number");
    case io::SkipReason::kFieldCount: return tr("wrong number of fields");
    case io::SkipReason::kNotFinite: return tr("nan or inf");
    case io::SkipReason::kOutOfRange: return tr("out of range");
    case io::SkipReason::kTooLong: return tr("too long");
    case io::SkipReason::kGarbled: return tr("garbled bytes");
    case io::SkipReason::kTimeOrder: return tr("time going back");
    case io::SkipReason::kIncomplete: return tr("cut off at the end");
  }
  return "?";
}

void text_field(const char* id, const char* hint, std::string& value) {
  char buf[1024];
  std::snprintf(buf, sizeof buf, "%s", value.c_str());
  ImGui::SetNextItemWidth(-1.0f);
  if (ImGui::InputTextWithHint(id, hint, buf, sizeof buf)) value = buf;
}

void list_ports(lab::Lab& lab, LiveUi& live) {
  live.listed = true;
  live.port_paths.clear();
  live.port_labels.clear();
  live.ports_error.clear();
  for (const lab::LivePort& p : lab.live_connector()->list_ports(live.ports_error)) {
    live.port_paths.push_back(p.path);
    live.port_labels.push_back(p.description.empty() ? p.path : p.path + "  " + p.description);
  }
  live.port = std::clamp(live.port, 0, std::max(0, static_cast<int>(live.port_paths.size()) - 1));
}

void lines_table(const io::LineStats& st) {
  ImGui::TextWrapped(tr("lines: %zu samples, %zu skipped, %zu other text, %zu gaps"), st.samples, st.skipped_total(),
                     st.text_lines + st.other_protocol, st.gaps);
  if (st.skipped_total() == 0) return;
  if (ImGui::BeginTable("skipped", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
    for (std::size_t r = 0; r < io::kSkipReasonCount; ++r) {
      if (!st.skipped[r]) continue;
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(reason_label(static_cast<io::SkipReason>(r)));
      ImGui::TableNextColumn();
      ImGui::Text("%zu", st.skipped[r]);
    }
    ImGui::EndTable();
  }
}

void calibration_section(lab::Lab& lab, UiState& ui, const lab::LiveRun& live) {
  if (!ImGui::CollapsingHeader(tl("Calibration for the device"), ImGuiTreeNodeFlags_DefaultOpen)) return;
  const io::CalibrationVerdict v = lab.calibration_verdict();
  if (!live.started()) {
    ImGui::TextDisabled("%s", tr("once the filter runs"));
    return;
  }
  if (v.resolved)
    wrapped_coloured(colour::kLive, format(tr("the split is resolved: rank 6, hard iron 3-sigma %.2f uT <= %.2f uT"),
                                           v.worst_3sigma_uT, v.bound_uT).c_str());
  else
    wrapped_coloured(colour::kRestart, format(tr("not resolved yet: rank %d (%s), hard iron 3-sigma %.2f uT (needs rank 6 "
                                                 "and at most %.2f uT): turn the device every way"),
                                              v.rank, case_label(v.observability_case), v.worst_3sigma_uT, v.bound_uT).c_str());
  const MagFilter& m = lab.estimator().mag();
  const Vec3 b = m.hard_iron_body_uT(), s3 = m.hard_iron_3sigma_uT();
  ImGui::Text(tr("hard iron (body) %.2f %.2f %.2f uT"), b.x(), b.y(), b.z());
  ImGui::Text(tr("3-sigma %.2f %.2f %.2f uT"), s3.x(), s3.y(), s3.z());
  checkbox(ui, "with the ellipsoid fit's soft iron", ui.live.soft_iron, Apply::kLive,
           tr("also the soft iron W of the ellipsoid fit over every reading so far (MotionCal's own model); else "
              "only the filter's hard iron, the soft iron left as identity"));
  ImGui::BeginDisabled(!v.resolved || !live.source_open());
  if (ImGui::Button(tl("Send to the device"))) lab.send_calibration(ui.live.soft_iron);
  record_item(ui, "Send to the device");
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("%s", tr("MotionCal's calibration packet (68 bytes, CRC-16) in the board's axes: a MotionCal sketch "
                               "stores it and echoes it in Cal1:/Cal2: lines"));
  const MagFilterSettings& fs = m.settings();
  if (fs.soft_iron_sigma > 0.0 && !fs.soft_iron_consider && !fs.soft_iron_estimate)
    ImGui::TextWrapped(tr("The device's soft iron (%.1f %% per entry, its profile) is taken as white noise: the 3-sigma "
                          "leaves out that it repeats in every reading and can be several times too small "
                          "(docs/soft-iron.md). \"Learn the soft iron\" (set before the run starts) finds it."),
                       100.0 * fs.soft_iron_sigma);
  if (const auto& sent = live.sent_calibration()) {
    if (sent->confirmed)
      wrapped_coloured(colour::kLive, format(tr("sent at %.1f s: the device's echo confirms it"), sent->t_s).c_str());
    else
      ImGui::TextWrapped(tr("sent at %.1f s: no echo of it yet (a MotionCal sketch answers with Cal1:/Cal2: lines)"), sent->t_s);
  }
  if (!ui.browser_files) {
    text_field("##calibration path", tr("calibration.json (its .h beside it)"), ui.live.calibration_path);
    ImGui::BeginDisabled(!v.resolved);
    if (ImGui::Button(tl("Export JSON and C header"))) {
      std::string header = ui.live.calibration_path;
      const std::size_t dot = header.rfind('.');
      header = (dot == std::string::npos || header.find('/', dot) != std::string::npos ? header : header.substr(0, dot)) + ".h";
      lab.export_calibration(ui.live.calibration_path, header, ui.live.soft_iron);
    }
    record_item(ui, "Export JSON and C header");
    ImGui::EndDisabled();
  }
}

}  // namespace

void live_connect_section(lab::Lab& lab, UiState& ui) {
  const bool open = ImGui::CollapsingHeader(tl("Live device"));
  record_item(ui, "Live device");
  if (!open) return;
  ImGui::TextWrapped("%s", tr("A board running a MotionCal sketch (Raw: lines over USB serial) in the same filter and "
                              "panels, live: hold it still, then turn it every way."));
  LiveUi& live = ui.live;
  if (!lab.live_connector()) {
    ImGui::TextDisabled("%s", tr("here: the Connect a device button at the 3D view's corner (Chrome or Edge)"));
  } else {
    if (!live.listed) list_ports(lab, live);
    ImGui::SetNextItemWidth(value_width());
    const char* shown = live.port_paths.empty() ? tr("no serial port found") : live.port_labels[live.port].c_str();
    if (ImGui::BeginCombo("##port", shown)) {
      for (std::size_t i = 0; i < live.port_paths.size(); ++i)
        if (ImGui::Selectable(live.port_labels[i].c_str(), static_cast<int>(i) == live.port)) live.port = static_cast<int>(i);
      ImGui::EndCombo();
    }
    record_item(ui, "port");
    ImGui::SameLine();
    if (ImGui::SmallButton(tl("Refresh"))) list_ports(lab, live);
    if (!live.ports_error.empty()) wrapped_coloured(colour::kWarn, live.ports_error.c_str());
    ImGui::SetNextItemWidth(value_width());
    ImGui::InputInt("##baud", &live.baud, 0, 0);
    live.baud = std::clamp(live.baud, 50, 10000000);
    ImGui::SameLine();
    ImGui::TextUnformatted(tr("baud"));
    ImGui::Checkbox(tl("record to"), &live.record);
    ImGui::BeginDisabled(!live.record);
    text_field("##record path", tr("live.csv (its .replay.json beside it)"), live.record_path);
    ImGui::EndDisabled();
    ImGui::BeginDisabled(live.port_paths.empty());
    if (ImGui::Button(tl("Connect")))
      lab.connect_port(live.port_paths[static_cast<std::size_t>(live.port)], live.baud, live.record ? live.record_path : "");
    record_item(ui, "Connect");
    ImGui::EndDisabled();
  }
  ImGui::TextDisabled("%s", tr("a phone: phyphox's magcone experiment (QR code in the README), its export opened above"));
}

void live_run_section(lab::Lab& lab, UiState& ui) {
  const lab::LiveRun& live = *lab.live_run();
  ImGui::TextColored(to_vec4(colour::kLive), "%s", tr("Live device"));
  ImGui::TextWrapped("%s", live.source_name().c_str());
  ImGui::TextDisabled(tr("%s lines, device profile %s"), io::line_protocol_choices().name_of(live.protocol()),
                      live.base_settings().device.c_str());
  const Recording& rec = live.recording();
  switch (live.phase()) {
    case lab::LivePhase::kWaiting:
      wrapped_coloured(colour::kRestart,
                       format(tr("waiting for a rest: hold the device still for 2 s (%.1f s of data; without one the run "
                                 "starts at %.0f s)"),
                              live.data_span_s(), live.settings().rest_wait_s).c_str());
      break;
    case lab::LivePhase::kRunning:
      ImGui::TextWrapped(tr("running: %.1f s, %zu samples"), live.data_span_s(), rec.imu.size());
      break;
    case lab::LivePhase::kEnded:
      wrapped_coloured(live.ended_by_device() ? colour::kWarn : colour::kLive,
                       format(tr("ended (%s): %zu samples kept"), live.end_message().c_str(), rec.imu.size()).c_str());
      break;
  }
  if (const lab::RecordingRun* run = live.run()) {
    const GyroBiasReport& b = run->gyro_bias();
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    if (b.found)
      ImGui::TextWrapped(tr("gyro bias removed: (%.2f, %.2f, %.2f) deg/s from rest %.1f-%.1f s"), deg(b.bias_rad_s.x()),
                         deg(b.bias_rad_s.y()), deg(b.bias_rad_s.z()), b.from_s, b.to_s);
    else
      ImGui::TextWrapped("%s", tr("no rest period: the gyro bias is not removed (the device profile's turn-on bias in the model)"));
    ImGui::TextWrapped(tr("R %.3f uT, gyro noise %.3f deg/s, magnetometer lag %.1f ms (given)"), run->settings().filter.r_uT,
                       run->settings().filter.gyro_model.noise_deg_s, 1e3 * run->magnetometer_delay().delay_s);
    ImGui::PopStyleColor();
  }
  // Raw readings (a MotionCal sketch's counts) carry the sensor's own soft iron; the choice
  // is the run's, made before it starts so that its recording replays the same.
  bool learn = live.started() ? live.effective_settings().filter.soft_iron_estimate
                              : live.base_settings().filter.soft_iron_estimate;
  ImGui::BeginDisabled(live.started());
  if (checkbox(ui, "learn the soft iron", learn, Apply::kAtReset,
               tr("raw readings (a MotionCal sketch's counts, a breakout never calibrated) carry the sensor's own soft "
                  "iron: the filter learns it with T and dT, and the hard iron's 3-sigma holds (off: white noise on each "
                  "reading, over-confident on such a device). Chosen before the run starts; the device profile's "
                  "soft_iron_calibrated decides otherwise.")))
    lab.set_live_soft_iron_learnt(learn);
  ImGui::EndDisabled();
  lines_table(live.line_stats());
  if (!live.record_path().empty())
    ImGui::TextWrapped(tr("recorded to %s (%zu rows), its settings in %s"), live.record_path().c_str(), live.recorded_rows(),
                       lab::LiveRun::sidecar_path(live.record_path()).c_str());
  else
    ImGui::TextDisabled("%s", tr("not recorded to a file"));
  if (!live.record_error().empty()) wrapped_coloured(colour::kWarn, live.record_error().c_str());
  if (live.phase() != lab::LivePhase::kEnded) {
    if (ImGui::Button(tl("Stop"))) lab.stop_live();
    record_item(ui, "Stop");
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("%s", tr("end the session: the recording is kept, the port stays open for the calibration"));
    ImGui::SameLine();
  }
  if (ImGui::Button(tl("Close the device"))) {
    lab.close_live();
    return;
  }
  record_item(ui, "Close the device");
  ImGui::TextDisabled("%s", tr("Pause holds the panels; the samples are still recorded and the run catches up on Play."));
  calibration_section(lab, ui, live);
}

void draw_live_lesson(const lab::Lab& lab, UiState&) {
  const lab::LiveRun& live = *lab.live_run();
  ImGui::Text(tr("Your device, live: %s"), live.source_name().c_str());
  ImGui::TextWrapped("%s", tr("1. Hold it still for 2 s: the gyro bias and the noise are measured there."));
  ImGui::TextWrapped("%s", tr("2. Turn it slowly every way, not about one axis only: the cone narrows, the rank climbs "
                              "to 6 (Observability), the hard iron settles inside its 3-sigma band (Plots)."));
  ImGui::TextWrapped("%s", tr("3. Once the split is resolved, send the calibration to the board (Controls)."));
  ImGui::Spacing();
  const lab::RecordingRun* run = live.run();
  if (!run) {
    ImGui::TextDisabled("%s", tr("the filter starts after the rest"));
    return;
  }
  const ObservabilityResult& o = run->observability();
  ImGui::TextWrapped(tr("now: rank %d (%s)"), o.rank, case_label(o.observability_case));
  const MagFilter& m = run->estimator().mag();
  const Vec3 b = m.hard_iron_body_uT(), s3 = m.hard_iron_3sigma_uT();
  ImGui::TextWrapped(tr("hard iron %.2f %.2f %.2f uT, 3-sigma %.2f %.2f %.2f uT"), b.x(), b.y(), b.z(), s3.x(), s3.y(), s3.z());
  ImGui::TextWrapped(tr("heading from %s"), run->estimator().heading_source() == HeadingSource::kFilter
                                                ? tr("the filter")
                                                : tr("the uncompensated reading (the filter's sigma is too large)"));
  ImGui::TextDisabled("%s", tr("No reference attitude: no error plots, only what the filter knows of itself."));
}

}  // namespace magcone::gui
