// The browser side of the app (Emscripten only): the page's canvas size and pixel ratio,
// the scenario in the URL hash, the file requests of the panels (download, file picker,
// copy link) and the functions the page and its tests call (magcone_state_json and
// friends). The app's frame loop calls before_frame/after_frame; everything else is the
// same app/ code as native.
#pragma once

#include "magcone/gui/ui_state.hpp"
#include "magcone/lab/lab.hpp"
#include "platform/platform.hpp"

namespace magcone::web {

// Loads the scenario the page decoded from the link (or shows why it could not), and
// makes lab/ui/plat the targets of the exported functions. They must outlive the page.
void attach(lab::Lab& lab, gui::UiState& ui, platform::Platform& plat);
void before_frame();
void after_frame();

}  // namespace magcone::web
