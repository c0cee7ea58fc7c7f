// Time plots drawn with ImDrawList from the History's ring buffers. Each plot shows the
// last window_s seconds; per pixel column the samples are reduced to their min and max, so
// the cost follows the plot's width, not the history length.
#pragma once

#include <vector>

#include <imgui.h>

#include "magcone/gui/ui_state.hpp"
#include "magcone/lab/history.hpp"

namespace magcone::gui {

struct PlotLine {
  lab::Series series;
  ImU32 colour;
  const char* label;
  float scale = 1.0f;   // value shown = scale * stored value
};

// A shaded band centre +- scale * half_width (centre 0 when has_centre is false).
struct PlotBand {
  bool has_centre;
  lab::Series centre;
  lab::Series half_width;
  float scale;
  ImU32 colour;
};

struct PlotSpec {
  const char* title;
  const char* unit;
  std::vector<PlotLine> lines;
  std::vector<PlotBand> bands;
  bool log_y = false;
  bool fixed_y = false;
  float y_min = 0.0f, y_max = 1.0f;
  float min_span = 1e-3f;  // smallest y range shown (noise-level wiggles stay small)
};

void draw_plot(const lab::History& h, const PlotSpec& spec, UiState& ui, ImVec2 size, float t_now_s);

}  // namespace magcone::gui
