#include "slam/map_lines.h"

#include <cmath>

#include "core/angle.h"
#include "slam/wall_model.h"

namespace irslam::slam {

std::vector<CornerSegment> SegmentsOf(const StateBlock& b) {
  if (b.kind == StateKind::kWall) return {CornerSegment::kA};
  return {CornerSegment::kA, CornerSegment::kB};
}

MapLine MapLineOf(const EkfSlam& f, const StateBlock& b, CornerSegment segment) {
  if (b.kind == StateKind::kWall) {
    const Eigen::Vector2d anchored = f.mean().segment<2>(b.offset);
    const Eigen::Vector2d l = WallAboutOrigin(anchored, b.anchor);
    const Vec2 u = UnitVector(l(1)), foot = b.anchor + anchored(0) * Perp(u);
    MapLine line;
    line.block = &b;
    line.segment = CornerSegment::kA;
    line.wall = l;
    line.J.leftCols<2>() = WallAboutOriginJacobian(l(1), b.anchor);
    line.a = foot + b.extent_min_m * u;
    line.b = foot + b.extent_max_m * u;
    line.direction_rad = l(1);
    return line;
  }
  const Eigen::Vector3d c = f.mean().segment<3>(b.offset);
  const Vec2 cp{c(0), c(1)};
  const Eigen::Vector2d l = CornerSegmentWall(c, CornerTypeOf(b.kind), segment);
  const Vec2 u = UnitVector(l(1)), n = Perp(u);
  const double direction_rad = segment == CornerSegment::kA ? c(2) : c(2) + 0.5 * kPi;
  const double extent = segment == CornerSegment::kA ? b.extent_min_m : b.extent_max_m;
  MapLine line;
  line.block = &b;
  line.segment = segment;
  line.wall = l;
  line.J << n.x, n.y, -Dot(u, cp), 0.0, 0.0, 1.0;
  line.a = cp;
  line.b = cp + extent * UnitVector(direction_rad);
  line.direction_rad = direction_rad;
  return line;
}

Eigen::Vector2d LineParams(const EkfSlam& f, const StateBlock& b, CornerSegment segment) {
  if (b.kind == StateKind::kWall) return WallAboutOrigin(f.mean().segment<2>(b.offset), b.anchor);
  return CornerSegmentWall(f.mean().segment<3>(b.offset), CornerTypeOf(b.kind), segment);
}

std::vector<MapLine> MapLines(const EkfSlam& f) {
  std::vector<MapLine> out;
  for (const StateBlock& b : f.blocks()) {
    if (!IsMapFeature(b)) continue;
    for (CornerSegment segment : SegmentsOf(b)) out.push_back(MapLineOf(f, b, segment));
  }
  return out;
}

}  // namespace irslam::slam
