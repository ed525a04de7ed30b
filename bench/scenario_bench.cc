// Scenario association's price: wall time of the same 10-minute FEJ wall-following run (same
// world, same seed: identical physics and readings) with oracle and with scenario association,
// and their ratio (issue 5: at most 3×). The whole run is timed, physics and estimator.
//
//   build/bench/scenario_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <string>

#include "apps/run_loop.h"
#include "worlds/world_loader.h"

namespace irslam::app {
namespace {

double RunWallTime_s(const worlds::World& world, const std::string& association) {
  RunConfig config;
  config.seed = 1;
  config.duration_s = 600.0;
  config.estimator = EstimatorKind::kFej;
  config.association = ParseAssociationKind(association);
  return Run(world, config).wall_time_s;
}

void BM_ScenarioOverOracle(benchmark::State& state, const std::string& world_name) {
  const worlds::World world =
      worlds::LoadWorld(std::string(IRSLAM_SOURCE_DIR) + "/worlds/" + world_name + ".json");
  double oracle_s = 0.0, scenario_s = 0.0;
  for (auto _ : state) {
    oracle_s += RunWallTime_s(world, "oracle");
    scenario_s += RunWallTime_s(world, "scenario");
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["oracle_s"] = oracle_s / n;
  state.counters["scenario_s"] = scenario_s / n;
  state.counters["ratio"] = scenario_s / oracle_s;
}

BENCHMARK_CAPTURE(BM_ScenarioOverOracle, rectangle, std::string("rectangle"))
    ->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_ScenarioOverOracle, l_room, std::string("l_room"))
    ->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_ScenarioOverOracle, furniture_room, std::string("furniture_room"))
    ->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
}  // namespace irslam::app

BENCHMARK_MAIN();
