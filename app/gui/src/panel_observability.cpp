// Observability panel: the latest window's singular values (log scale) against the
// threshold s_th, the rank with and without the |T| = B aid, the case in words and the
// unobservable directions (observability.hpp gives the model).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "magcone/gui/panels.hpp"
#include "widgets.hpp"

namespace magcone::gui {

namespace {

// "x", "-y", ... when v is (within 5 deg) a body axis, else "(0.71, 0.71, 0.00)".
std::string direction_words(const Vec3& v) {
  const Vec3 u = v.normalized();
  int i;
  u.cwiseAbs().maxCoeff(&i);
  static const char* names[3] = {"x", "y", "z"};
  if (std::abs(u[i]) > std::cos(rad(5.0))) return names[i];
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f)", u.x(), u.y(), u.z());
  return buf;
}

// The gyro-error floor: a direction counts only when the body turned about it by more than
// noise_factor times what the filter's gyro model could fake over the window, and what that
// is made of. With a consumer gyro the scale-factor and misalignment part grows with the
// turn, which is why a wobbling hand-held turn about one axis still reads single-axis.
void draw_spread_floor(const lab::Lab& lab, const ObservabilityResult& r) {
  if (!r.valid) return;
  const ObservabilitySettings& os = lab.replaying() ? lab.recording()->settings().observability : lab.running().observability;
  const SpreadFloor& f = r.floor;
  const double sum = f.noise_deg + f.bias_deg + f.scale_misalignment_deg;
  ImGui::Text(tr("Gyro-error floor: %.2f deg"), f.total_deg);
  help_marker(
      tr("A weak direction counts as observable only when the body turned about it by more than this floor: "
      "noise_factor times the rotation the gyro errors the filter assumes (filter.gyro_model) could fake over the "
      "window. White noise and the residual bias grow with the window's length; scale-factor and misalignment "
      "errors grow with the turn itself, so a long hand-held turn about one axis, whose wobble is a few degrees, "
      "reads single-axis with a consumer gyro."));
  ImGui::TextDisabled(tr("= %g x what the gyro model fakes:"), os.noise_factor);
  ImGui::TextDisabled(tr("  noise %.2f + bias %.2f deg over %.2f s"), f.noise_deg, f.bias_deg, f.window_span_s);
  ImGui::TextDisabled(tr("  + scale factor, misalignment %.2f deg"), f.scale_misalignment_deg);
  ImGui::TextDisabled(tr("    of the %.0f deg turned in the window"), r.turned_deg);
  if (sum < f.total_deg) ImGui::TextDisabled(tr("  (sum below the minimum turn, %.2f deg)"), os.min_spread_deg);
}

}  // namespace

std::string observability_sentence(const ObservabilityResult& r) {
  if (!r.valid) return tr("Waiting for the window to fill.");
  switch (r.observability_case) {
    case ObservabilityCase::kNoRotation:
      return tr("No rotation: only the sum T + dT is seen; neither the Earth field nor the hard iron can be told apart.");
    case ObservabilityCase::kSingleAxis: {
      if (r.unobservable_directions.empty()) return tr("Rotation about one axis.");
      const Vec3 v = r.unobservable_directions.front().segment<3>(state::kEarthField);
      const std::string d = direction_words(v);
      if (d.size() == 1)
        return format(tr("Rotation about one axis: only T_%s + dT_%s is seen along %s; the other components separate."),
                      d.c_str(), d.c_str(), d.c_str());
      return format(tr("Rotation about one axis %s: along it only the sum T + dT is seen; across it T and dT separate."),
                    d.c_str());
    }
    case ObservabilityCase::kChangingAxis:
      return tr("The rotation axis changes: every component of T and dT is observable.");
  }
  return "";
}

