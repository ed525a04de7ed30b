#include "apps/run_metrics.h"

#include <cmath>

#include "core/angle.h"

namespace irslam::app {

slam::TrueMapRef MakeTrueMapRef(
    const worlds::TrueMap& map, const std::vector<bool>& wall_seen,
    const std::vector<bool>& corner_seen,
    const std::vector<std::vector<std::pair<double, double>>>& wall_seen_intervals) {
  slam::TrueMapRef ref;
  for (std::size_t i = 0; i < map.walls.size(); ++i) {
    const worlds::TrueWall& w = map.walls[i];
    ref.walls.push_back({w.a, w.b, w.phi_rad, w.r_m, i < wall_seen.size() && wall_seen[i],
                         i < wall_seen_intervals.size() ? wall_seen_intervals[i]
                                                        : std::vector<std::pair<double, double>>{}});
  }
  for (std::size_t i = 0; i < map.corners.size(); ++i) {
    const worlds::TrueCorner& c = map.corners[i];
    ref.corners.push_back({c.p, c.concave, c.right_angle, c.phi_c_rad,
                           i < corner_seen.size() && corner_seen[i], c.wall_in, c.wall_out});
  }
  return ref;
}

StepMetrics::StepMetrics(const worlds::World& world) : coverage_(world) {}

void StepMetrics::Add(const StepRecord& s) {
  odometry_.Add({s.time_s, s.truth, s.dead_reckoning, ToMatrix(s.dead_reckoning_cov)});
  estimate_.Add({s.time_s, s.truth, s.estimate, ToMatrix(s.estimate_cov)});
  coverage_.Add(s);
  last_time_s_ = s.time_s;
}

RunMetrics ComputeMetrics(const worlds::World& world, const worlds::TrueMap& true_map,
                          const RunConfig& config, const RunResult& result) {
  StepMetrics steps(world);
  for (const StepRecord& s : result.steps) steps.Add(s);
  return ComputeMetrics(world, true_map, config, result, steps);
}

RunMetrics ComputeMetrics(const worlds::World& world, const worlds::TrueMap& true_map,
                          const RunConfig& config, const RunResult& result,
                          const StepMetrics& steps) {
  RunMetrics m;
  m.world = world.name;
  m.seed = config.seed;
  m.duration_s = steps.steps() == 0 ? 0.0 : steps.last_time_s_;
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
  m.coverage = steps.coverage_.Finish();
  m.odometry = steps.odometry_.Finish();
  if (config.estimator != EstimatorKind::kNone || result.estimator_plugged) {
    m.slam = steps.estimate_.Finish();
    m.estimator = result.estimator_plugged ? result.estimator_name : std::string(Name(config.estimator));
    // A plugged estimator associates beams its own way.
    m.association = result.estimator_plugged ? "own" : std::string(Name(config.association));
    m.hypotheses_max = result.hypotheses_max;
    const slam::TrueMapRef truth = MakeTrueMapRef(true_map, result.wall_seen, result.corner_seen,
                                                  result.wall_seen_intervals);
    m.map = slam::EvaluateMap(result.map, truth);
    m.counters = result.counters;
    if (!result.estimator_plugged && config.association == AssociationKind::kScenario) {
      m.confusion = slam::ScoreAssociation(result.decisions, result.scan_labels, truth, &result.map);
    }
  }
  return m;
}

}  // namespace irslam::app
