// Tests render/png_writer_pool.h: every queued image lands in its file with its pixels, and a
// file that cannot be written is reported with its name.
#include "render/png_writer_pool.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "render/png.h"
#include "render/render_error.h"

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-function"
#endif
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#include <stb/stb_image.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace irslam::render {
namespace {

Image Numbered(int k) {
  Image img{40, 30, std::vector<std::uint8_t>(40 * 30 * 3)};
  for (std::size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] = static_cast<std::uint8_t>(i * 7 + k * 31);
  return img;
}

TEST(PngWriterPoolTest, WritesEveryImageToItsFile) {
  const std::string dir = ::testing::TempDir();
  PngWriterPoolOptions o;
  o.threads = 3;
  o.queue_frames = 2;  // the writer must wait for the workers
  {
    PngWriterPool pool(o);
    EXPECT_EQ(pool.threads(), 3);
    for (int k = 0; k < 12; ++k) pool.Write(Numbered(k), dir + "pool_" + std::to_string(k) + ".png");
    pool.Finish();
  }
  for (int k = 0; k < 12; ++k) {
    const std::string path = dir + "pool_" + std::to_string(k) + ".png";
    int w = 0, h = 0, n = 0;
    unsigned char* data = stbi_load(path.c_str(), &w, &h, &n, 3);
    ASSERT_NE(data, nullptr) << path;
    const Image expected = Numbered(k);
    EXPECT_EQ(w, 40);
    EXPECT_EQ(h, 30);
    EXPECT_TRUE(std::vector<std::uint8_t>(data, data + expected.rgb.size()) == expected.rgb) << path;
    stbi_image_free(data);
  }
}

TEST(PngWriterPoolTest, ReportsTheFileThatCannotBeWritten) {
  PngWriterPool pool;
  pool.Write(Numbered(0), "/nonexistent-dir/frame.png");
  try {
    pool.Finish();
    FAIL() << "no exception";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/frame.png"), std::string::npos) << e.what();
  }
  // Later writes report it too rather than carrying on silently.
  EXPECT_THROW(pool.Write(Numbered(1), ::testing::TempDir() + "after.png"), RenderError);
}

}  // namespace
}  // namespace irslam::render
