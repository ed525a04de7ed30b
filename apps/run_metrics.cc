#include "apps/run_metrics.h"

namespace irslam::app {

slam::TrueMapRef MakeTrueMapRef(const worlds::TrueMap& map, const std::vector<bool>& wall_seen,
                                const std::vector<bool>& corner_seen) {
  slam::TrueMapRef ref;
  for (std::size_t i = 0; i < map.walls.size(); ++i) {
    const worlds::TrueWall& w = map.walls[i];
    ref.walls.push_back({w.a, w.b, w.phi_rad, w.r_m, i < wall_seen.size() && wall_seen[i]});
  }
  for (std::size_t i = 0; i < map.corners.size(); ++i) {
    const worlds::TrueCorner& c = map.corners[i];
    ref.corners.push_back({c.p, c.concave, c.right_angle, c.phi_c_rad,
                           i < corner_seen.size() && corner_seen[i]});
  }
  return ref;
}

RunMetrics ComputeMetrics(const worlds::World& world, const worlds::TrueMap& true_map,
                          const RunConfig& config, const RunResult& result) {
  RunMetrics m;
  m.world = world.name;
  m.seed = config.seed;
  m.duration_s = result.steps.empty() ? 0.0 : result.steps.back().time_s;
  m.physics_steps = result.physics_steps;
  m.wall_time_s = result.wall_time_s;
  m.realtime_factor = result.wall_time_s > 0 ? m.duration_s / result.wall_time_s : 0.0;
  m.distance_m = result.distance_m;
  m.bumps = result.bumps;
  m.walls_true = static_cast<int>(true_map.walls.size());
  m.corners_true = static_cast<int>(true_map.corners.size());

  double seen_length = 0.0, total_length = 0.0;
  for (std::size_t i = 0; i < true_map.walls.size(); ++i) {
    total_length += true_map.walls[i].length_m();
    if (result.wall_seen[i]) seen_length += true_map.walls[i].length_m();
  }
  m.boundary_seen_fraction = total_length > 0 ? seen_length / total_length : 0.0;

  std::vector<slam::TrajectorySample> dr, est;
  dr.reserve(result.steps.size());
  est.reserve(result.steps.size());
  for (const StepRecord& s : result.steps) {
    dr.push_back({s.time_s, s.truth, s.dead_reckoning, ToMatrix(s.dead_reckoning_cov)});
    est.push_back({s.time_s, s.truth, s.estimate, ToMatrix(s.estimate_cov)});
  }
  m.odometry = slam::EvaluateTrajectory(dr, kAneesSkip_s);
  if (config.estimator != "none") {
    m.slam = slam::EvaluateTrajectory(est, kAneesSkip_s);
    m.estimator = config.estimator;
    m.association = config.association;
    m.hypotheses_max = result.hypotheses_max;
    m.map = slam::EvaluateMap(result.map,
                              MakeTrueMapRef(true_map, result.wall_seen, result.corner_seen));
    m.counters = result.counters;
  }
  return m;
}

}  // namespace irslam::app
