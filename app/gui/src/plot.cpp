// Time plots (plot.hpp).
#include "plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace magcone::gui {

namespace {

// First index with t >= t0 (t is non-decreasing).
std::size_t lower_index(const lab::RingBuffer<float>& t, float t0) {
  std::size_t lo = 0, hi = t.size();
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (t[mid] < t0)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

double nice_step(double span, int target) {
  const double raw = span / std::max(1, target);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / p;
  return (m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0) * p;
}

struct Column {
  float lo = std::numeric_limits<float>::infinity();
  float hi = -std::numeric_limits<float>::infinity();
  bool any() const { return lo <= hi; }
  void add(float v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

}  // namespace

void draw_plot(const lab::History& h, const PlotSpec& spec, UiState& ui, ImVec2 size, float t_now_s) {
  const float s = ui.scale();
  ImGui::PushID(spec.title);
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("plot", size);
  const bool hovered = ImGui::IsItemHovered();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float fs = ImGui::GetFontSize();
  const ImVec2 p1(p0.x + size.x, p0.y + size.y);

  char title[128];
  std::snprintf(title, sizeof title, "%s [%s]", spec.title, spec.unit);
  dl->AddText(ImVec2(p0.x + 4 * s, p0.y + 2 * s), IM_COL32(230, 230, 230, 255), title);

  // Plot area, leaving room for the y labels and the time axis.
  const float left = fs * 3.2f, bottom = fs * 1.2f, top = fs * 1.3f;
  const ImVec2 a0(p0.x + left, p0.y + top), a1(p1.x - 4 * s, p1.y - bottom);
  const float aw = a1.x - a0.x, ah = a1.y - a0.y;
  if (aw < 10 || ah < 10 || h.size() == 0) {
    ImGui::PopID();
    return;
  }
  const float window = std::max(0.1f, ui.plot_window_s);
  const float t_end = std::max(t_now_s, window);
  const float t_begin = t_end - window;
  const auto& t = h.t_s();
  const std::size_t i0 = lower_index(t, t_begin);
  const std::size_t n = t.size();
  const int cols = std::max(1, static_cast<int>(aw));
  auto col_of = [&](float tv) { return std::clamp(static_cast<int>((tv - t_begin) / window * cols), 0, cols - 1); };
  auto tr = [&](float v) { return spec.log_y ? std::log10(std::max(v, 1e-30f)) : v; };

  // Reduce every line and band to per-column min/max.
  std::vector<std::vector<Column>> line_cols(spec.lines.size(), std::vector<Column>(cols));
  std::vector<std::vector<Column>> band_cols(spec.bands.size(), std::vector<Column>(cols));
  Column range;
  for (std::size_t i = i0; i < n; ++i) {
    const int c = col_of(t[i]);
    for (std::size_t l = 0; l < spec.lines.size(); ++l) {
      const float v = tr(spec.lines[l].scale * h.series(spec.lines[l].series)[i]);
      line_cols[l][c].add(v);
      range.add(v);
    }
    for (std::size_t b = 0; b < spec.bands.size(); ++b) {
      const auto& bd = spec.bands[b];
      const float centre = bd.has_centre ? h.series(bd.centre)[i] : 0.0f;
      const float hw = bd.scale * h.series(bd.half_width)[i];
      band_cols[b][c].add(centre - hw);
      band_cols[b][c].add(centre + hw);
    }
  }
  float y_lo = spec.fixed_y ? tr(spec.y_min) : range.any() ? range.lo : 0.0f;
  float y_hi = spec.fixed_y ? tr(spec.y_max) : range.any() ? range.hi : 1.0f;
  if (!spec.fixed_y) {
    const float span = std::max(y_hi - y_lo, spec.log_y ? 1.0f : spec.min_span);
    const float mid = 0.5f * (y_lo + y_hi);
    y_lo = mid - 0.55f * span;
    y_hi = mid + 0.55f * span;
  }
  if (ui.plot_ranges) (*ui.plot_ranges)[spec.title] = PlotRange{y_lo, y_hi};
  if (ui.item_rects) (*ui.item_rects)[std::string("plot ") + spec.title] = ItemRect{a0.x, a0.y, a1.x, a1.y};
  // The data keep below the legend's band at the top, so the legend never hides a line.
  const float legend_h = fs + 4 * s;
  const float ah_data = ah > 3.0f * legend_h ? ah - legend_h : ah;
  auto y_of = [&](float v) { return a1.y - (std::clamp(v, y_lo, y_hi) - y_lo) / (y_hi - y_lo) * ah_data; };

  // Grid and tick labels.
  const ImU32 grid = IM_COL32(50, 54, 64, 255), label = IM_COL32(160, 160, 170, 255);
  const double ystep = spec.log_y ? std::max(1.0, std::round(nice_step(y_hi - y_lo, 4))) : nice_step(y_hi - y_lo, 4);
  for (double y = std::ceil(y_lo / ystep) * ystep; y <= y_hi; y += ystep) {
    const float py = y_of(static_cast<float>(y));
    dl->AddLine(ImVec2(a0.x, py), ImVec2(a1.x, py), grid);
    char buf[32];
    if (spec.log_y)
      std::snprintf(buf, sizeof buf, "1e%d", static_cast<int>(std::lround(y)));
    else
      std::snprintf(buf, sizeof buf, "%g", std::abs(y) < 1e-9 * ystep ? 0.0 : y);
    const float tw = ImGui::CalcTextSize(buf).x;
    dl->AddText(ImVec2(a0.x - tw - 3 * s, py - 0.5f * fs), label, buf);
  }
  const double tstep = nice_step(window, 5);
  for (double tv = std::ceil(t_begin / tstep) * tstep; tv <= t_end + 1e-6; tv += tstep) {
    const float px = a0.x + static_cast<float>((tv - t_begin) / window) * aw;
    dl->AddLine(ImVec2(px, a0.y), ImVec2(px, a1.y), grid);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%gs", tv);
    const float tw = ImGui::CalcTextSize(buf).x;
    dl->AddText(ImVec2(std::min(px - 0.5f * tw, p1.x - tw), a1.y + 1), label, buf);  // last one stays inside
  }
  dl->PushClipRect(a0, a1, true);
  // Bands as column rectangles, then lines as min/max polylines.
  for (std::size_t b = 0; b < spec.bands.size(); ++b)
    for (int c = 0; c < cols; ++c)
      if (band_cols[b][c].any())
        dl->AddRectFilled(ImVec2(a0.x + c, y_of(tr(band_cols[b][c].hi))), ImVec2(a0.x + c + 1.0f, y_of(tr(band_cols[b][c].lo))),
                          spec.bands[b].colour);
  std::vector<ImVec2> pts;
  for (std::size_t l = 0; l < spec.lines.size(); ++l) {
    pts.clear();
    for (int c = 0; c < cols; ++c) {
      const Column& col = line_cols[l][c];
      if (!col.any()) continue;
      const float x = a0.x + c + 0.5f;
      pts.emplace_back(x, y_of(col.lo));
      if (col.hi > col.lo) pts.emplace_back(x, y_of(col.hi));
    }
    if (pts.size() >= 2) dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), spec.lines[l].colour, 0, std::max(1.0f, std::round(1.5f * s)));
  }
  // Legend inside the plot area, top left.
  float lx = a0.x + 4 * s;
  const float ly = a0.y + 2 * s;
  for (const auto& l : spec.lines) {
    const float tw = ImGui::CalcTextSize(l.label).x;
    if (lx + tw + 14 * s > a1.x) break;
    dl->AddRectFilled(ImVec2(lx - 2 * s, ly), ImVec2(lx + tw + 12 * s, ly + fs), IM_COL32(15, 16, 20, 190));
    dl->AddRectFilled(ImVec2(lx, ly + 0.3f * fs), ImVec2(lx + 7 * s, ly + 0.3f * fs + 7 * s), l.colour);
    dl->AddText(ImVec2(lx + 10 * s, ly), l.colour, l.label);
    lx += tw + 16 * s;
  }
  dl->PopClipRect();
  dl->AddRect(a0, a1, IM_COL32(80, 84, 96, 255));

  // Hover read-out: values at the sample nearest the mouse.
  if (hovered && n > i0) {
    const float mx = ImGui::GetIO().MousePos.x;
    if (mx >= a0.x && mx <= a1.x) {
      const float tm = t_begin + (mx - a0.x) / aw * window;
      std::size_t i = std::min(lower_index(t, tm), n - 1);
      if (i > i0 && std::abs(t[i - 1] - tm) < std::abs(t[i] - tm)) --i;
      dl->AddLine(ImVec2(mx, a0.y), ImVec2(mx, a1.y), IM_COL32(200, 200, 200, 120));
      ImGui::BeginTooltip();
      ImGui::Text("t = %.2f s", t[i]);
      for (const auto& l : spec.lines) {
        ImGui::PushStyleColor(ImGuiCol_Text, ImGui::ColorConvertU32ToFloat4(l.colour));
        ImGui::Text("%s: %.4g %s", l.label, l.scale * h.series(l.series)[i], spec.unit);
        ImGui::PopStyleColor();
      }
      for (const auto& bd : spec.bands)
        ImGui::TextDisabled("band half-width: %.4g %s", bd.scale * h.series(bd.half_width)[i], spec.unit);
      ImGui::EndTooltip();
    }
  }
  ImGui::PopID();
}

}  // namespace magcone::gui
