// GLFW + OpenGL 3 platform (platform.hpp).
#include "platform.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>

#ifdef __EMSCRIPTEN__
#include <emscripten.h>
#include <emscripten/html5.h>
#define GLFW_INCLUDE_ES3
#endif
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

namespace magcone::platform {

namespace {

constexpr const char* kFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
constexpr float kBaseFontPx = 15.0f;

std::vector<std::string> g_dropped;
std::string g_glfw_error;

void on_glfw_error(int code, const char* text) {
  g_glfw_error = "GLFW error " + std::to_string(code) + ": " + (text ? text : "");
}

void on_drop(GLFWwindow*, int count, const char** paths) {
  for (int i = 0; i < count; ++i) g_dropped.emplace_back(paths[i]);
}

#ifdef __EMSCRIPTEN__
// Emscripten 3.1.6's GLFW passes the browser's wheel deltas through: positive means down,
// in pixels (about 100 per notch). Native GLFW reports notches, positive up; ImGui expects
// that, so the page's wheel is converted before it reaches the backend.
void on_browser_scroll(GLFWwindow* w, double dx_px, double dy_px) {
  constexpr double kPixelsPerNotch = 100.0;
  ImGui_ImplGlfw_ScrollCallback(w, -dx_px / kPixelsPerNotch, -dy_px / kPixelsPerNotch);
}
#endif

// 9 mm at 96 CSS pixels per inch: 34.02 pixels at UI scale 1.
constexpr float kTouchTargetPx = 9.0f / 25.4f * 96.0f;

void apply_style(float scale, bool touch) {
  ImGuiStyle style;
  ImGui::StyleColorsDark(&style);
  style.WindowRounding = 0.0f;
  style.FrameRounding = 3.0f;
  style.GrabRounding = 3.0f;
  style.WindowPadding = ImVec2(6, 6);
  style.ItemSpacing = ImVec2(6, 4);
  if (touch) {
    // A frame is the font's height plus twice the padding: at least kTouchTargetPx.
    style.FramePadding = ImVec2(8.0f, std::ceil(0.5f * (kTouchTargetPx - kBaseFontPx)));
    style.ItemSpacing = ImVec2(8, 6);
    style.ItemInnerSpacing = ImVec2(6, 6);
    style.ScrollbarSize = 18.0f;
    style.GrabMinSize = 20.0f;
    style.SelectableTextAlign = ImVec2(0.0f, 0.5f);
  }
  style.Colors[ImGuiCol_WindowBg] = ImVec4(0.09f, 0.10f, 0.12f, 1.0f);
  style.ScaleAllSizes(scale);
  ImGui::GetStyle() = style;
}

}  // namespace

bool have_ui_font() {
  std::ifstream f(kFontPath, std::ios::binary);
  return static_cast<bool>(f);
}

Platform::~Platform() {
  if (imgui_ready_) {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  if (window_) glfwDestroyWindow(static_cast<GLFWwindow*>(window_));
  if (window_ || imgui_ready_) glfwTerminate();
}

bool Platform::init(const WindowOptions& o) {
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) {
    error_ = "cannot initialise GLFW (no display? run under xvfb-run): " + g_glfw_error;
    return false;
  }
#ifdef __EMSCRIPTEN__
  glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_ES_API);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 0);
  const char* glsl = "#version 300 es";
#else
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_VISIBLE, o.visible ? GLFW_TRUE : GLFW_FALSE);
  const char* glsl = "#version 330 core";
#endif
  GLFWwindow* w = glfwCreateWindow(o.width, o.height, o.title, nullptr, nullptr);
  if (!w) {
    error_ = "cannot create a window with an OpenGL 3.3 context: " + g_glfw_error;
    glfwTerminate();
    return false;
  }
  window_ = w;
  glfwMakeContextCurrent(w);
  glfwSwapInterval(o.vsync ? 1 : 0);
  glfwSetDropCallback(w, on_drop);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // the layout is computed, nothing to remember
  if (!ImGui_ImplGlfw_InitForOpenGL(w, true) || !ImGui_ImplOpenGL3_Init(glsl)) {
    error_ = "cannot initialise the ImGui OpenGL 3 backend";
    return false;
  }
