// Real-time factor of a 10-minute wall-following run with the estimator in the loop, on one
// core (issue 3: the full loop must stay well above 1000× real time).
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/run_loop.h"
#include "slam/scenario/scenario_estimator.h"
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

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Issue 14: the loop's real-time factor in the three largest shipped apartments against the
// rectangle, measured in one run (interleaved: rectangle, apartment, apartment, apartment, per
// iteration), in simulated seconds per CPU second of the loop's thread (less noisy than wall
// time on a shared machine). Counters: each world's factor and `worst_over_rectangle`, the
// smallest apartment/rectangle ratio (issue 14 wants ≥ 0.5, and ≥ 1500× for scenario).
// `filter`: "dense" | "compressed" (slam/ekf_slam.h; the same estimate). `controller`:
// "wall-follow" (the library's RunConfig default, as the figures before issue 11 were
// measured) or "vacuum" (the default of `irslam run`, what a user's run costs). `from_root`:
// scenario association's replays all start from the last committed state (no checkpoints,
// as before they were kept: the same estimate, more work).
void BM_ApartmentsOverRectangle(benchmark::State& state, std::string association,
                                std::string filter, std::string controller,
                                bool from_root = false) {
  const std::vector<std::string> names = {"rectangle", "apartments/r2v_07343bab_complex",
                                          "apartments/r2v_04427c4f_complex",
                                          "apartments/r2v_01d1a3c5_typical"};
  std::vector<irslam::worlds::World> worlds;
  for (const std::string& n : names) {
    worlds.push_back(irslam::worlds::LoadWorld(std::string(IRSLAM_SOURCE_DIR) + "/worlds/" + n + ".json"));
  }
  irslam::app::RunConfig config;
  config.duration_s = 600.0;
  config.estimator = irslam::app::EstimatorKind::kFej;
  config.association = irslam::app::ParseAssociationKind(association);
  config.compressed_filter.enabled = filter == "compressed";
  config.controller.kind = controller;
  irslam::app::RunPlugins plugins;
  if (from_root) {
    plugins.estimator = [](const irslam::slam::EstimatorDef& def) {
      return std::unique_ptr<irslam::slam::Estimator>(
          std::make_unique<irslam::slam::scenario::ScenarioEstimator>(def, 0));
    };
  }
  std::vector<double> cpu_s(names.size(), 0.0);
  for (auto _ : state) {
    for (std::size_t k = 0; k < worlds.size(); ++k) {
      const double t0 = ThreadCpuSeconds();
      const irslam::app::RunResult result = irslam::app::Run(worlds[k], config, {}, {}, plugins);
      benchmark::DoNotOptimize(result.steps.data());
      cpu_s[k] += ThreadCpuSeconds() - t0;
    }
  }
  const double simulated_s = config.duration_s * static_cast<double>(state.iterations());
  double worst = 1e300;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const double rtf = simulated_s / cpu_s[k];
    const std::string key = k == 0 ? "rectangle" : names[k].substr(names[k].find("r2v_") + 4, 8);
    state.counters[key + "_rtf"] = rtf;
    if (k > 0) worst = std::min(worst, cpu_s[0] / cpu_s[k]);
  }
  state.counters["worst_over_rectangle"] = worst;
}
BENCHMARK_CAPTURE(BM_ApartmentsOverRectangle, oracle_dense, std::string("oracle"), std::string("dense"),
                  std::string("wall-follow"))
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_ApartmentsOverRectangle, oracle_compressed, std::string("oracle"),
                  std::string("compressed"), std::string("wall-follow"))
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_ApartmentsOverRectangle, scenario_dense, std::string("scenario"), std::string("dense"),
                  std::string("wall-follow"))
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_ApartmentsOverRectangle, scenario_dense_from_root, std::string("scenario"),
                  std::string("dense"), std::string("wall-follow"), true)
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_ApartmentsOverRectangle, scenario_compressed, std::string("scenario"),
                  std::string("compressed"), std::string("wall-follow"))
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_ApartmentsOverRectangle, oracle_dense_vacuum, std::string("oracle"),
                  std::string("dense"), std::string("vacuum"))
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_ApartmentsOverRectangle, scenario_dense_vacuum, std::string("scenario"),
                  std::string("dense"), std::string("vacuum"))
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_ApartmentsOverRectangle, scenario_dense_vacuum_from_root,
                  std::string("scenario"), std::string("dense"), std::string("vacuum"), true)
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

// Issue 14: `irslam mc` with 1 and with 2 threads on the same 20 runs (rectangle, fej, the
// README's 300 s each), one after the other in each iteration; wall time of the whole command
// (what the user waits for), with and without its plots. `speedup` = time with 1 thread /
// time with 2 (issue 14 wants ≥ 1.8 on the two cores; it can only reach that when nothing
// else runs on them: quote the load).
void BM_McSpeedup(benchmark::State& state, bool plots) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "irslam_mc_bench";
  irslam::app::McOptions o;
  o.run.world_path = std::string(IRSLAM_SOURCE_DIR) + "/worlds/rectangle.json";
  o.run.config.duration_s = 300.0;
  o.run.config.estimator = irslam::app::EstimatorKind::kFej;
  o.run.overwrite = true;
  o.run.quiet = true;
  o.runs = 20;
  o.estimators = {"fej"};
  o.plots = plots;
  double wall[2] = {0.0, 0.0};
  for (auto _ : state) {
    for (int t = 1; t <= 2; ++t) {
      o.threads = t;
      o.run.out_dir = (dir / std::to_string(t)).string();
      const auto t0 = std::chrono::steady_clock::now();
      irslam::app::McCommand(o);
      wall[t - 1] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["threads1_s"] = wall[0] / n;
  state.counters["threads2_s"] = wall[1] / n;
  state.counters["speedup"] = wall[0] / wall[1];
  std::filesystem::remove_all(dir);
}
BENCHMARK_CAPTURE(BM_McSpeedup, no_plots, false)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_McSpeedup, plots, true)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
