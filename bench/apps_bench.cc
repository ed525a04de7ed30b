// Real-time factor of a 10-minute wall-following run with the estimator in the loop, on one
// core (issue 3: the full loop must stay well above 1000× real time).
#include <benchmark/benchmark.h>

#include <string>

#include "apps/run_loop.h"
#include "worlds/world_loader.h"

namespace {

void BM_TenMinuteLoop(benchmark::State& state, std::string world_name, std::string estimator,
                      std::string association) {
  const irslam::worlds::World world =
      irslam::worlds::LoadWorld(std::string(IRSLAM_SOURCE_DIR) + "/worlds/" + world_name + ".json");
  irslam::app::RunConfig config;
  config.duration_s = 600.0;
  config.estimator = irslam::app::ParseEstimatorKind(estimator);
  config.association = irslam::app::ParseAssociationKind(association);
  double simulated_s = 0.0;
  for (auto _ : state) {
    const irslam::app::RunResult result = irslam::app::Run(world, config);
    benchmark::DoNotOptimize(result.steps.data());
    simulated_s += config.duration_s;
  }
  // Simulated seconds per CPU second of this thread.
  state.counters["realtime_factor"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_TenMinuteLoop, rectangle_none, std::string("rectangle"), std::string("none"), std::string("oracle"))
    ->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_TenMinuteLoop, rectangle_fej_oracle, std::string("rectangle"), std::string("fej"), std::string("oracle"))
    ->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_TenMinuteLoop, rectangle_fej_scenario, std::string("rectangle"), std::string("fej"), std::string("scenario"))
    ->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_TenMinuteLoop, l_room_fej_oracle, std::string("l_room"), std::string("fej"), std::string("oracle"))
    ->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
