// Benchmarks of the joint-state filter (slam/ekf_slam.h) versus the number of wall
// features, dense and compressed (second argument 0 | 1): one joint two-beam update (dense:
// O(n²), the Joseph-form covariance update touches all of P; compressed: O(n_A²) on the
// active part), one prediction, one copy of the whole belief (what a scenario hypothesis pays
// to branch), one read of the whole mean after an update (compressed: x_B ← x_B + P_BA μ,
// O(n_B n_A)) and one global update (compressed: O(n_B² n_A), once per local area).
// The map: 10 walls around the robot (the local area) and the rest 4–30 m away, so the
// compressed filter's active part is the same at every map size.
//   build/bench/slam_bench --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <cmath>

#include "core/angle.h"
#include "core/random.h"
#include "core/vec2.h"
#include "slam/ekf_slam.h"

namespace irslam::slam {
namespace {

// A filter whose map holds `walls` walls, fully correlated with the pose, the robot 0.35 m
// above the floor wall y = 0 (the wall the beams see); walls 1–9 within 1.5 m of the robot,
// the others anchored 4–30 m away. Compressed: after one global update (A = the local ten).
EkfSlam MakeFilter(int walls, JacobianMode mode, bool compressed) {
  RobotModel robot;
  robot.sensors = DefaultIrSensors();
  EkfSlamOptions options;
  options.compressed.enabled = compressed;
  EkfSlam f(robot, OdometryNoise{}, mode, Pose2{0.5, 0.35, 0.0},
            Eigen::Matrix3d(Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal()), options);
  RandomStream random(1, "slam bench walls");
  for (int i = 0; i < walls; ++i) {
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(2, f.state_size());
    G(0, 1) = 1.0;  // correlated with the pose, so P stays dense
    G(1, 2) = 1.0;
    const double radius = i < 10 ? random.Uniform(0.0, 1.0) : random.Uniform(4.0, 30.0);
    const double bearing = random.Uniform(-kPi, kPi);
    const Vec2 anchor = i == 0 ? Vec2{0.0, 0.0}
                               : Vec2{0.5 + radius * std::cos(bearing),
                                      0.35 + radius * std::sin(bearing)};
    const Eigen::Vector2d wall =
        i == 0 ? Eigen::Vector2d(0.0, 0.0)
               : Eigen::Vector2d(random.Uniform(-0.2, 0.2), random.Uniform(-kPi, kPi));
    const int id =
        f.AddFeature(StateKind::kWall, wall, G, Eigen::Matrix2d::Identity() * 1e-4, anchor);
    f.SetExtent(id, -0.3, 0.3);
  }
  f.GlobalUpdate();
  return f;
}

void Args(benchmark::internal::Benchmark* b) {
  for (int compressed : {0, 1}) {
    for (int n : {10, 25, 50, 100, 150, 200}) b->Args({n, compressed});
  }
}

void Update(EkfSlam& f, int wall) {
  const BeamObservation beams[2] = {f.PredictBeam(wall, CornerSegment::kA, 0, 0.18),
                                    f.PredictBeam(wall, CornerSegment::kA, 1, 0.33)};
  f.ApplyUpdate(beams);
}

void BM_EkfUpdateTwoBeams(benchmark::State& state) {
  EkfSlam f = MakeFilter(static_cast<int>(state.range(0)), JacobianMode::kFej, state.range(1));
  const int wall = f.blocks().front().id;
  for (auto _ : state) {
    Update(f, wall);
    benchmark::DoNotOptimize(f.pose());
  }
  state.counters["state_size"] = f.state_size();
  state.counters["active_size"] = f.compressed() ? f.active_size() : f.state_size();
}
BENCHMARK(BM_EkfUpdateTwoBeams)->Apply(Args);

// The update followed by a read of the whole mean (what MapLines does every scan).
void BM_EkfUpdateAndMean(benchmark::State& state) {
  EkfSlam f = MakeFilter(static_cast<int>(state.range(0)), JacobianMode::kFej, state.range(1));
  const int wall = f.blocks().front().id;
  for (auto _ : state) {
    Update(f, wall);
    benchmark::DoNotOptimize(f.mean().data());
  }
  state.counters["state_size"] = f.state_size();
}
BENCHMARK(BM_EkfUpdateAndMean)->Apply(Args);

void BM_EkfPredict(benchmark::State& state) {
  EkfSlam f = MakeFilter(static_cast<int>(state.range(0)), JacobianMode::kFej, state.range(1));
  for (auto _ : state) {
    f.Predict(9.0, 9.0);
    benchmark::DoNotOptimize(f.pose());
    if (f.pose().x > 0.6) {  // stay in the local area (a global update is measured below)
      state.PauseTiming();
      f = MakeFilter(static_cast<int>(state.range(0)), JacobianMode::kFej, state.range(1));
      state.ResumeTiming();
    }
  }
  state.counters["state_size"] = f.state_size();
}
BENCHMARK(BM_EkfPredict)->Apply(Args);

// One global update after one local update (compressed only: the dense filter has none).
void BM_EkfGlobalUpdate(benchmark::State& state) {
  EkfSlam f = MakeFilter(static_cast<int>(state.range(0)), JacobianMode::kFej, true);
  const int wall = f.blocks().front().id;
  for (auto _ : state) {
    state.PauseTiming();
    Update(f, wall);
    state.ResumeTiming();
    f.GlobalUpdate();
    benchmark::DoNotOptimize(f.pose());
  }
  state.counters["state_size"] = f.state_size();
}
BENCHMARK(BM_EkfGlobalUpdate)->Arg(10)->Arg(50)->Arg(100)->Arg(200);

// A branch: the copy, then its first update (dense: P copied; compressed: P_BB shared).
void BM_EkfCopy(benchmark::State& state) {
  const EkfSlam f =
      MakeFilter(static_cast<int>(state.range(0)), JacobianMode::kFej, state.range(1));
  const int wall = f.blocks().front().id;
  for (auto _ : state) {
    EkfSlam copy = f;
    Update(copy, wall);
    benchmark::DoNotOptimize(copy.pose());
  }
  state.counters["state_size"] = f.state_size();
}
BENCHMARK(BM_EkfCopy)->Args({10, 0})->Args({50, 0})->Args({200, 0})
    ->Args({10, 1})->Args({50, 1})->Args({200, 1});

}  // namespace
}  // namespace irslam::slam

BENCHMARK_MAIN();
