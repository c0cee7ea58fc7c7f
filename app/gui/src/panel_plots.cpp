// Plots panel: eight time plots of the run's history on a shared time window.
#include <algorithm>

#include "magcone/gui/panels.hpp"
#include "plot.hpp"
#include "widgets.hpp"

namespace magcone::gui {

using lab::Series;

namespace {

// dT per axis: estimate with its 3-sigma band, and the truth where it is known (a
// recording never knows the true hard iron, so its plots have no truth line).
PlotSpec hard_iron_spec(int axis, bool with_truth) {
  static const char* titles[3] = {"dT x", "dT y", "dT z"};
  const auto off = [axis](Series base) { return static_cast<Series>(static_cast<int>(base) + axis); };
  PlotSpec p{titles[axis], "uT", {}, {}, false, false, 0, 1, 1.0f};
  p.bands.push_back({true, off(Series::kHardIronEstXuT), off(Series::kHardIron3SigmaXuT), 1.0f, with_alpha(colour::kFilter, 55)});
  if (with_truth) p.lines.push_back({off(Series::kHardIronTrueXuT), colour::kTruth, "truth"});
  p.lines.push_back({off(Series::kHardIronEstXuT), colour::kFilter, "estimate"});
  return p;
}

}  // namespace

void draw_plots(const lab::Lab& lab, UiState& ui) {
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 10.0f);
  const float max_window = static_cast<float>(std::min(lab.settings().history.span_s, std::max(1.0, lab.end_s() - lab.begin_s())));
  ImGui::SliderFloat("time window", &ui.plot_window_s, 1.0f, std::max(1.0f, max_window), "%.0f s");
  record_item(ui, "time window");
  ImGui::SameLine();
  ImGui::TextDisabled("hover a plot to read values; shaded: filter's own 3-sigma");

  static const PlotSpec specs_static[] = {
      {"heading error", "deg",
       {{Series::kHeadingErrRawDeg, colour::kRaw, "raw"},
        {Series::kHeadingErrFilterDeg, colour::kFilter, "filter"},
        {Series::kHeadingErrFusedDeg, colour::kFused, "fused"}},
       {{false, Series::kHeadingSigmaDeg, Series::kHeadingSigmaDeg, 3.0f, with_alpha(colour::kFilter, 45)}},
       false, false, 0, 1, 1.0f},
      {"pitch, roll error", "deg",
       {{Series::kPitchErrDeg, colour::kAxisY, "pitch"}, {Series::kRollErrDeg, colour::kAxisX, "roll"}},
       {}, false, false, 0, 1, 0.2f},
      {"P trace", "uT^2", {{Series::kPTraceuT2, colour::kFilter, "trace P"}}, {}, true, false, 0, 1, 1.0f},
      {"innovation", "uT",
       {{Series::kInnovationXuT, colour::kAxisX, "x"},
        {Series::kInnovationYuT, colour::kAxisY, "y"},
        {Series::kInnovationZuT, colour::kAxisZ, "z"}},
       {}, false, false, 0, 1, 1.0f},
      {"observability rank", "of 6",
       {{Series::kRank, colour::kRaw, "motion"}, {Series::kRankAided, colour::kFilter, "with aid"}},
       {}, false, true, 2.5f, 6.5f, 1.0f},
  };
  static const PlotSpec hard_iron_sim[3] = {hard_iron_spec(0, true), hard_iron_spec(1, true), hard_iron_spec(2, true)};
  static const PlotSpec hard_iron_rec[3] = {hard_iron_spec(0, false), hard_iron_spec(1, false), hard_iron_spec(2, false)};
  const PlotSpec* hard_iron = lab.replaying() ? hard_iron_rec : hard_iron_sim;
  const PlotSpec* grid[8] = {&specs_static[0], &hard_iron[0], &hard_iron[1], &hard_iron[2],
                             &specs_static[1], &specs_static[2], &specs_static[3], &specs_static[4]};

  // Two rows of four when wide, or when four rows of two would be too flat to read; never
  // flatter than min_h (the panel scrolls then).
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float gap = 4.0f * ui.scale();
  const float fs = ImGui::GetFontSize();
  const float min_h = 5.5f * fs;
  const bool wide = avail.x > 900.0f * ui.scale();
  const bool flat_in_four_rows = (avail.y - 3.0f * gap) / 4.0f < 7.0f * fs;
  const int cols = wide || (flat_in_four_rows && avail.x / 4.0f > 11.0f * fs) ? 4 : 2;
  const int rows = 8 / cols;
  const ImVec2 cell((avail.x - gap * (cols - 1)) / cols, std::max(min_h, (avail.y - gap * (rows - 1)) / rows));
  const float t_now = static_cast<float>(lab.time_s());
  ImGui::PushStyleVar(ImGuiStyleVar_ItemSpacing, ImVec2(gap, gap));
  for (int i = 0; i < 8; ++i) {
    if (i % cols != 0) ImGui::SameLine();
    draw_plot(lab.history(), *grid[i], ui, cell, t_now);
  }
  ImGui::PopStyleVar();
}

}  // namespace magcone::gui
