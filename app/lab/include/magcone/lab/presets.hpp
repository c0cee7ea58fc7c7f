// The preset scenarios (assets/scenarios/*.json), embedded at build time in the order a
// student meets them, so the app offers them without a file system (and in the browser).
#pragma once

#include <string>
#include <vector>

namespace magcone::lab {

struct EmbeddedPreset {
  const char* name;   // file stem, e.g. "tumble"
  const char* json;   // the file's text
};

const std::vector<EmbeddedPreset>& embedded_presets();

}  // namespace magcone::lab
