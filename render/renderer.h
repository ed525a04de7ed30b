// Draws a Scene top-down into an RGB Image with offscreen OpenGL (OSMesa, llvmpipe).
//
// The renderer owns an OSMesa OpenGL 4.5 core context, a multisampled framebuffer (MSAA,
// 4 samples by default — llvmpipe's maximum) that is resolved into a plain framebuffer and
// read back. No display and no GPU are needed. Deterministic: the same Scene at the same
// size gives byte-identical pixels, whatever was drawn before. One Renderer is used from one
// thread at a time; it makes its context current on each call.
//
// Frames of a run share their background (world, grid, legend): the renderer keeps the
// multisampled pixels of the last few backgrounds, restores them only in the 32 px tiles
// the previous frame's foreground touched (and where the previous frame's background
// differs), resolves only the tiles that changed and reads back only those. The result
// equals drawing everything (tested), the cost is that of the moving parts.
#pragma once

#include <cstdint>
#include <memory>

#include "render/image.h"
#include "render/layout.h"
#include "render/scene.h"

namespace irslam::render {

struct RendererOptions {
  int width_px{1280};
  int height_px{720};
  int msaa_samples{4};  // 1 disables multisampling; llvmpipe supports up to 4
  // Keep the last frame's background (world, grid, legend) and copy it when the next frame's
  // is the same instead of drawing it again. The pixels are identical either way.
  bool reuse_background{true};
  // How many distinct backgrounds are kept for reuse (the least recently used is replaced).
  // A run's frames alternate between a few: the legend lists the beams only while a scan
  // is shown. Each costs 4 bytes × msaa_samples per pixel (14.7 MB at 1280×720, 4 samples),
  // allocated when first needed.
  int background_cache{4};
};

// What a renderer has done since it was made: how much of its work the reuse saved.
struct RenderStats {
  std::int64_t frames{0};
  std::int64_t backgrounds_drawn{0};  // frames whose background was drawn, not copied
  std::int64_t tiles_restored{0};     // 32 px tiles copied from a kept background
  std::int64_t tiles_resolved{0};     // tiles resolved from the multisampled picture
  std::int64_t tiles_read{0};         // tiles read back into the frame
  std::int64_t pixels_resolved{0};    // pixels resolved by the shader (finer than tiles)
  int tiles_per_frame{0};             // tiles of one whole picture
};

class Renderer {
 public:
  // Throws RenderError when no OpenGL 4.5 core context can be created, the size is not
  // positive or exceeds the implementation's limit.
  explicit Renderer(const RendererOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  Image Render(const Scene& scene);
  // Same, reusing `image`'s storage (resized as needed).
  void Render(const Scene& scene, Image* image);
  // Same, without a copy: the renderer's own frame, valid until the next call.
  const Image& Draw(const Scene& scene);

  RenderStats stats() const;

  // Where `scene` lands in this renderer's picture (camera, map viewport, panel).
  Layout LayoutFor(const Scene& scene) const;

  int width_px() const;
  int height_px() const;
  // The OpenGL renderer and version strings, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  const char* gl_renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace irslam::render
