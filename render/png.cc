#include "render/png.h"

#include <cstdio>
#include <mutex>
#include <string>

#include "render/render_error.h"

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-function"
#endif
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <stb/stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace irslam::render {
namespace {

void CheckImage(const Image& image, const std::string& what) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3) {
    throw RenderError(what + ": malformed image " + std::to_string(image.width) + "x" +
                      std::to_string(image.height) + " with " + std::to_string(image.rgb.size()) +
                      " bytes (expected width*height*3)");
  }
}

void AppendBytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<unsigned char>*>(context);
  const auto* bytes = static_cast<const unsigned char*>(data);
  out->insert(out->end(), bytes, bytes + size);
}

}  // namespace

std::vector<unsigned char> EncodePng(const Image& image) {
  CheckImage(image, "png");
  // Filter type 0 ("none") for every row instead of stb's per-row trial of all five filters:
  // about twice as fast on rendered frames (large flat areas), files about 5 % larger. (A
  // global of stb's: set once, so encoders on several threads do not race on it.)
  static std::once_flag filter_set;
  std::call_once(filter_set, [] { stbi_write_force_png_filter = 0; });
  std::vector<unsigned char> out;
  if (!stbi_write_png_to_func(&AppendBytes, &out, image.width, image.height, 3,
                              image.rgb.data(), image.width * 3)) {
    throw RenderError("png: encoding failed");
  }
  return out;
}

void WritePng(const Image& image, const std::string& path) {
  CheckImage(image, path);
  const std::vector<unsigned char> bytes = EncodePng(image);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    throw RenderError(path + ": cannot open for writing (does the directory exist?)");
  }
  const std::size_t written = std::fwrite(bytes.data(), 1, bytes.size(), f);
  const bool closed = std::fclose(f) == 0;
  if (written != bytes.size() || !closed) {
    throw RenderError(path + ": write failed (disk full?)");
  }
}

}  // namespace irslam::render