void draw_observability(const lab::Lab& lab, UiState& ui) {
  const ObservabilityResult& r = lab.observability();
  const bool aided = lab.field_aid_enabled();
  const float s = ui.scale();
  ImGui::Text(tr("Rank %d of 6"), r.rank);
  ImGui::SameLine();
  ImGui::TextColored(to_vec4(r.rank == 6 ? colour::kLive : colour::kRestart), "(%s)",
                     case_label(r.observability_case));
  if (aided) {
    ImGui::SameLine();
    ImGui::TextColored(to_vec4(colour::kFilter), tr("  with |T| = B aid: %d"), r.rank_aided);
  }
  ImGui::TextWrapped("%s", observability_sentence(r).c_str());
  if (aided && r.rank_aided > r.rank)
    wrapped_coloured(colour::kFilter, tr("The aid adds the field magnitude: the direction along T becomes observable."));
  // One short line each: ImGui wraps at a decimal point, which would split a number.
  ImGui::TextDisabled(tr("Window: %d instants over %.2f s"), r.window_samples, r.floor.window_span_s);
  ImGui::TextDisabled(tr("Threshold s_th = %.3g (%.2f deg of turn)"), r.threshold_sv, r.threshold_deg);
  draw_spread_floor(lab, r);

  // Singular values on a log axis, with the threshold line.
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const float width = ImGui::GetContentRegionAvail().x;
  const float height = std::max(90.0f * s, std::min(170.0f * s, ImGui::GetContentRegionAvail().y * 0.45f));
  ImGui::InvisibleButton("sv", ImVec2(width, height));
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float fs = ImGui::GetFontSize();
  const ImVec2 a0(p0.x + fs * 2.6f, p0.y + fs * 0.5f), a1(p0.x + width - 4, p0.y + height - fs * 1.3f);
  const float lmin = -4.0f, lmax = 0.5f;  // log10 range of s
  auto y_of = [&](double v) {
    const float l = std::clamp(static_cast<float>(std::log10(std::max(v, 1e-12))), lmin, lmax);
    return a1.y - (l - lmin) / (lmax - lmin) * (a1.y - a0.y);
  };
  for (int e = -4; e <= 0; ++e) {
    const float y = y_of(std::pow(10.0, e));
    dl->AddLine(ImVec2(a0.x, y), ImVec2(a1.x, y), IM_COL32(50, 54, 64, 255));
    char buf[16];
    std::snprintf(buf, sizeof buf, "1e%d", e);
    dl->AddText(ImVec2(p0.x + 2, y - 0.5f * fs), IM_COL32(160, 160, 170, 255), buf);
  }
  const int bars = aided ? 12 : 6;
  const float bw = (a1.x - a0.x) / static_cast<float>(bars + (aided ? 2 : 1));
  for (int i = 0; i < 6; ++i) {
    for (int a = 0; a < (aided ? 2 : 1); ++a) {
      const double v = a == 0 ? r.singular_values[i] : r.singular_values_aided[i];
      const bool ok = v >= r.threshold_sv;
      const float x = a0.x + bw * (0.5f + i * (aided ? 2.2f : 1.0f) + a);
      const ImU32 c = a == 0 ? (ok ? colour::kLive : colour::kWarn) : (ok ? colour::kFilter : colour::kWarn);
      dl->AddRectFilled(ImVec2(x + 2, y_of(v)), ImVec2(x + bw - 2, a1.y), with_alpha(c, a == 0 ? 230 : 150));
    }
    char buf[8];
    std::snprintf(buf, sizeof buf, "s%d", i + 1);
    const float x = a0.x + bw * (0.5f + i * (aided ? 2.2f : 1.0f));
    dl->AddText(ImVec2(x + 2, a1.y + 1), IM_COL32(180, 180, 190, 255), buf);
  }
  const float yt = y_of(r.threshold_sv);
  dl->AddLine(ImVec2(a0.x, yt), ImVec2(a1.x, yt), colour::kRestart, 1.5f * s);
  dl->AddText(ImVec2(a1.x - ImGui::CalcTextSize("s_th").x - 2, yt - fs), colour::kRestart, "s_th");

  ImGui::TextDisabled(tr("Bars: singular values of O/sqrt(N) = sqrt(1 +- c_i)%s."), aided ? tr("; lighter: with the aid") : "");
  if (ImGui::BeginTable("weak", 3, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingStretchSame)) {
    ImGui::TableSetupColumn(tr("weak dir."));
    ImGui::TableSetupColumn(tr("turn (deg)"));
    ImGui::TableSetupColumn(tr("resolution (uT)"));
    ImGui::TableHeadersRow();
    for (int i = 0; i < 3; ++i) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::Text("%d", i + 1);
      ImGui::TableNextColumn();
      ImGui::Text("%.2f", r.spread_deg[i]);
      ImGui::TableNextColumn();
      if (r.resolution_uT[i] > 1e4)
        ImGui::TextUnformatted(tr("none"));
      else
        ImGui::Text("%.3g", r.resolution_uT[i]);
    }
    ImGui::EndTable();
  }
  const auto& dirs = aided ? r.unobservable_directions_aided : r.unobservable_directions;
  if (!dirs.empty()) {
    ImGui::TextUnformatted(tr("Unobservable [T part; dT part] (body axes):"));
    for (const auto& d : dirs)
      ImGui::Text("[%5.2f %5.2f %5.2f ; %5.2f %5.2f %5.2f]", d[0], d[1], d[2], d[3], d[4], d[5]);
    ImGui::TextDisabled("%s", tr("Drawn as a dashed red line through the dT estimate."));
  }
}

}  // namespace magcone::gui
