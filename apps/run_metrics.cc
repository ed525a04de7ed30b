#include "apps/run_metrics.h"

#include <cmath>

#include "core/angle.h"

namespace irslam::app {
namespace {

// The infinite line {p : n(φ)·p = r} a committed beam was put on.
struct Line {
  double r_m, phi_rad;
};

std::optional<Line> DecisionLine(const slam::BeamDecision& d, const std::vector<slam::MapFeature>& map) {
  using Kind = slam::BeamDecision::Kind;
  for (const slam::MapFeature& f : map) {
    if (f.id != d.feature_id) continue;
    if (f.type == slam::MapFeature::Type::kWall) return Line{f.params[0], f.params[1]};
    const Vec2 c{f.params[0], f.params[1]};
    const double phi = d.kind == Kind::kCornerB ? f.params[2] + 0.5 * kPi : f.params[2];
    return Line{Dot(Perp(UnitVector(phi)), c), phi};
  }
  return std::nullopt;
}

// Same line as the true wall, orientation-free, within the map matching gates.
bool SameLine(const Line& line, const worlds::TrueWall& wall, const slam::MapMatchOptions& gates) {
  const double angle = std::abs(WrapAngle(2.0 * (line.phi_rad - wall.phi_rad))) / 2.0;
  const Vec2 mid = 0.5 * (wall.a + wall.b);
  const double offset = std::abs(Dot(Perp(UnitVector(line.phi_rad)), mid) - line.r_m);
  return angle <= gates.max_wall_angle_rad && offset <= gates.max_wall_offset_m;
}

AssociationConfusion ScoreDecisions(const RunResult& result, const worlds::TrueMap& true_map) {
  using Kind = slam::BeamDecision::Kind;
  AssociationConfusion c;
  const slam::MapMatchOptions gates;
  for (const slam::BeamDecision& d : result.decisions) {
    if (d.scan < 0 || d.scan >= static_cast<std::int64_t>(result.scan_labels.size())) continue;
    const std::vector<int>& labels = result.scan_labels[static_cast<std::size_t>(d.scan)];
    if (d.sensor < 0 || d.sensor >= static_cast<int>(labels.size())) continue;
    const int label = labels[static_cast<std::size_t>(d.sensor)];
    if (label == -2) continue;  // not a valid reading
    ++c.beams;
    const bool on_wall = label >= 0;
    switch (d.kind) {
      case Kind::kDropped: ++c.dropped; break;
      case Kind::kClutter: ++(on_wall ? c.wall_as_clutter : c.clutter_as_clutter); break;
      case Kind::kNewWall:
      case Kind::kNewCorner:
        ++c.new_feature;
        if (!on_wall) ++c.new_feature_on_clutter;
        break;
      case Kind::kKnownWall:
      case Kind::kCornerA:
      case Kind::kCornerB: {
        if (!on_wall) {
          ++c.clutter_as_feature;
          break;
        }
        const std::optional<Line> line = DecisionLine(d, result.map);
        const bool correct = line && SameLine(*line, true_map.walls[static_cast<std::size_t>(label)], gates);
        ++(correct ? c.feature_correct : c.feature_wrong);
        break;
      }
    }
  }
  return c;
}

}  // namespace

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
                           i < corner_seen.size() && corner_seen[i]});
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
    m.map = slam::EvaluateMap(result.map,
                              MakeTrueMapRef(true_map, result.wall_seen, result.corner_seen,
                                             result.wall_seen_intervals));
    m.counters = result.counters;
    if (!result.estimator_plugged && config.association == AssociationKind::kScenario) {
      m.confusion = ScoreDecisions(result, true_map);
    }
  }
  return m;
}

}  // namespace irslam::app
