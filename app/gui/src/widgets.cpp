// Widget helpers (widgets.hpp).
#include "widgets.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace magcone::gui {

void record_item(UiState& ui, const char* label) {
  // Every labelled widget passes here, so the lesson highlight needs no call of its own.
  if (!ui.highlight.empty() && ui.highlight == label) highlight_last_item(ui);
  if (!ui.item_rects) return;
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  (*ui.item_rects)[label] = ItemRect{a.x, a.y, b.x, b.y};
}

void highlight_last_item(UiState& ui) {
  const float pad = 2.0f * ui.scale();
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  // A pulse (about 1 Hz) draws the eye without hiding the widget's value.
  const float pulse = 0.5f + 0.5f * std::sin(6.2832f * static_cast<float>(ImGui::GetTime()));
  ImGui::GetWindowDrawList()->AddRect(ImVec2(a.x - pad, a.y - pad), ImVec2(b.x + pad, b.y + pad),
                                      with_alpha(colour::kHighlight, 150 + static_cast<int>(105 * pulse)), 3.0f, 0,
                                      2.0f * ui.scale());
  if (ui.highlight_reveal) {
    ImGui::SetScrollHereY(0.5f);
    ui.highlight_reveal = false;
  }
  if (ui.item_rects) (*ui.item_rects)["highlight"] = ItemRect{a.x, a.y, b.x, b.y};
}

void open_if_highlighted(const UiState& ui, const char* section) {
  if (ui.highlight_reveal && ui.highlight_section == section) ImGui::SetNextItemOpen(true);
}

void apply_tag(Apply a) {
  ImGui::SameLine(0.0f, ImGui::GetStyle().ItemInnerSpacing.x);
  const float fs = ImGui::GetFontSize();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const ImU32 c = a == Apply::kLive ? colour::kLive : colour::kRestart;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 centre(p.x + 0.3f * fs, p.y + 0.5f * ImGui::GetFrameHeight());
  if (a == Apply::kLive)
    dl->AddCircleFilled(centre, 0.22f * fs, c);
  else if (a == Apply::kAtReset)
    dl->AddCircle(centre, 0.2f * fs, c, 0, std::max(1.0f, 0.09f * fs));
  else
    dl->AddTriangleFilled(ImVec2(centre.x - 0.24f * fs, centre.y - 0.24f * fs),
                          ImVec2(centre.x + 0.24f * fs, centre.y), ImVec2(centre.x - 0.24f * fs, centre.y + 0.24f * fs), c);
  ImGui::Dummy(ImVec2(0.6f * fs, ImGui::GetFrameHeight()));
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(a == Apply::kLive      ? "live: applies on the fly, the run goes on"
                      : a == Apply::kAtReset ? "at Reset: kept now, used when the run starts again (Reset, R); the run goes on"
                                             : "restart: the run starts again from t = 0");
}

void same_line_if_fits(const char* next_label) {
  const ImGuiStyle& st = ImGui::GetStyle();
  const float need = ImGui::GetFrameHeight() + st.ItemInnerSpacing.x + ImGui::CalcTextSize(next_label, nullptr, true).x;
  const float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
  if (ImGui::GetItemRectMax().x + st.ItemSpacing.x + need <= right) ImGui::SameLine();
}

float value_width() { return ImGui::GetContentRegionAvail().x - ImGui::GetFontSize() * 8.2f; }

namespace {
void tip(const char* tooltip) {
  if (tooltip && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tooltip);
}

// The text before "##" (ImGui's convention for a label with a hidden suffix).
std::string shown(const char* label) {
  const std::string l = label;
  const auto k = l.find("##");
  return k == std::string::npos ? l : l.substr(0, k);
}

void trailing_label(Apply a, const char* label) {
  apply_tag(a);
  ImGui::SameLine(0.0f, ImGui::GetStyle().ItemInnerSpacing.x);
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted(shown(label).c_str());
}
}  // namespace

bool slider(UiState& ui, const char* label, double& v, double lo, double hi, const char* fmt, Apply a, bool log,
            const char* tooltip) {
  ImGui::PushID(label);
  ImGui::SetNextItemWidth(value_width());
  const ImGuiSliderFlags flags = log ? ImGuiSliderFlags_Logarithmic : ImGuiSliderFlags_None;
  const bool changed = ImGui::SliderScalar("##v", ImGuiDataType_Double, &v, &lo, &hi, fmt, flags);
  record_item(ui, label);
  tip(tooltip);
  ImGui::PopID();
  trailing_label(a, label);
  return changed;
}

bool slider_int(UiState& ui, const char* label, int& v, int lo, int hi, Apply a, const char* tooltip) {
  ImGui::PushID(label);
  ImGui::SetNextItemWidth(value_width());
  const bool changed = ImGui::SliderInt("##v", &v, lo, hi);
  record_item(ui, label);
  tip(tooltip);
  ImGui::PopID();
  trailing_label(a, label);
  return changed;
}

bool checkbox(UiState& ui, const char* label, bool& v, Apply a, const char* tooltip) {
  const bool changed = ImGui::Checkbox(label, &v);
  record_item(ui, label);
  tip(tooltip);
  apply_tag(a);
  return changed;
}

bool radio(UiState& ui, const char* label, int& v, int value, const char* tooltip) {
  const bool clicked = ImGui::RadioButton(label, &v, value);
  record_item(ui, label);
  tip(tooltip);
  return clicked;
}

void wrapped_coloured(ImU32 c, const char* text) {
  ImGui::PushStyleColor(ImGuiCol_Text, c);
  ImGui::TextWrapped("%s", text);
  ImGui::PopStyleColor();
}

void help_marker(const char* text) {
  ImGui::SameLine();
  ImGui::TextDisabled("(?)");
  if (ImGui::IsItemHovered()) {
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 30.0f);
    ImGui::TextUnformatted(text);
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
  }
}

}  // namespace magcone::gui
