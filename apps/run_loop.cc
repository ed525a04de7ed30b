#include "apps/run_loop.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <cmath>

#include "core/random.h"
#include "slam/dead_reckoning.h"
#include "slam/oracle_ekf.h"
#include "slam/scenario/scenario_estimator.h"
#include "engine/make_controller.h"
#include "worlds/true_map.h"

namespace irslam::app {
namespace {

Cov3 UpperTriangle(const Eigen::Matrix3d& P) {
  return {P(0, 0), P(0, 1), P(0, 2), P(1, 1), P(1, 2), P(2, 2)};
}

slam::OracleTopology MakeTopology(const worlds::TrueMap& map) {
  slam::OracleTopology topology;
  for (const worlds::TrueCorner& c : map.corners) {
    topology.corners.push_back({c.wall_in, c.wall_out, c.concave, c.right_angle});
  }
  return topology;
}

// A true corner counts as seen once valid beams have hit both of its walls within this
// distance of the vertex: close enough that the readings show the corner's shape.
constexpr double kCornerSeenRadius_m = 0.5;

}  // namespace

std::string_view Name(EstimatorKind kind) {
  switch (kind) {
    case EstimatorKind::kNone: return "none";
    case EstimatorKind::kEkf: return "ekf";
    case EstimatorKind::kFej: return "fej";
    case EstimatorKind::kOc: return "oc";
  }
  return "?";
}

std::string_view Name(AssociationKind kind) {
  return kind == AssociationKind::kOracle ? "oracle" : "scenario";
}

EstimatorKind ParseEstimatorKind(std::string_view name) {
  for (EstimatorKind k :
       {EstimatorKind::kNone, EstimatorKind::kEkf, EstimatorKind::kFej, EstimatorKind::kOc}) {
    if (name == Name(k)) return k;
  }
  throw std::invalid_argument("estimator \"" + std::string(name) +
                              "\": expected one of none, ekf, fej, oc");
}

AssociationKind ParseAssociationKind(std::string_view name) {
  for (AssociationKind k : {AssociationKind::kOracle, AssociationKind::kScenario}) {
    if (name == Name(k)) return k;
  }
  throw std::invalid_argument("association \"" + std::string(name) +
                              "\": expected one of oracle, scenario");
}

slam::EstimatorDef MakeEstimatorDef(const worlds::World& world, const RunConfig& config) {
  slam::EstimatorDef def;
  def.jacobians = config.estimator == EstimatorKind::kEkf  ? slam::JacobianMode::kStandard
                  : config.estimator == EstimatorKind::kOc ? slam::JacobianMode::kObservabilityConstrained
                                                           : slam::JacobianMode::kFej;
  def.robot.wheel_radius_m = world.robot.wheel_radius_m;
  def.robot.wheel_base_m = world.robot.wheel_base_m * config.wheel_base_scale;
  def.robot.counts_per_rev = world.robot.encoder_counts_per_rev;
  for (const worlds::IrSensorDef& s : world.robot.sensors) {
    slam::SensorModel m;
    m.robot_from_sensor = s.robot_from_sensor;
    m.min_range_m = s.min_range_m;
    m.max_range_m = s.max_range_m;
    m.noise_rel = s.noise_rel;
    if (config.model_spot) {  // the spot's width is on the sensor's datasheet
      m.fan_rays = s.fan_rays;
      m.fan_aperture_rad = s.fan_aperture_rad;
    }
    def.robot.sensors.push_back(m);
  }
  def.start = world.start;
  // With the radius errors as states the noise is the white part only.
  def.odometry = config.odometry_noise.value_or(
      config.estimate_wheels ? kCalibratedWhiteOdometryNoise : kCalibratedOdometryNoise);
  if (config.estimate_wheels) def.odometry.wheel_scale_sigma_rel = config.wheel_radius_tolerance_rel;
  def.odometry.contact_slip_sigma_rel = config.contact_slip_sigma_rel;
  def.odometry.contact_slip_correlation = config.contact_slip_correlation;
  def.odometry.contact_impact_heading_sigma_rad = config.contact_impact_heading_sigma_rad;
  def.odometry.contact_impact_along_sigma_m = config.contact_impact_along_sigma_m;
  def.odometry.count_quantisation = config.model_quantisation;
  def.scenario = config.scenario;
  def.wall_init = config.wall_init;
  def.rectilinear = config.rectilinear;
  def.compressed = config.compressed_filter;
  return def;
}

RunResult Run(const worlds::World& world, const RunConfig& config, const StepObserver& observer,
              const std::function<void(double)>& progress, const RunPlugins& plugins,
              StepStorage storage) {
  const auto wall_start = std::chrono::steady_clock::now();
  engine::SimulationDef sim_def;
  sim_def.physics_rate_hz = config.physics_rate_hz;
  sim_def.seed = config.seed;
  RandomStream wheel_radius(config.seed, "wheel_radius");
  sim_def.wheel_radius_error_left = config.wheel_radius_tolerance_rel * wheel_radius.Gaussian();
  sim_def.wheel_radius_error_right = config.wheel_radius_tolerance_rel * wheel_radius.Gaussian();
  engine::Simulation sim(world, sim_def);
  std::unique_ptr<engine::Controller> controller =
      plugins.controller ? plugins.controller(world.robot, config.seed)
                         : engine::MakeController(config.controller, world.robot, config.seed);
  if (!controller) throw std::invalid_argument("RunPlugins::controller returned no controller");

  // The simulation fills in the default sensors when the world names none.
  const slam::EstimatorDef est_def = MakeEstimatorDef(sim.world(), config);
  std::unique_ptr<slam::Estimator> dead_reckoning = slam::MakeDeadReckoning(est_def);
  std::unique_ptr<slam::Estimator> estimator;
  if (plugins.estimator) {
    estimator = plugins.estimator(est_def);
    if (!estimator) throw std::invalid_argument("RunPlugins::estimator returned no estimator");
  } else if (config.estimator != EstimatorKind::kNone) {
    if (config.association == AssociationKind::kOracle) {
      estimator = slam::MakeOracleEkf(est_def, MakeTopology(sim.true_map()));
    } else {
      estimator = slam::MakeScenarioEkf(est_def);
    }
  }

  const worlds::TrueMap& true_map = sim.true_map();
  RunResult result;
  result.wall_seen.assign(true_map.walls.size(), false);
  result.corner_seen.assign(true_map.corners.size(), false);
  // Per corner: hit near the vertex on wall_in (bit 0) and on wall_out (bit 1).
  std::vector<int> corner_hits(true_map.corners.size(), 0);
  // Per wall: where along it the beams hit.
  std::vector<std::vector<double>> wall_hits(true_map.walls.size());

  const double frame_dt_s = 1.0 / world.robot.encoder_rate_hz;
  const auto num_frames = static_cast<std::int64_t>(std::llround(config.duration_s / frame_dt_s));
  const bool keep_steps = storage == StepStorage::kKeep;
  if (keep_steps) result.steps.reserve(static_cast<std::size_t>(num_frames));

  SensorFrame frame;  // the controller sees the previous frame's readings
  std::vector<slam::OracleLabel> labels;
  for (std::int64_t k = 0; k < num_frames; ++k) {
    const engine::WheelCommand command = controller->Command(frame);
    frame = sim.Step(command);
    const engine::TruthFrame& truth = sim.truth();

    dead_reckoning->Predict(frame.ticks_left, frame.ticks_right);
    if (estimator) {
      estimator->SetBumper(frame.bumper);
      estimator->Predict(frame.ticks_left, frame.ticks_right);
    }
    if (frame.has_scan()) {
      labels.assign(frame.ranges.size(), {});
      std::vector<int>& scan_labels = result.scan_labels.emplace_back(frame.ranges.size(), -2);
      for (std::size_t i = 0; i < frame.ranges.size() && i < truth.beams.size(); ++i) {
        const engine::BeamTruth& beam = truth.beams[i];
        if (!frame.ranges[i].valid()) continue;
        scan_labels[i] = beam.hit ? beam.true_wall : -1;
        if (!beam.hit) continue;
        labels[i].true_wall = beam.true_wall;
        if (beam.true_wall < 0) continue;
        result.wall_seen[beam.true_wall] = true;
        const worlds::TrueWall& hit_wall = true_map.walls[beam.true_wall];
        wall_hits[beam.true_wall].push_back(
            Dot((hit_wall.b - hit_wall.a) / hit_wall.length_m(), beam.point - hit_wall.a));
        for (std::size_t c = 0; c < true_map.corners.size(); ++c) {
          const worlds::TrueCorner& corner = true_map.corners[c];
          if (Distance(corner.p, beam.point) > kCornerSeenRadius_m) continue;
          if (beam.true_wall == corner.wall_in) corner_hits[c] |= 1;
          if (beam.true_wall == corner.wall_out) corner_hits[c] |= 2;
        }
      }
      if (estimator) {
        // Ground-truth labels only for the built-in oracle association, never for a plug-in.
        const bool oracle = !plugins.estimator && config.association == AssociationKind::kOracle;
        estimator->Update(frame.ranges, oracle ? &labels : nullptr);
      }
    }

    StepRecord record;
    record.time_s = truth.time_s;
    record.truth = truth.pose;
    record.dead_reckoning = dead_reckoning->pose();
    record.dead_reckoning_cov = UpperTriangle(dead_reckoning->pose_covariance());
    const slam::Estimator& best = estimator ? *estimator : *dead_reckoning;
    record.estimate = best.pose();
    record.estimate_cov = UpperTriangle(best.pose_covariance());
    record.ticks_left = frame.ticks_left;
    record.ticks_right = frame.ticks_right;
    record.bumper = frame.bumper;
    record.ranges = frame.ranges;
    ++result.step_count;
    if (keep_steps) result.steps.push_back(std::move(record));
    const StepRecord& step = keep_steps ? result.steps.back() : record;
    if (estimator) result.hypotheses_max = std::max(result.hypotheses_max, estimator->hypotheses());

    if (observer) observer(StepView{sim, *dead_reckoning, estimator.get(), step, result.steps});
    if (progress && (k % 1000 == 0 || k + 1 == num_frames)) {
      progress(static_cast<double>(k + 1) / static_cast<double>(num_frames));
    }
  }

  for (std::size_t c = 0; c < corner_hits.size(); ++c) result.corner_seen[c] = corner_hits[c] == 3;
  result.wall_seen_intervals.resize(wall_hits.size());
  for (std::size_t w = 0; w < wall_hits.size(); ++w) {
    std::vector<double>& hits = wall_hits[w];
    std::sort(hits.begin(), hits.end());
    auto& intervals = result.wall_seen_intervals[w];
    for (double t : hits) {
      const double lo = t - kSeenHalfWidth_m, hi = t + kSeenHalfWidth_m;
      if (!intervals.empty() && lo <= intervals.back().second) {
        intervals.back().second = std::max(intervals.back().second, hi);
      } else {
        intervals.push_back({lo, hi});
      }
    }
  }
  if (estimator) {
    result.map = estimator->map();
    result.counters = estimator->counters();
    result.decisions = estimator->decisions();
    result.estimator_name = std::string(estimator->name());
    result.estimator_plugged = static_cast<bool>(plugins.estimator);
  }
  result.physics_steps = sim.physics_steps();
  result.distance_m = sim.distance_m();
  result.bumps = sim.bumps();
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace irslam::app
