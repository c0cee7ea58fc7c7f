// PNG output of a read-back frame (stb_image_write from libstb).
#pragma once

#include <string>

#include "platform.hpp"

namespace magcone::platform {

bool png_writable(const std::string& path);  // the directory exists and accepts a file
bool write_png(const std::string& path, const Image& image);

}  // namespace magcone::platform
