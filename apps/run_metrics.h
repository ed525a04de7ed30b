// The numbers every run reports (SPEC §6, §8), computed from a RunResult and ground truth
// with the evaluation of slam/trajectory_evaluation.h and slam/map_evaluation.h.
#pragma once

#include <optional>
#include <string>

#include "apps/coverage.h"
#include "apps/run_loop.h"
#include "slam/association_evaluation.h"
#include "slam/map_evaluation.h"
#include "slam/trajectory_evaluation.h"
#include "worlds/true_map.h"

namespace irslam::app {

struct RunMetrics {
  std::string world;
  std::uint64_t seed{0};
  double duration_s{0.0};
  std::int64_t physics_steps{0};
  double wall_time_s{0.0};
  double realtime_factor{0.0};
  double distance_m{0.0};
  int bumps{0};
  double boundary_seen_fraction{0.0};  // length share of the true walls hit by valid beams
  CoverageMetrics coverage;            // floor swept by the body (apps/coverage.h)
  slam::TrajectoryMetrics odometry;
  std::optional<slam::TrajectoryMetrics> slam;  // absent for --estimator none
  std::string estimator, association;
  int hypotheses_max{0};
  slam::MapMetrics map;
  // Scenario association scored by identity against the ground-truth labels
  // (slam/association_evaluation.h); scenario association only.
  std::optional<slam::AssociationScore> confusion;
  int walls_true{0}, corners_true{0};
  slam::EstimatorCounters counters;
};

// ANEES leaves out nothing by default: the start pose is known exactly, so NEES is defined
// from the first step (a zero covariance block is skipped by ComputePoseNees as invalid).
inline constexpr double kAneesSkip_s = 0.0;

// The plain true map the evaluation compares against, with the run's seen flags.
slam::TrueMapRef MakeTrueMapRef(
    const worlds::TrueMap& map, const std::vector<bool>& wall_seen,
    const std::vector<bool>& corner_seen,
    const std::vector<std::vector<std::pair<double, double>>>& wall_seen_intervals = {});

// What the metrics need of a run's steps, accumulated one step at a time (a run that
// streams its steps keeps none of them): the trajectory sums of dead reckoning and of the
// estimate, and the coverage.
class StepMetrics {
 public:
  explicit StepMetrics(const worlds::World& world);
  void Add(const StepRecord& s);
  std::int64_t steps() const { return odometry_.samples(); }

 private:
  friend RunMetrics ComputeMetrics(const worlds::World&, const worlds::TrueMap&, const RunConfig&,
                                   const RunResult&, const StepMetrics&);
  slam::TrajectoryAccumulator odometry_{kAneesSkip_s}, estimate_{kAneesSkip_s};
  CoverageEvaluator coverage_;
  double last_time_s_{0.0};
};

// The metrics of a run from its result and its accumulated steps (result.steps is not read).
RunMetrics ComputeMetrics(const worlds::World& world, const worlds::TrueMap& true_map,
                          const RunConfig& config, const RunResult& result,
                          const StepMetrics& steps);
// The same from the steps the result kept.
RunMetrics ComputeMetrics(const worlds::World& world, const worlds::TrueMap& true_map,
                          const RunConfig& config, const RunResult& result);

}  // namespace irslam::app
