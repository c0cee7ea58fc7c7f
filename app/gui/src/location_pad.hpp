// The latitude/longitude control of the Earth field: an equirectangular pad (longitude
// -180..180 deg left to right, latitude 90..-90 deg top to bottom) coloured by the WMM2025
// declination D at sea level on the scenario's date (blue west, red east, white on the
// agonic line), with a 30 deg grid, a few cities to pick and the chosen place marked.
// Clicking or dragging sets latitude_deg and longitude_deg.
#pragma once

#include "magcone/gui/ui_state.hpp"

namespace magcone::gui {

struct City {
  const char* name;
  double latitude_deg, longitude_deg, altitude_m;
};
// Places where the field differs in a way a student can see: strong or weak dip, east or
// west declination, the far south.
const std::vector<City>& cities();

// Draws the city picker and the pad `width` wide; returns true when the place changed.
bool location_pad(UiState& ui, EarthFieldSettings& field, float width);

}  // namespace magcone::gui
