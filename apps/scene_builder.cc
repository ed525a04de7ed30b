#include "apps/scene_builder.h"

#include <cmath>

#include "render/world_preview.h"

namespace irslam::app {
namespace {

// Paths are drawn from every 5th step (20 Hz): smooth at any zoom, cheap to draw.
constexpr std::size_t kPathStride = 5;

render::Cov2 PositionCov(const Cov3& c) { return {c[0], c[1], c[3]}; }

}  // namespace

SceneBuilder::SceneBuilder(const worlds::World& world, bool with_estimate, bool scenario)
    : world_(world), with_estimate_(with_estimate), scenario_(scenario) {
  base_ = render::MakeWorldPreview(world);
  // A run frame shows the world as the robot meets it: no true-map overlay, no grid.
  base_.true_walls.clear();
  base_.true_corners.clear();
  base_.grid = false;
  base_.start_pose.reset();
  base_.robot_radius_m = world.robot.radius_m;
  base_.overlay = {};
  base_.overlay.title = world.name;
}

struct SceneBuilder::Trace {
  explicit Trace(const worlds::World& world) : coverage(world) {}
  void Add(const StepRecord& s) {
    if (count % kPathStride == 0) {
      true_path.push_back(s.truth.translation());
      dead_reckoning_path.push_back(s.dead_reckoning.translation());
      estimated_path.push_back(s.estimate.translation());
    }
    last.time_s = s.time_s;  // the poses and covariance (the readings are not drawn)
    last.truth = s.truth;
    last.dead_reckoning = s.dead_reckoning;
    last.dead_reckoning_cov = s.dead_reckoning_cov;
    last.estimate = s.estimate;
    last.estimate_cov = s.estimate_cov;
    ++count;
    coverage.Visit(s.truth.translation());
  }
  std::vector<Vec2> true_path, dead_reckoning_path, estimated_path;  // every kPathStride-th step
  StepRecord last;
  std::size_t count{0};
  CoverageTracker coverage;
};

SceneBuilder::~SceneBuilder() = default;

void SceneBuilder::Add(const StepRecord& step) {
  if (!live_) live_ = std::make_unique<Trace>(world_);
  live_->Add(step);
}

void SceneBuilder::AddPaths(const Trace& trace, bool with_estimate, render::Scene* scene) {
  scene->true_path.insert(scene->true_path.end(), trace.true_path.begin(), trace.true_path.end());
  scene->dead_reckoning_path.insert(scene->dead_reckoning_path.end(),
                                    trace.dead_reckoning_path.begin(), trace.dead_reckoning_path.end());
  if (with_estimate) {
    scene->estimated_path.insert(scene->estimated_path.end(), trace.estimated_path.begin(),
                                 trace.estimated_path.end());
  }
  if (trace.count > 0) {
    scene->true_path.push_back(trace.last.truth.translation());
    scene->dead_reckoning_path.push_back(trace.last.dead_reckoning.translation());
    if (with_estimate) scene->estimated_path.push_back(trace.last.estimate.translation());
  }
}

void SceneBuilder::AddMap(const std::vector<slam::MapFeature>& map, render::Scene* scene) {
  for (const slam::MapFeature& f : map) {
    if (f.type == slam::MapFeature::Type::kWall) {
      render::EstimatedWall w;
      w.r_m = f.params[0];
      w.phi_rad = f.params[1];
      w.s_begin_m = f.extent_min;
      w.s_end_m = f.extent_max;
      w.cov_r_phi = render::Cov2{f.covariance(0, 0), f.covariance(0, 1), f.covariance(1, 1)};
      scene->estimated_walls.push_back(w);
    } else {
      // The corner's two segments, drawn as walls over their observed lengths (extent_min:
      // along A from c, extent_max: along B from c), with free space on each wall's left.
      const Vec2 vertex{f.params[0], f.params[1]};
      const double phi_c = f.params[2];
      const bool concave = f.type == slam::MapFeature::Type::kConcaveCorner;
      const Vec2 along_a = UnitVector(phi_c), along_b = UnitVector(phi_c + 0.5 * kPi);
      for (const auto& [direction, length] : {std::pair{along_a, f.extent_min}, std::pair{along_b, f.extent_max}}) {
        if (!(length > 0.0)) continue;
        // Segment A of a concave corner has free space to its left going away from c; the
        // others are the mirror cases.
        const bool away = concave == (direction == along_a);
        const Vec2 from = away ? vertex : vertex + length * direction;
        const Vec2 to = away ? vertex + length * direction : vertex;
        const double phi = std::atan2(to.y - from.y, to.x - from.x);
        render::EstimatedWall w;
        w.phi_rad = phi;
        w.r_m = Dot(Perp(UnitVector(phi)), from);
        w.s_begin_m = Dot(UnitVector(phi), from);
        w.s_end_m = Dot(UnitVector(phi), to);
        scene->estimated_walls.push_back(w);
      }
      render::EstimatedCorner c;
      c.p = vertex;
      c.phi_c_rad = f.params[2];
      c.concave = f.type == slam::MapFeature::Type::kConcaveCorner;
      c.cov_xy = render::Cov2{f.covariance(0, 0), f.covariance(0, 1), f.covariance(1, 1)};
      scene->estimated_corners.push_back(c);
    }
  }
}

render::CoverageLayer SceneBuilder::Layer(const CoverageGrid& grid, double fraction) {
  render::CoverageLayer layer;
  layer.origin = grid.origin;
  layer.cell_m = grid.cell_m;
  layer.nx = grid.nx;
  layer.ny = grid.ny;
  layer.cells = grid.cells;  // same cell codes (CoverageGrid::Cell = render::CoverageLayer::Cell)
  layer.fraction = fraction;
  return layer;
}

render::Scene SceneBuilder::Build(const StepView& view, std::optional<double> speedup) const {
  render::Scene scene = base_;
  if (!live_) live_ = std::make_unique<Trace>(world_);
  while (live_->count < view.steps.size()) live_->Add(view.steps[live_->count]);
  scene.coverage = Layer(live_->coverage.grid(), live_->coverage.fraction());
  const engine::TruthFrame& truth = view.sim.truth();
  scene.robot = truth.pose;
  const auto& sensors = world_.robot.sensors;
  // The beams of the latest scan, drawn from the robot's current pose.
  for (std::size_t i = 0; i < truth.beams.size() && i < sensors.size(); ++i) {
    const Pose2 world_from_sensor = truth.pose * sensors[i].robot_from_sensor;
    const Vec2 from = world_from_sensor.translation();
    const engine::BeamTruth& beam = truth.beams[i];
    const Vec2 to = beam.hit ? beam.point
                             : from + sensors[i].max_range_m * UnitVector(world_from_sensor.theta_rad);
    scene.rays.push_back({from, to, beam.hit});
  }
  const bool with_estimate = view.slam != nullptr;
  AddPaths(*live_, with_estimate, &scene);
  if (live_->count > 0) AddLatest(live_->last, with_estimate, &scene);
  if (with_estimate) {
    AddMap(view.slam->map(), &scene);
    if (scenario_) scene.overlay.hypotheses = view.slam->hypotheses();
  }
  scene.overlay.speedup = speedup;
  return scene;
}

void SceneBuilder::AddLatest(const StepRecord& last, bool with_estimate, render::Scene* scene) {
  scene->overlay.time_s = last.time_s;
  scene->overlay.odometry_position_error_m =
      Distance(last.truth.translation(), last.dead_reckoning.translation());
  if (!with_estimate) return;
  scene->estimated_pose = last.estimate;
  scene->estimated_pose_cov_xy = PositionCov(last.estimate_cov);
  scene->estimated_heading_var_rad2 = last.estimate_cov[5];
  scene->overlay.slam_position_error_m = Distance(last.truth.translation(), last.estimate.translation());
  scene->overlay.slam_heading_error_rad =
      std::abs(WrapAngle(last.estimate.theta_rad - last.truth.theta_rad));
}

render::Scene SceneBuilder::BuildFinal(const RunResult& result) const {
  render::Scene scene = base_;
  std::unique_ptr<Trace> kept;
  if (!result.steps.empty() || !live_) {
    kept = std::make_unique<Trace>(world_);
    for (const StepRecord& s : result.steps) kept->Add(s);
  }
  const Trace& trace = kept ? *kept : *live_;
  scene.coverage = Layer(trace.coverage.grid(), trace.coverage.fraction());
  const bool with_estimate = with_estimate_;
  AddPaths(trace, with_estimate, &scene);
  if (trace.count > 0) {
    scene.robot = trace.last.truth;
    AddLatest(trace.last, with_estimate, &scene);
  }
  AddMap(result.map, &scene);
  if (scenario_ && with_estimate) scene.overlay.hypotheses = result.hypotheses_max;
  return scene;
}

}  // namespace irslam::app
