// Time plots drawn with ImDrawList from the History's ring buffers. Each plot shows the
// last window_s seconds; per pixel column the samples are reduced to their min and max, so
// the cost follows the plot's width, not the history length.
#pragma once

#include <vector>

#include <imgui.h>

#include "magcone/gui/ui_state.hpp"
#include "magcone/lab/history.hpp"
#include "magcone/lab/tuner.hpp"

namespace magcone::gui {

struct PlotLine {
  lab::Series series;
  ImU32 colour;
  const char* label;
  float scale = 1.0f;    // value shown = scale * stored value
  bool in_range = true;  // false: drawn, clipped at the edges, but the y range ignores it
};

// A shaded band: centre +- scale * half_width (kAround; centre 0 when has_centre is false),
// between the series lo and hi (kBetween), or between two constants (kConstant).
struct PlotBand {
  // kSpans: the whole height where series `centre` is above 0.5 (a flag: e.g. readings the
  // gate rejected).
  enum class Kind { kAround, kBetween, kConstant, kSpans };
  Kind kind = Kind::kAround;
  bool has_centre = false;
  lab::Series centre = lab::Series::kCount;      // kAround; kBetween: lo
  lab::Series half_width = lab::Series::kCount;  // kAround; kBetween: hi
  float scale = 1.0f;
  ImU32 colour = 0;
  float lo = 0.0f, hi = 0.0f;  // kConstant
  const char* label = "";      // what the band means (hover read-out)
};

PlotBand around_band(bool has_centre, lab::Series centre, lab::Series half_width, float scale, ImU32 colour,
                     const char* label);
PlotBand between_band(lab::Series lo, lab::Series hi, ImU32 colour, const char* label);
PlotBand constant_band(float lo, float hi, ImU32 colour, const char* label);
PlotBand span_band(lab::Series flag, ImU32 colour, const char* label);

// A horizontal line at a fixed value (e.g. the chi-square mean).
struct PlotRef {
  float y;
  ImU32 colour;
};

struct PlotSpec {
  const char* title = "";
  const char* unit = "";
  std::vector<PlotLine> lines;
  std::vector<PlotBand> bands;
  bool log_y = false;
  bool fixed_y = false;
  float y_min = 0.0f, y_max = 1.0f;
  float min_span = 1e-3f;  // smallest y range shown (noise-level wiggles stay small)
  bool range_includes_bands = false;  // the y range also takes the bands in
  float range_limit = 1e30f;          // |y| range clipped to this (log: the values' range)
  float log_floor = 1e-30f;           // log_y: smaller values drawn at this
  std::vector<PlotRef> refs;
  const char* empty_note = nullptr;   // shown when no line has a finite value in the window
  const char* help = nullptr;         // first line of the hover read-out
  const char* readout_unit = nullptr; // unit after read-out values (default: unit)
};

void draw_plot(const lab::History& h, const PlotSpec& spec, UiState& ui, ImVec2 size, float t_now_s);

// A histogram of densities (lab::Histogram) with, optionally, the zero-mean Gaussian of
// standard deviation gauss_sigma drawn over it (the density the tuned value stands for) and
// vertical lines (e.g. the three-sigma rule's +-3 sigma). The y range takes both in.
struct HistogramSpec {
  const char* title = "";
  const char* unit = "";
  double gauss_sigma = 0.0;  // 0: no curve
  ImU32 gauss_colour = 0;
  const char* gauss_label = "";
  std::vector<double> lines;
  ImU32 line_colour = 0;
  const char* line_label = "";
};

void draw_histogram(const lab::Histogram& h, const HistogramSpec& spec, UiState& ui, ImVec2 size);

}  // namespace magcone::gui
