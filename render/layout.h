// Where a Scene lands in a picture: the map viewport, the side panel and the camera.
//
// Pixel coordinates: origin at the image's top-left corner, x right, y down, pixel (i, j)
// covers [i, i+1) × [j, j+1) (its centre is (i + 0.5, j + 0.5)). The camera is orthographic,
// top-down, with equal scale on both axes: the scene's bounds are fitted (letterboxed) into
// the map viewport with a margin. The side panel on the right holds text, legend and scale
// bar; it exists when the scene has a legend or overlay text.
#pragma once

#include <optional>
#include <utility>

#include "core/vec2.h"
#include "render/scene.h"

namespace irslam::render {

struct PixelRect {
  double x0{0.0}, y0{0.0}, x1{0.0}, y1{0.0};
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
};

// pixel = pixel_center + px_per_m · (x − cx, −(y − cy)): world y up becomes pixel y down.
struct Camera {
  double px_per_m{1.0};
  Vec2 world_center;
  Vec2 pixel_center;

  Vec2 PixelFromWorld(Vec2 p) const {
    return {pixel_center.x + px_per_m * (p.x - world_center.x),
            pixel_center.y - px_per_m * (p.y - world_center.y)};
  }
  Vec2 WorldFromPixel(Vec2 q) const {
    return {world_center.x + (q.x - pixel_center.x) / px_per_m,
            world_center.y - (q.y - pixel_center.y) / px_per_m};
  }
};

struct Layout {
  int width_px{0};
  int height_px{0};
  double unit{1.0};       // size of a "design pixel": min(W/1280, H/720); scales lines and text
  PixelRect map;          // where the world is drawn
  std::optional<PixelRect> panel;  // text, legend and scale bar
  Camera camera;
};

// Side panel width as a fraction of the image width.
inline constexpr double kPanelWidthFraction = 0.24;
// Margin between the fitted bounds and the map viewport's edge, in design pixels.
inline constexpr double kMapMarginPx = 20.0;

// The world rectangle a scene is fitted to: its bounds when set, otherwise the bounding
// box of its geometry (a 2 m square around the origin when it has none).
std::pair<Vec2, Vec2> EffectiveBounds(const Scene& scene);

// Throws RenderError when the size is not positive.
Layout ComputeLayout(const Scene& scene, int width_px, int height_px);

}  // namespace irslam::render
