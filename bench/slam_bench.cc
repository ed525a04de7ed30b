// Benchmarks of the joint-state filter (slam/ekf_slam.h) versus the number of wall
// features: one joint two-beam update (O(n²): the Joseph-form covariance update touches all
// of P), one prediction (O(n): pose block and the pose–map cross covariances), and one copy
// of the whole belief (what a scenario hypothesis pays to branch).
//   build/bench/slam_bench --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <cmath>

#include "core/angle.h"
#include "core/random.h"
#include "slam/ekf_slam.h"

namespace irslam::slam {
namespace {

// A filter whose map holds `walls` walls, fully correlated with the pose, the robot 0.35 m
// above the floor wall y = 0 (the wall the beams see).
EkfSlam MakeFilter(int walls, JacobianMode mode) {
  RobotModel robot;
  robot.sensors = DefaultIrSensors();
  EkfSlam f(robot, OdometryNoise{}, mode, Pose2{0.5, 0.35, 0.0},
            Eigen::Matrix3d(Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal()));
  RandomStream random(1, "slam bench walls");
  for (int i = 0; i < walls; ++i) {
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(2, f.state_size());
    G(0, 1) = 1.0;  // correlated with the pose, so P stays dense
    G(1, 2) = 1.0;
    const Eigen::Vector2d wall = i == 0 ? Eigen::Vector2d(0.0, 0.0)
                                        : Eigen::Vector2d(random.Uniform(-5.0, 5.0),
                                                          random.Uniform(-kPi, kPi));
    f.AddFeature(StateKind::kWall, wall, G, Eigen::Matrix2d::Identity() * 1e-4);
  }
  return f;
}

void BM_EkfUpdateTwoBeams(benchmark::State& state) {
  EkfSlam f = MakeFilter(static_cast<int>(state.range(0)), JacobianMode::kFej);
  const int wall = f.blocks().front().id;
  for (auto _ : state) {
    const BeamObservation beams[2] = {f.PredictBeam(wall, CornerSegment::kA, 0, 0.18),
                                      f.PredictBeam(wall, CornerSegment::kA, 1, 0.33)};
    f.ApplyUpdate(beams);
    benchmark::DoNotOptimize(f.mean().data());
  }
  state.counters["state_size"] = f.state_size();
  state.SetComplexityN(f.state_size());
}
BENCHMARK(BM_EkfUpdateTwoBeams)->Arg(10)->Arg(25)->Arg(50)->Arg(100)->Arg(150)->Arg(200)
    ->Complexity(benchmark::oNSquared);

void BM_EkfPredict(benchmark::State& state) {
  EkfSlam f = MakeFilter(static_cast<int>(state.range(0)), JacobianMode::kFej);
  for (auto _ : state) {
    f.Predict(9.0, 9.0);
    benchmark::DoNotOptimize(f.mean().data());
  }
  state.counters["state_size"] = f.state_size();
  state.SetComplexityN(f.state_size());
}
BENCHMARK(BM_EkfPredict)->Arg(10)->Arg(25)->Arg(50)->Arg(100)->Arg(150)->Arg(200)
    ->Complexity(benchmark::oN);

void BM_EkfCopy(benchmark::State& state) {
  const EkfSlam f = MakeFilter(static_cast<int>(state.range(0)), JacobianMode::kFej);
  for (auto _ : state) {
    EkfSlam copy = f;
    benchmark::DoNotOptimize(copy.mean().data());
  }
  state.SetComplexityN(f.state_size());
}
BENCHMARK(BM_EkfCopy)->Arg(10)->Arg(50)->Arg(200)->Complexity(benchmark::oNSquared);

}  // namespace
}  // namespace irslam::slam

BENCHMARK_MAIN();
