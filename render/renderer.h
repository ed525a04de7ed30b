// Draws a Scene top-down into an RGB Image with offscreen OpenGL (OSMesa, llvmpipe).
//
// The renderer owns an OSMesa OpenGL 4.5 core context, a multisampled framebuffer (MSAA,
// 4 samples by default — llvmpipe's maximum) that is resolved into a plain framebuffer and
// read back. No display and no GPU are needed. Deterministic: the same Scene at the same
// size gives byte-identical pixels, whatever was drawn before. One Renderer is used from one
// thread at a time; it makes its context current on each call.
//
// Frames of a run share their background (world, grid, legend): the renderer keeps its
// multisampled pixels, restores them only in the 32 px tiles the previous frame's foreground
// touched, and resolves only the tiles that changed. The result equals drawing everything
// (tested), the cost is that of the moving parts.
#pragma once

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
