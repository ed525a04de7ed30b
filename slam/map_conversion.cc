#include "slam/map_conversion.h"

namespace irslam::slam {

std::vector<MapFeature> MapOfFilter(const EkfSlam& filter) {
  std::vector<MapFeature> out;
  for (const StateBlock& b : filter.blocks()) {
    if (b.kind == StateKind::kPoseClone) continue;
    MapFeature f;
    f.id = b.id;
    f.type = b.kind == StateKind::kWall            ? MapFeature::Type::kWall
             : b.kind == StateKind::kConcaveCorner ? MapFeature::Type::kConcaveCorner
                                                   : MapFeature::Type::kConvexCorner;
    f.params.head(b.dim) = filter.mean().segment(b.offset, b.dim);
    f.covariance.topLeftCorner(b.dim, b.dim) =
        filter.covariance().block(b.offset, b.offset, b.dim, b.dim);
    f.extent_min = b.extent_min_m;
    f.extent_max = b.extent_max_m;
    out.push_back(f);
  }
  return out;
}

}  // namespace irslam::slam
