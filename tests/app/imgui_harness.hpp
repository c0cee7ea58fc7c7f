// A Dear ImGui context without a GL backend: a 1280x720 display, a built font atlas with a
// dummy texture id, the GLFW key map (as imgui_impl_glfw sets it, ImGui 1.86), and frames
// of the real app (gui::draw_app) driven by synthetic mouse and keyboard input. Widgets
// record their rectangles into rects (UiState::item_rects), so tests can aim at them.
#pragma once

#include <algorithm>
#include <cfloat>
#include <cstdint>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <imgui.h>

#include "magcone/gui/panels.hpp"
#include "magcone/gui/ui_state.hpp"
#include "magcone/lab/lab.hpp"

namespace magcone::test {

// GLFW key codes (GLFW/glfw3.h), the values the app's platform layer feeds to io.KeysDown.
namespace glfw_key {
constexpr int kSpace = 32, kTab = 258, kLeft = 263, kRight = 262, kUp = 265, kDown = 264, kEnter = 257,
              kEscape = 256, kBackspace = 259, kDelete = 261, kHome = 268, kEnd = 269, kPageUp = 266,
              kPageDown = 267, kInsert = 260;
}

class ImGuiApp {
 public:
  explicit ImGuiApp(float width = 1280.0f, float height = 720.0f) {
    IMGUI_CHECKVERSION();
    ctx_ = ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.LogFilename = nullptr;
    io.DisplaySize = ImVec2(width, height);
    io.DeltaTime = 1.0f / 60.0f;
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
    io.Fonts->SetTexID(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(1)));
    io.KeyMap[ImGuiKey_Tab] = glfw_key::kTab;
    io.KeyMap[ImGuiKey_LeftArrow] = glfw_key::kLeft;
    io.KeyMap[ImGuiKey_RightArrow] = glfw_key::kRight;
    io.KeyMap[ImGuiKey_UpArrow] = glfw_key::kUp;
    io.KeyMap[ImGuiKey_DownArrow] = glfw_key::kDown;
    io.KeyMap[ImGuiKey_PageUp] = glfw_key::kPageUp;
    io.KeyMap[ImGuiKey_PageDown] = glfw_key::kPageDown;
    io.KeyMap[ImGuiKey_Home] = glfw_key::kHome;
    io.KeyMap[ImGuiKey_End] = glfw_key::kEnd;
    io.KeyMap[ImGuiKey_Insert] = glfw_key::kInsert;
    io.KeyMap[ImGuiKey_Delete] = glfw_key::kDelete;
    io.KeyMap[ImGuiKey_Backspace] = glfw_key::kBackspace;
    io.KeyMap[ImGuiKey_Space] = glfw_key::kSpace;
    io.KeyMap[ImGuiKey_Enter] = glfw_key::kEnter;
    io.KeyMap[ImGuiKey_Escape] = glfw_key::kEscape;
    io.KeyMap[ImGuiKey_A] = 'A';
    io.KeyMap[ImGuiKey_C] = 'C';
    io.KeyMap[ImGuiKey_V] = 'V';
    io.KeyMap[ImGuiKey_X] = 'X';
    io.KeyMap[ImGuiKey_Y] = 'Y';
    io.KeyMap[ImGuiKey_Z] = 'Z';
    io.MousePos = ImVec2(-FLT_MAX, -FLT_MAX);
    ui.item_rects = &rects;
  }
  ~ImGuiApp() { ImGui::DestroyContext(ctx_); }
  ImGuiApp(const ImGuiApp&) = delete;
  ImGuiApp& operator=(const ImGuiApp&) = delete;

  // One frame of the app, as the platform runs it: lab.advance, then the panels.
  void frame(bool advance_lab = false) {
    if (advance_lab) lab.advance(ImGui::GetIO().DeltaTime);
    ImGui::NewFrame();
    gui::draw_app(lab, ui);
    ImGui::Render();
  }
  void frames(int n) {
    for (int i = 0; i < n; ++i) frame();
  }

  void mouse_to(float x, float y) {
    ImGui::GetIO().MousePos = ImVec2(x, y);
    frame();
  }
  void mouse_down(bool down = true) {
    ImGui::GetIO().MouseDown[0] = down;
    frame();
  }
  void click(float x, float y) {
    mouse_to(x, y);
    mouse_down(true);
    mouse_down(false);
  }
  // Press at (x0, y0), move to (x1, y1) over `steps` frames, release.
  void drag(float x0, float y0, float x1, float y1, int steps = 6) {
    mouse_to(x0, y0);
    mouse_down(true);
    for (int i = 1; i <= steps; ++i) mouse_to(x0 + (x1 - x0) * i / steps, y0 + (y1 - y0) * i / steps);
    mouse_down(false);
  }
  // Mouse wheel over (x, y) until the labelled widget lies inside [y_lo, y_hi] (as a user
  // scrolls the controls column); fails the test when it does not get there.
  // Inside the controls' scrolling region ("settings panel") when (x, y) is in it: above it
  // the run controls would take the click.
  gui::ItemRect scroll_to(const std::string& label, float x, float y, float y_lo = 40.0f, float y_hi = 680.0f) {
    ImGui::GetIO().MousePos = ImVec2(x, y);
    frame();
    for (int i = 0; i < 200; ++i) {
      const gui::ItemRect r = rect(label);
      auto panel = rects.find("settings panel");
      if (panel != rects.end() && (x < panel->second.x0 || x > panel->second.x1)) panel = rects.end();  // another window
      const float lo = panel == rects.end() ? y_lo : std::max(y_lo, panel->second.y0);
      const float hi = panel == rects.end() ? y_hi : std::min(y_hi, panel->second.y1);
      if (r.y0 >= lo && r.y1 <= hi) return r;
      ImGui::GetIO().MouseWheel = r.y1 > hi ? -1.0f : 1.0f;
      frame();
      ImGui::GetIO().MouseWheel = 0.0f;
      frame();
    }
    ADD_FAILURE() << "could not scroll '" << label << "' into view; it is at " << rect_text(rect(label));
    return rect(label);
  }
  void key_press(int key) {
    ImGui::GetIO().KeysDown[key] = true;
    frame();
    ImGui::GetIO().KeysDown[key] = false;
    frame();
  }

  // The recorded rectangle of a labelled widget; fails the test when it was not drawn.
  gui::ItemRect rect(const std::string& label) const {
    const auto it = rects.find(label);
    if (it == rects.end()) {
      std::ostringstream known;
      for (const auto& [k, r] : rects) known << " '" << k << "'";
      ADD_FAILURE() << "no widget rect recorded for '" << label << "'; recorded:" << known.str();
      return {};
    }
    return it->second;
  }

  static std::string rect_text(const gui::ItemRect& r) {
    std::ostringstream os;
    os << "[" << r.x0 << ", " << r.y0 << "] - [" << r.x1 << ", " << r.y1 << "]";
    return os.str();
  }

  lab::Lab lab;
  gui::UiState ui;
  std::map<std::string, gui::ItemRect> rects;

 private:
  ImGuiContext* ctx_ = nullptr;
};

inline std::string describe(const gui::ItemRect& r) { return ImGuiApp::rect_text(r); }

}  // namespace magcone::test
