// PNG output (png.hpp).
#include "png.hpp"

#include <cstdio>

#ifdef __EMSCRIPTEN__
// No libstb for Wasm: the implementation is compiled here (natively it comes from -lstb).
#define STB_IMAGE_WRITE_IMPLEMENTATION
#endif
#include <stb/stb_image_write.h>

namespace magcone::platform {

bool png_writable(const std::string& path) {
  // Probe by opening for append; a file the probe created is removed again, so a run that
  // fails later (no display) leaves no empty PNG behind.
  std::FILE* existing = std::fopen(path.c_str(), "rb");
  if (existing) std::fclose(existing);
  std::FILE* f = std::fopen(path.c_str(), "ab");
  if (!f) return false;
  std::fclose(f);
  if (!existing) std::remove(path.c_str());
  return true;
}

bool write_png(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0) return false;
  return stbi_write_png(path.c_str(), image.width, image.height, 3, image.rgb.data(), image.width * 3) != 0;
}

}  // namespace magcone::platform
