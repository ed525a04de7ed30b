// Engine speed: Box2D physics steps per second with the robot wall following, and the
// real-time factor (simulated seconds per wall-clock second) of a 10-minute run.
//
//   build/bench/engine_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <string>

#include "engine/make_controller.h"
#include "engine/simulation.h"
#include "worlds/world_loader.h"

namespace irslam::engine {
namespace {

worlds::World LoadShipped(const std::string& name) {
  return worlds::LoadWorld(std::string(IRSLAM_SOURCE_DIR) + "/worlds/" + name + ".json");
}

// One encoder frame (2 physics steps at 200 Hz) per iteration, wall following.
void BM_PhysicsSteps(benchmark::State& state, const std::string& world_name) {
  const worlds::World world = LoadShipped(world_name);
  Simulation sim(world, SimulationDef{});
  auto controller = MakeController(ControllerDef{}, sim.world().robot, 1);
  SensorFrame frame;
  const std::int64_t start = sim.physics_steps();
  for (auto _ : state) {
    frame = sim.Step(controller->Command(frame));
    benchmark::DoNotOptimize(frame);
  }
  state.counters["physics_steps_per_s"] =
      benchmark::Counter(static_cast<double>(sim.physics_steps() - start), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_PhysicsSteps, rectangle, std::string("rectangle"));
BENCHMARK_CAPTURE(BM_PhysicsSteps, furniture_room, std::string("furniture_room"));

// A whole 10-minute wall-following run (construction included) per iteration.
void BM_WallFollowTenMinutes(benchmark::State& state, const std::string& world_name) {
  const worlds::World world = LoadShipped(world_name);
  constexpr double kSeconds = 600.0;
  for (auto _ : state) {
    Simulation sim(world, SimulationDef{});
    auto controller = MakeController(ControllerDef{}, sim.world().robot, 1);
    SensorFrame frame;
    const int frames = static_cast<int>(kSeconds * sim.world().robot.encoder_rate_hz);
    for (int i = 0; i < frames; ++i) frame = sim.Step(controller->Command(frame));
    benchmark::DoNotOptimize(sim.truth().pose);
  }
  state.counters["realtime_factor"] = benchmark::Counter(
      kSeconds * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_WallFollowTenMinutes, rectangle, std::string("rectangle"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WallFollowTenMinutes, furniture_room, std::string("furniture_room"))
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace irslam::engine

BENCHMARK_MAIN();
