#include "slam/map_conversion.h"

#include "slam/wall_model.h"

namespace irslam::slam {

std::vector<MapFeature> MapOfFilter(const EkfSlam& filter) {
  std::vector<MapFeature> out;
  for (const StateBlock& b : filter.blocks()) {
    if (!IsMapFeature(b)) continue;
    MapFeature f;
    f.id = b.id;
    f.type = b.kind == StateKind::kWall            ? MapFeature::Type::kWall
             : b.kind == StateKind::kConcaveCorner ? MapFeature::Type::kConcaveCorner
                                                   : MapFeature::Type::kConvexCorner;
    f.extent_min = b.extent_min_m;
    f.extent_max = b.extent_max_m;
    if (b.kind == StateKind::kWall) {
      // The anchored state as the line about the origin (MapFeature's convention).
      const Eigen::Vector2d line =
          WallAboutOrigin(filter.mean().segment<2>(b.offset), b.anchor);
      const Eigen::Matrix2d J = WallAboutOriginJacobian(line(1), b.anchor);
      f.params.head<2>() = line;
      f.covariance.topLeftCorner<2, 2>() =
          J * filter.CovarianceBlock(b.offset, 2) * J.transpose();
      const double shift = Dot(UnitVector(line(1)), b.anchor);
      f.extent_min += shift;
      f.extent_max += shift;
    } else {
      f.params = filter.mean().segment<3>(b.offset);
      f.covariance = filter.CovarianceBlock(b.offset, 3);
    }
    out.push_back(f);
  }
  return out;
}

}  // namespace irslam::slam