#ifdef __EMSCRIPTEN__
  glfwSetScrollCallback(w, on_browser_scroll);  // replaces the backend's, which it calls
#endif
  imgui_ready_ = true;
  return true;
}

float Platform::content_scale() const {
  float x = 1.0f, y = 1.0f;
#ifdef __EMSCRIPTEN__
  x = y = static_cast<float>(emscripten_get_device_pixel_ratio());
#else
  if (window_) glfwGetWindowContentScale(static_cast<GLFWwindow*>(window_), &x, &y);
#endif
  return std::max(0.5f, std::min(4.0f, std::max(x, y)));
}

#ifdef __EMSCRIPTEN__
bool Platform::follow_page_size() {
  // GLFW's window is the canvas's backing store, in device pixels: ImGui works in those
  // pixels with fonts at the ratio's scale, and GLFW maps mouse positions into them. The CSS
  // size comes from the page's stylesheet (GLFW clears inline sizes).
  double css_w = 0, css_h = 0;
  emscripten_get_element_css_size("#canvas", &css_w, &css_h);
  const double dpr = emscripten_get_device_pixel_ratio();
  const int w = std::max(1, static_cast<int>(std::lround(css_w * dpr)));
  const int h = std::max(1, static_cast<int>(std::lround(css_h * dpr)));
  int cur_w = 0, cur_h = 0;
  GLFWwindow* win = static_cast<GLFWwindow*>(window_);
  glfwGetWindowSize(win, &cur_w, &cur_h);
  if (css_w > 0 && css_h > 0 && (w != cur_w || h != cur_h)) glfwSetWindowSize(win, w, h);
  const bool changed = std::abs(static_cast<float>(dpr) - last_dpr_) > 1e-3f;
  last_dpr_ = static_cast<float>(dpr);
  return changed;
}
#else
bool Platform::follow_page_size() { return false; }
#endif

void Platform::set_ui_scale(float scale) { set_fonts(scale, cyrillic_); }

void Platform::set_cyrillic(bool on) {
  if (on && !cyrillic_) set_fonts(font_scale_ > 0.0f ? font_scale_ : content_scale(), true);
}

void Platform::set_fonts(float scale, bool cyrillic) {
  if (std::abs(scale - font_scale_) < 1e-3f && cyrillic == cyrillic_) return;
  font_scale_ = scale;
  cyrillic_ = cyrillic;
  ImGuiIO& io = ImGui::GetIO();
  io.Fonts->Clear();
  // Latin-1, Greek, dashes and quotes, arrows, mathematical operators, the lessons' check
  // marks; Cyrillic (the Ukrainian UI; DejaVu Sans carries it) only once the UI has been in
  // Ukrainian, else just the letters of the language switch's "Українська" and its "Мова".
  // Fewer glyphs: a faster start (the atlas is rasterised before the first frame).
  static const ImWchar base[] = {0x0020, 0x00FF, 0x0370, 0x03FF, 0x2010, 0x2027, 0x2190, 0x21FF, 0x2200, 0x22FF, 0x2713, 0x2717, 0};
  static const ImWchar with_cyrillic[] = {0x0020, 0x00FF, 0x0370, 0x03FF, 0x0400, 0x052F, 0x2010, 0x2027, 0x2190, 0x21FF,
                                          0x2200, 0x22FF, 0x2713, 0x2717, 0};
  static ImVector<ImWchar> latin;
  if (latin.empty()) {
    ImFontGlyphRangesBuilder b;
    b.AddRanges(base);
    b.AddText("Українська Мова");
    b.BuildRanges(&latin);
  }
  ImFont* font = nullptr;
  if (have_ui_font()) {
    ImFontConfig cfg;
    // Glyphs on whole pixels (no horizontal oversampling for sub-pixel positions): UI text is
    // laid out on whole pixels anyway, and the atlas, rasterised before the first frame, takes
    // half the work of two-fold oversampling (a third of ImGui's default three-fold).
    cfg.OversampleH = 1;
    cfg.PixelSnapH = true;
    font = io.Fonts->AddFontFromFileTTF(kFontPath, std::round(kBaseFontPx * scale), &cfg, cyrillic ? with_cyrillic : latin.Data);
  }
  if (!font) {
    ImFontConfig cfg;
    cfg.SizePixels = std::round(13.0f * scale);
    io.Fonts->AddFontDefault(&cfg);
  }
  // Before the first frame the backend builds the texture with its other objects.
  if (device_ready_) {
    ImGui_ImplOpenGL3_DestroyFontsTexture();
    ImGui_ImplOpenGL3_CreateFontsTexture();
  }
  apply_style(scale, touch_ui_);
}

