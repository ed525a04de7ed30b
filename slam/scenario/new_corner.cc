#include "slam/scenario/new_corner.h"

#include "slam/corner_init.h"
#include "slam/map_lines.h"

namespace irslam::slam::scenario {

int InitCorner(ScenarioBranch& branch, const BeamCandidate& c, int sensor, double range_m) {
  EkfSlam& f = branch.filter;
  const StateBlock* source = f.Find(c.wall_id);
  if (source == nullptr) return -1;
  const MapLine known =
      MapLineOf(f, *source, c.from_corner ? c.source_segment : CornerSegment::kA);
  const CornerAugmentation added =
      AddCornerFromLine(f, known, c.corner_type, c.wall_segment, sensor, range_m);
  if (added.source_corner_id >= 0) {
    branch.closed_segments.insert({added.source_corner_id, c.source_segment});
    branch.closed_segments.insert({added.corner_id, c.wall_segment});
  }
  if (added.absorbed_wall_id >= 0) {
    branch.walls_absorbed.push_back({added.absorbed_wall_id, added.corner_id, c.wall_segment});
  }
  ++branch.corners_initialised;
  return added.corner_id;
}

}  // namespace irslam::slam::scenario
