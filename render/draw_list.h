// Coloured triangles and stencil-filled polygons in pixel coordinates: what the GL backend
// draws for one frame.
//
// Every primitive (thick line, polyline with mitred joins, disc, ring, text) is turned into
// triangles on the CPU in double precision and stored as float vertices, so the GPU side is
// a single vertex buffer and a handful of draw calls. Polygons that may be concave or have
// holes are filled with the stencil trick: a triangle fan of every ring toggles a stencil bit
// (GL_INVERT, the even-odd rule), then a covering quad paints where the bit is set. Pixel
// coordinates as in render/layout.h (origin top-left, y down).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/vec2.h"
#include "render/palette.h"

namespace irslam::render {

struct Vertex {
  float x{0.0f}, y{0.0f};  // pixels
  Rgba color;
};

// The renderer's dirty-region grid: it redraws a frame only in the kDirtyTilePx × kDirtyTilePx
// pixel tiles whose triangles changed. Painters cut large, slowly changing layers on it (the
// coverage floor), so a change stays in its own tiles.
inline constexpr int kDirtyTilePx = 16;

// An axis-aligned clip rectangle in whole pixels (x0, y0 inclusive; x1, y1 exclusive).
struct ClipRect {
  int x0{0}, y0{0}, x1{0}, y1{0};
  constexpr bool operator==(const ClipRect&) const = default;
};

struct DrawBatch {
  enum class Kind { kTriangles, kStencilFill };
  Kind kind{Kind::kTriangles};
  int first{0};        // first vertex of the triangles (kTriangles) or of the fans
  int count{0};        // vertex count (multiple of 3)
  int cover_first{0};  // kStencilFill: the covering quad's two triangles
  int cover_count{0};
  bool clipped{false};  // drawn only inside `clip`
  ClipRect clip;
  constexpr bool operator==(const DrawBatch&) const = default;
};

class DrawList {
 public:
  void Clear();
  // Primitives added from now on are drawn only inside `clip` (none: the whole picture).
  void SetClip(const ClipRect* clip);
  // Same content (vertices and batches) as `other`.
  bool SameAs(const DrawList& other) const;

  void Triangle(Vec2 a, Vec2 b, Vec2 c, Rgba color);
  void Quad(Vec2 a, Vec2 b, Vec2 c, Vec2 d, Rgba color);  // a-b-c-d in order around
  void Rect(Vec2 top_left, Vec2 bottom_right, Rgba color);
  // A convex polygon filled as a fan (no stencil).
  void FillConvex(const std::vector<Vec2>& polygon, Rgba color);
  // A thick segment with butt ends.
  void Line(Vec2 a, Vec2 b, double width_px, Rgba color);
  // A thick polyline with mitred joins (a round join at turns over 120°). Points closer than
  // `min_step_px` to the previous kept point are skipped, and an open polyline is simplified
  // (Douglas–Peucker, 0.25 px) so long straight stretches cost two vertices.
  void Polyline(const std::vector<Vec2>& points, double width_px, Rgba color,
                bool closed = false, double min_step_px = 0.75);
  // A dashed segment: dashes of `dash_px` separated by `gap_px`.
  void DashedLine(Vec2 a, Vec2 b, double width_px, double dash_px, double gap_px, Rgba color);
  void Disc(Vec2 center, double radius_px, Rgba color);
  // A circle outline of the given line width, centred on radius_px.
  void Ring(Vec2 center, double radius_px, double width_px, Rgba color);
  // Ellipse outline: centre, semi-axes (pixels), rotation of the first axis (radians, in
  // pixel coordinates).
  void EllipseOutline(Vec2 center, double semi_a_px, double semi_b_px, double angle_rad,
                      double width_px, Rgba color);
  // Any polygon (concave, with holes: pass every ring) via the stencil trick.
  void FillPolygon(const std::vector<const std::vector<Vec2>*>& rings, Rgba color);
  // ASCII text with stb_easy_font, top-left at `top_left`, glyph units scaled by `scale`
  // (one unit = `scale` pixels; capitals are 7 units high, a line 12 units).
  void Text(Vec2 top_left, const std::string& text, double scale, Rgba color);
  static double TextWidthPx(const std::string& text, double scale);
  static constexpr double kCapHeightUnits = 7.0;
  static constexpr double kLineHeightUnits = 12.0;

  const std::vector<Vertex>& vertices() const { return vertices_; }
  const std::vector<DrawBatch>& batches() const { return batches_; }

 private:
  void Push(Vec2 p, Rgba color);
  void ExtendTriangleBatch(int added_vertices);
  static int CircleSegments(double radius_px);

  std::vector<Vertex> vertices_;
  std::vector<DrawBatch> batches_;
  bool clipped_{false};
  ClipRect clip_;
};

}  // namespace irslam::render
