#include "slam/corner_init.h"

#include "slam/feature_init.h"
#include "slam/range_noise.h"

namespace irslam::slam {

CornerAugmentation AddCornerFromLine(EkfSlam& f, const MapLine& known, CornerType type,
                                     CornerSegment known_segment, int sensor, double range_m) {
  // Copy what is needed of the known line: augmentation reallocates the blocks.
  const StateBlock source = *known.block;
  const bool from_wall = source.kind == StateKind::kWall;
  const Eigen::Vector2d wall = known.wall;
  const Eigen::MatrixXd J_source = known.J.leftCols(source.dim);
  const Vec2 source_corner = known.a;
  const Vec2 known_a = known.a, known_b = known.b;

  const Eigen::Vector3d pose = f.mean().head<3>();
  const SensorModel& model = f.robot().sensors[sensor];
  const HitPoint hit = ComputeHitPoint(pose, model, range_m);
  const CornerInit init = InitCornerFromWall(wall, hit.point, type, known_segment);

  Eigen::MatrixXd G_x = Eigen::MatrixXd::Zero(3, f.state_size());
  G_x.leftCols<3>() = init.J_point * hit.J_pose;
  G_x.middleCols(source.offset, source.dim) = init.J_wall * J_source;
  const Eigen::Vector3d g_z = init.J_point * hit.J_range;
  const Eigen::Matrix3d measurement_cov = g_z * g_z.transpose() * RangeVariance(model, range_m);
  const StateKind kind =
      type == CornerType::kConcave ? StateKind::kConcaveCorner : StateKind::kConvexCorner;

  CornerAugmentation out;
  out.known_segment = known_segment;
  out.new_segment = OtherSegment(known_segment);
  out.corner_id = f.AddFeature(kind, init.corner, G_x, measurement_cov);

  const Vec2 corner_point{init.corner(0), init.corner(1)};
  if (from_wall) {
    // W's observed extent, measured from the corner point along the segment it becomes.
    const Vec2 u = UnitVector(wall(1));
    const double s_c = Dot(u, corner_point);
    const bool segment_runs_along_wall =
        (type == CornerType::kConcave) == (known_segment == CornerSegment::kA);
    const double known_extent = segment_runs_along_wall ? Dot(u, known_b) - s_c
                                                        : s_c - Dot(u, known_a);
    f.ExtendExtent(out.corner_id, known_segment, known_extent);
  } else {
    // Chaining: the shared segment runs between the two corner points, closed at both.
    out.source_corner_id = source.id;
    out.closed_length_m = Distance(corner_point, source_corner);
    f.ExtendExtent(out.corner_id, known_segment, out.closed_length_m);
    const StateBlock* s = f.Find(source.id);
    f.SetExtent(source.id,
                known.segment == CornerSegment::kA ? out.closed_length_m : s->extent_min_m,
                known.segment == CornerSegment::kB ? out.closed_length_m : s->extent_max_m);
  }
  const BeamObservation obs = f.PredictBeam(out.corner_id, out.new_segment, sensor, range_m);
  f.ExtendExtent(out.corner_id, out.new_segment, obs.along_m);
  if (from_wall) {
    f.RemoveState(source.id);
    out.absorbed_wall_id = source.id;
  }
  return out;
}

}  // namespace irslam::slam