void Platform::set_touch_ui(bool on) {
  if (on == touch_ui_) return;
  touch_ui_ = on;
  apply_style(font_scale_, touch_ui_);
}

double Platform::now_s() const { return glfwGetTime(); }

bool Platform::should_close() const { return glfwWindowShouldClose(static_cast<GLFWwindow*>(window_)) != 0; }

void Platform::begin_frame() {
  glfwPollEvents();
  if (font_scale_ <= 0.0f) set_ui_scale(content_scale());  // no set_ui_scale before the first frame
  ImGui_ImplOpenGL3_NewFrame();  // the first one creates the shaders and the font texture
  device_ready_ = true;
  ImGui_ImplGlfw_NewFrame();
  // The mouse moved or pressed (touches never reach GLFW: the page stops them): it takes
  // the pointer back from the fingers.
  GLFWwindow* w = static_cast<GLFWwindow*>(window_);
  double mx = 0, my = 0;
  glfwGetCursorPos(w, &mx, &my);
  if (mx != mouse_x_ || my != mouse_y_ || glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS) touch_.mouse_used();
  mouse_x_ = mx;
  mouse_y_ = my;
  TouchSettings ts = touch_.settings();
  ts.slop_px = 10.0f * content_scale();  // 10 CSS pixels
  touch_.set_settings(ts);
  const PointerFrame pointer = touch_.frame(glfwGetTime());
  apply_pointer(pointer, ImGui::GetIO());
  ImGui::NewFrame();
  scroller_.apply(pointer);
}

void Platform::end_frame(Image* capture, bool finish) {
  ImGui::Render();
  int w = 0, h = 0;
  glfwGetFramebufferSize(static_cast<GLFWwindow*>(window_), &w, &h);
  glViewport(0, 0, w, h);
  glClearColor(0.05f, 0.05f, 0.06f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  if (capture) *capture = read_pixels();
  if (finish) glFinish();
  glfwSwapBuffers(static_cast<GLFWwindow*>(window_));
}

Image Platform::read_pixels() const {
  Image img;
  glfwGetFramebufferSize(static_cast<GLFWwindow*>(window_), &img.width, &img.height);
  std::vector<std::uint8_t> raw(static_cast<std::size_t>(img.width) * img.height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, img.width, img.height, GL_RGBA, GL_UNSIGNED_BYTE, raw.data());
  img.rgb.resize(static_cast<std::size_t>(img.width) * img.height * 3);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (int c = 0; c < 3; ++c)
        img.rgb[(static_cast<std::size_t>(y) * img.width + x) * 3 + c] =
            raw[(static_cast<std::size_t>(img.height - 1 - y) * img.width + x) * 4 + c];
  return img;
}

int Platform::gl_errors() const {
  int n = 0;
  while (glGetError() != GL_NO_ERROR && n < 1000) ++n;
  return n;
}

std::vector<std::string> Platform::take_dropped_files() {
  std::vector<std::string> out;
  out.swap(g_dropped);
  return out;
}

#ifdef __EMSCRIPTEN__
namespace {
std::function<bool()> g_frame;
void em_frame() {
  if (!g_frame()) emscripten_cancel_main_loop();
}
}  // namespace
void Platform::run(const std::function<bool()>& frame) {
  g_frame = frame;
  // The first frame now (it shows at the next animation frame), then one per animation frame.
  if (!g_frame()) return;
  emscripten_set_main_loop(em_frame, 0, true);
}
#else
void Platform::run(const std::function<bool()>& frame) {
  while (frame()) {
  }
}
#endif

}  // namespace magcone::platform
