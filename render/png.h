// Writes an Image as a PNG file (stb_image_write).
#pragma once

#include <string>
#include <vector>

#include "render/image.h"

namespace irslam::render {

// Throws RenderError naming the path when the image is malformed or the file cannot be
// written (missing directory, no permission, full disk).
void WritePng(const Image& image, const std::string& path);

// The PNG file's bytes, in memory (what WritePng writes).
std::vector<unsigned char> EncodePng(const Image& image);

}  // namespace irslam::render
