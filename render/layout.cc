#include "render/layout.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "render/render_error.h"

namespace irslam::render {
namespace {

struct Box {
  Vec2 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  Vec2 hi{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  void Add(Vec2 p) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
  void Add(const std::vector<Vec2>& ps) {
    for (Vec2 p : ps) Add(p);
  }
  bool empty() const { return !(hi.x >= lo.x && hi.y >= lo.y); }
};

}  // namespace

std::pair<Vec2, Vec2> EffectiveBounds(const Scene& scene) {
  if (scene.bounds_max.x > scene.bounds_min.x && scene.bounds_max.y > scene.bounds_min.y) {
    return {scene.bounds_min, scene.bounds_max};
  }
  Box box;
  for (const Polygon& p : scene.solids) box.Add(p.outer);
  for (const FloorPatch& p : scene.patches) box.Add(p.polygon);
  for (const TrueWallMark& w : scene.true_walls) { box.Add(w.a); box.Add(w.b); }
  for (const TrueCornerMark& c : scene.true_corners) box.Add(c.p);
  for (const Ray& r : scene.rays) { box.Add(r.from); box.Add(r.to); }
  box.Add(scene.true_path);
  box.Add(scene.dead_reckoning_path);
  box.Add(scene.estimated_path);
  for (const EstimatedCorner& c : scene.estimated_corners) box.Add(c.p);
  const double rr = scene.robot_radius_m;
  for (const auto& pose : {scene.robot, scene.estimated_pose, scene.start_pose}) {
    if (!pose) continue;
    box.Add(pose->translation() - Vec2{rr, rr});
    box.Add(pose->translation() + Vec2{rr, rr});
  }
  if (box.empty()) return {{-1.0, -1.0}, {1.0, 1.0}};
  // Degenerate extent on an axis (a single point, a horizontal line): open it by 1 m.
  if (box.hi.x - box.lo.x < 1e-9) { box.lo.x -= 0.5; box.hi.x += 0.5; }
  if (box.hi.y - box.lo.y < 1e-9) { box.lo.y -= 0.5; box.hi.y += 0.5; }
  return {box.lo, box.hi};
}

Layout ComputeLayout(const Scene& scene, int width_px, int height_px) {
  if (width_px <= 0 || height_px <= 0) {
    throw RenderError("render: image size must be positive, got " + std::to_string(width_px) +
                      "x" + std::to_string(height_px));
  }
  Layout layout;
  layout.width_px = width_px;
  layout.height_px = height_px;
  layout.unit = std::min(width_px / 1280.0, height_px / 720.0);
  const Overlay& o = scene.overlay;
  const bool has_text = !o.title.empty() || o.time_s || o.speedup || o.hypotheses ||
                        o.slam_position_error_m || o.slam_heading_error_rad ||
                        o.odometry_position_error_m || !o.lines.empty();
  double map_x1 = width_px;
  if (scene.legend || has_text) {
    const double panel_w = std::round(kPanelWidthFraction * width_px);
    map_x1 = width_px - panel_w;
    layout.panel = PixelRect{map_x1, 0.0, static_cast<double>(width_px),
                             static_cast<double>(height_px)};
  }
  layout.map = PixelRect{0.0, 0.0, map_x1, static_cast<double>(height_px)};

  const auto [lo, hi] = EffectiveBounds(scene);
  const double margin = kMapMarginPx * layout.unit;
  const double avail_w = std::max(1.0, layout.map.width() - 2.0 * margin);
  const double avail_h = std::max(1.0, layout.map.height() - 2.0 * margin);
  layout.camera.px_per_m = std::min(avail_w / (hi.x - lo.x), avail_h / (hi.y - lo.y));
  layout.camera.world_center = (lo + hi) * 0.5;
  layout.camera.pixel_center = {(layout.map.x0 + layout.map.x1) * 0.5,
                                (layout.map.y0 + layout.map.y1) * 0.5};
  return layout;
}

}  // namespace irslam::render
