// Which glyphs the last frame drew, per window (panels.hpp): a test seam that looks at the
// draw lists themselves, so "the panels show Cyrillic" is checked on what was drawn rather
// than on what the code meant to draw. A glyph's quad starts with the top-left corner of its
// place in the font atlas (ImDrawList::PrimRectUV), which no other glyph shares.
#include <map>
#include <set>
#include <string>
#include <utility>

#include <imgui.h>

#include "magcone/gui/panels.hpp"

namespace magcone::gui {

std::map<std::string, int> glyphs_drawn(unsigned first, unsigned last) {
  std::map<std::string, int> out;
  const ImDrawData* data = ImGui::GetDrawData();
  if (!data || !data->Valid) return out;
  std::set<std::pair<float, float>> corners;
  for (const ImFont* font : ImGui::GetIO().Fonts->Fonts)
    for (const ImFontGlyph& g : font->Glyphs)
      if (g.Codepoint >= first && g.Codepoint <= last && g.Visible) corners.emplace(g.U0, g.V0);
  for (int i = 0; i < data->CmdListsCount; ++i) {
    const ImDrawList* list = data->CmdLists[i];
    const std::string owner = list->_OwnerName ? list->_OwnerName : "";
    const std::size_t id = owner.find("###");
    const std::string window = id == std::string::npos ? owner : owner.substr(id + 3);
    int n = 0;
    // Four vertices per glyph quad; the first holds (U0, V0).
    for (int v = 0; v + 3 < list->VtxBuffer.Size; ++v)
      if (corners.count({list->VtxBuffer[v].uv.x, list->VtxBuffer[v].uv.y})) ++n;
    if (n > 0) out[window] += n;
  }
  return out;
}

}  // namespace magcone::gui
