// The closed loop of one run: Box2D physics → the robot's sensors → estimator(s), with
// ground truth kept beside them for evaluation and drawing only.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/pose2.h"
#include "core/sensor_frame.h"
#include "engine/controller.h"
#include "engine/simulation.h"
#include "slam/estimator.h"
#include "slam/estimator_def.h"
#include "worlds/world.h"

namespace irslam::app {

// The odometry noise the estimators use by default, re-derived by (README, "Odometry noise
// calibration"; tests/apps/odometry_calibration_test.cc checks it on other seeds)
//   irslam calibrate-odometry worlds/rectangle.json worlds/l_room.json worlds/wet_patch.json
//                             worlds/furniture_room.json worlds/two_rooms.json
// with its defaults: wall following at 0.1, 0.2 and 0.3 m/s, wheel tolerance 0.1 %, error
// windows of 5 s (about 1 m of travel).
// The wheels' errors are correlated (the same command prints ρ = 0.48), but the default
// leaves ρ = 0: with it the consistency runs' seeds 1000–1049 land mid-band (FEJ ANEES 2.97)
// while seeds 1–50 become overconfident (4.50, 9 % of steps in band; L-room 5.23) — the
// per-run radius bias in these errors is independent per wheel, not common-mode.
inline constexpr slam::OdometryNoise kCalibratedOdometryNoise{0.0299, 0.0066};
// The white part alone, for an estimator that estimates the wheel radius errors
// (RunConfig::estimate_wheels): the same command with --remove-wheel-bias, which takes each
// run's radius error (median over its 5 s windows) out of the count error before the fit;
// there the wheels' white errors correlate with ρ = 0.573 (common-mode slip; since issue 10
// signed along each wheel's rotation, slam/motion_model.h). These windows include the
// furniture room's bump episodes, which the contact slip model covers as well: with
// --skip-contact the same worlds give a_u 0.0073, b_u 0.0049, ρ 0.078. A re-derivation with a
// per-turn term over both controllers (README, "Odometry realism and noise calibration":
// a_u 0.0065, b_u 0.0009, c_u 0.150, ρ 0.531) is more consistent in mc but less accurate in the
// apartments, so it is an option (config key estimator.odometry_noise), not this default.
inline constexpr slam::OdometryNoise kCalibratedWhiteOdometryNoise{0.0212, 0.0008, 0.0, 0.0, 0.573};
// The effective wheel base over the nominal one, the estimator's default (and so its dead
// reckoning's): the body turns 0.057 % less than the counts say at the nominal wheel base
// (the caster's rolling resistance holds every turn back), measured with ideal wheels by
//   irslam calibrate-odometry worlds/rectangle.json worlds/l_room.json worlds/furniture_room.json
//       worlds/two_rooms.json worlds/wet_patch.json --runs 3 --duration 300 --skip-contact
//       --wheel-tolerance 0 --controllers wall-follow,vacuum --speeds 0.2
// (1.00057 on seeds 1–3 and on 50–52; every world and controller alone 1.0005–1.0010; the
// apartments of the calibration above 1.00056). README "Odometry realism and noise calibration".
// The noise constants above were fitted with the nominal wheel base; with this one the same
// commands give a_u, b_u within 0.0004 of them.
inline constexpr double kCalibratedWheelBaseScale = 1.00057;

// Which estimator runs beside dead reckoning, and how it associates beams with features.
enum class EstimatorKind { kNone, kEkf, kFej, kOc };  // "none" | "ekf" | "fej" | "oc"
enum class AssociationKind { kOracle, kScenario };  // "oracle" | "scenario"

std::string_view Name(EstimatorKind kind);
std::string_view Name(AssociationKind kind);
// The kind a name stands for; throws std::invalid_argument naming the valid names otherwise.
EstimatorKind ParseEstimatorKind(std::string_view name);
AssociationKind ParseAssociationKind(std::string_view name);

// Everything that defines a run besides the world.
struct RunConfig {
  // The seed and the physics rate default to the simulation's own (engine/simulation.h): one
  // source of defaults for the library, the program and config.json.
  std::uint64_t seed{engine::SimulationDef{}.seed};
  double duration_s{600.0};
  double physics_rate_hz{engine::SimulationDef{}.physics_rate_hz};
  // Manufacturing tolerance of the wheel radii: each run's robot has its own true radii
  // r·(1 + ε_L), r·(1 + ε_R) with ε ~ N(0, tolerance²) drawn from the run's "wheel_radius"
  // stream, unknown to the estimator (it uses the nominal r). 0.1 % is a consumer robot
  // after a factory odometry calibration (Borenstein & Feng's UMBmark residuals are of this
  // order); it is the systematic odometry error on top of physical slip.
  double wheel_radius_tolerance_rel{0.001};
  // The estimator's odometry noise σ_u = a_u·|u| + b_u (counts); unset: the values
  // re-derived by `irslam calibrate-odometry` (apps/odometry_calibration.h) for the mode —
  // kCalibratedOdometryNoise, or kCalibratedWhiteOdometryNoise with estimate_wheels.
  std::optional<slam::OdometryNoise> odometry_noise;
  // The estimator's range model: one ray along the beam (false), or the sensor's spot, the
  // nearest of its fan of rays (true; the simulated sensor reads that). The spot model makes
  // the map consistent — corner NEES at 600 s over seeds 1–12, 3 expected: rectangle
  // 5.7 → 1.9, L-room 5.2 → 2.7 with the oracle — but then the pose is conservative (FEJ
  // oracle ANEES 1.97 over ConsistencyTest's 50 runs, under the band [2.36, 3.72]): the
  // calibrated odometry noise also covers each run's unmodelled wheel-radius bias, and the
  // one-ray model's bias had hidden that; with estimate_wheels as well it is conservative
  // under the wall follower (ANEES 1.53; README, "Scenario SLAM over seeds"). On by default
  // since 2026-12-25, with estimate_wheels, model_quantisation and contact slip correlated
  // 0.96: the best configuration measured in the apartments, and consistent under the
  // vacuum (README, "SLAM in real apartments"; docs/estimator_extensions.md).
  bool model_spot{true};
  // The estimator estimates each wheel's radius error (OdometryNoise::wheel_scale_sigma_rel,
  // prior σ = wheel_radius_tolerance_rel, the manufacturing tolerance) and models only the
  // white part of the count error (kCalibratedWhiteOdometryNoise) unless odometry_noise is
  // set. On by default (see model_spot).
  bool estimate_wheels{true};
  // While the bumper is pressed the estimator gives each wheel's counts of the contact
  // episode one unknown common scale error of this σ (slam/contact_slip.h): pinned against
  // a wall, wheels turn and the body does not. 0.5: a full slip (no motion at all) is a 2σ
  // event. 0: contact not modelled.
  double contact_slip_sigma_rel{0.5};
  // The correlation ρ of the two wheels' episode scale errors (slam/contact_slip.h): a robot
  // pinned head-on or wedged while pivoting slips both wheels fully and together. 0: the
  // wheels slip independently. Default 0.96 (see model_spot).
  double contact_slip_correlation{0.96};
  // The impact of a contact, added at its onset (slam::OdometryNoise::contact_impact_*): σ of
  // the heading (rad) and of the travel (m) the obstacle gives the body while the wheels
  // count on. 0: not modelled.
  double contact_impact_heading_sigma_rad{0.0};
  double contact_impact_along_sigma_m{0.0};
  // The estimator reports the count quantisation's bounded pose error with the pose
  // (slam::OdometryNoise::count_quantisation): the counts are floors of the wheel angles, so
  // the pose lags by up to a count from the first interval on, while the known start pose
  // starts the covariance at zero. On by default (see model_spot).
  bool model_quantisation{true};
  // The estimator's wheel base as a multiple of the world's (slam::RobotModel::wheel_base_m):
  // the effective track the body turns with (kCalibratedWheelBaseScale). 1: the nominal.
  double wheel_base_scale{kCalibratedWheelBaseScale};
  engine::ControllerDef controller{};
  EstimatorKind estimator{EstimatorKind::kNone};
  AssociationKind association{AssociationKind::kOracle};
  // Every threshold of scenario association (SPEC §5.5: "all configurable, all reported") and
  // of delayed wall initialisation; defaults in their own headers.
  slam::scenario::ScenarioOptions scenario{};
  slam::WallInitOptions wall_init{};
  // The rectilinear prior (slam/rectilinear.h), both associations.
  slam::RectilinearOptions rectilinear{};
  // The filter's representation (slam/ekf_slam.h): compressed or dense, the same estimate.
  slam::CompressedOptions compressed_filter{slam::EstimatorDef{}.compressed};
};

// Upper triangle of a symmetric 3×3 covariance: xx, xy, xθ, yy, yθ, θθ.
using Cov3 = std::array<double, 6>;
inline Eigen::Matrix3d ToMatrix(const Cov3& c) {
  Eigen::Matrix3d P;
  P << c[0], c[1], c[2], c[1], c[3], c[4], c[2], c[4], c[5];
  return P;
}

// One estimator step (one encoder interval) of a run.
struct StepRecord {
  double time_s{0.0};
  Pose2 truth;
  Pose2 dead_reckoning;
  Cov3 dead_reckoning_cov{};
  Pose2 estimate;        // = dead reckoning when the estimator is "none"
  Cov3 estimate_cov{};
  std::int32_t ticks_left{0};
  std::int32_t ticks_right{0};
  bool bumper{false};
  std::vector<RangeReading> ranges;  // empty when no scan completed in this interval
};

// Called after every step with the live state, e.g. to draw frames or to write the step.
struct StepView {
  const engine::Simulation& sim;
  const slam::Estimator& dead_reckoning;
  const slam::Estimator* slam;  // null when the estimator is "none"
  const StepRecord& step;       // this step
  // The steps so far, this one last, when the run keeps them (StepStorage::kKeep); else empty.
  const std::vector<StepRecord>& steps;
};

// What a run keeps of its steps: all of them in RunResult::steps (kKeep; about 260 B per
// step, 94 MB per simulated hour at 100 Hz), or none (kStream: the observer gets each step
// and writes or accumulates what it needs — `irslam run` writes trajectory.csv and the TUM
// files and sums the metrics as it goes, so its memory does not grow with the duration).
enum class StepStorage { kKeep, kStream };
using StepObserver = std::function<void(const StepView&)>;

struct RunResult {
  std::vector<StepRecord> steps;  // every step (StepStorage::kKeep), else empty
  std::int64_t step_count{0};     // steps run
  std::vector<slam::MapFeature> map;  // the estimator's final map (empty for "none")
  std::vector<bool> wall_seen;        // per true wall: hit by a valid beam
  // Per true wall: where valid beams hit it, as sorted disjoint intervals [t0, t1] (metres
  // along the wall from its start; each hit widened by kSeenHalfWidth_m).
  std::vector<std::vector<std::pair<double, double>>> wall_seen_intervals;
  std::vector<bool> corner_seen;      // per true corner
  std::int64_t physics_steps{0};
  double wall_time_s{0.0};
  double distance_m{0.0};
  int bumps{0};
  int hypotheses_max{0};
  slam::EstimatorCounters counters;
  // Ground-truth label (true wall index, −1: clutter or nothing) per scan and sensor, in the
  // order scans were given to the estimator; valid readings only (others −2).
  std::vector<std::vector<int>> scan_labels;
  // What the estimator decided each valid beam was (association estimators; else empty).
  std::vector<slam::BeamDecision> decisions;
  // The estimator's name() ("fej", a plugged estimator's own) or "none" (dead reckoning).
  std::string estimator_name{"none"};
  bool estimator_plugged{false};  // a RunPlugins::estimator ran
};

// The loop's extension points: a user's controller or estimator in place of the built-in
// ones, run with the same physics, metrics and pictures (examples/spiral_controller.cc,
// examples/wall_snap_estimator.cc). Unset: the ones `config` names.
struct RunPlugins {
  // Built once per run from the robot's definition and the run's seed (for its own streams:
  // RandomStream(seed, "my_controller")). It sees only the robot's sensors (SensorFrame).
  std::function<std::unique_ptr<engine::Controller>(const worlds::RobotDef& robot, std::uint64_t seed)>
      controller;
  // Built once per run from the definition the built-in estimators get (the robot as the
  // estimator knows it, the odometry noise, the start pose). It runs instead of
  // config.estimator, never sees ground truth (null oracle labels), and its name() labels
  // the metrics and pictures.
  std::function<std::unique_ptr<slam::Estimator>(const slam::EstimatorDef& def)> estimator;
};

// Half the width of wall a beam's hit counts as seen (the spot's width at mid range plus a
// margin): the seen length the map's recall is measured against (slam/map_evaluation.h).
inline constexpr double kSeenHalfWidth_m = 0.05;

// Runs `config` in `world`. `progress` gets the completed fraction now and then.
RunResult Run(const worlds::World& world, const RunConfig& config,
              const StepObserver& observer = {},
              const std::function<void(double)>& progress = {},
              const RunPlugins& plugins = {}, StepStorage storage = StepStorage::kKeep);

// The estimator definition the run uses: the robot's calibration as a real robot knows it
// (wheel geometry, sensor mounts) and the calibrated odometry noise.
slam::EstimatorDef MakeEstimatorDef(const worlds::World& world, const RunConfig& config);

}  // namespace irslam::app
