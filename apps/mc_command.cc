// `irslam mc` and `irslam mc-merge`: Monte Carlo over seeds (SPEC §6, §8). mc writes runs.csv
// (one row per run and estimator), the mergeable per-step sums (shard/), and for a whole
// sweep summary.json, nees.csv (ANEES(k) with its 95 % χ² band), errors.csv and the plots;
// `--shard I/N` runs one block of the seeds, and mc-merge turns the N shard directories into
// the same bytes the whole sweep writes on one machine (timing.json aside).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <future>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <set>
#include <thread>

#include "apps/commands.h"
#include "apps/file_hash.h"
#include "apps/mc_report.h"
#include "apps/monte_carlo.h"
#include "apps/output_guard.h"
#include "apps/progress_bar.h"
#include "apps/run_config_io.h"
#include "apps/version.h"
#include "apps/run_outputs.h"
#include "apps/tum_trajectory.h"
#include "worlds/true_map.h"
#include "worlds/world_loader.h"

namespace irslam::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

// The estimators to compare: --estimators, or --estimator as a list of one. Both at once,
// repeats, and scenario association with no estimator that associates are refused.
std::vector<std::string> ResolveEstimators(const McOptions& o, const RunConfig& base) {
  if (o.estimator_given && o.estimators_given) {
    throw UsageError("mc: give either --estimator " + std::string(Name(o.run.config.estimator)) +
                     " or --estimators (a list), not both");
  }
  const std::vector<std::string> list =
      o.estimator_given ? std::vector<std::string>{std::string(Name(o.run.config.estimator))} : o.estimators;
  if (list.empty()) throw UsageError("mc: --estimators: expected at least one of none, ekf, fej, oc");
  std::set<std::string> seen;
  for (const std::string& e : list) {
    if (!seen.insert(e).second) throw UsageError("mc: --estimators: " + e + " is listed twice");
  }
  if (base.association == AssociationKind::kScenario && seen == std::set<std::string>{"none"}) {
    throw UsageError("mc: --association scenario needs an estimator that associates (ekf, fej or oc); "
                     "--estimators is only 'none' (dead reckoning)");
  }
  return list;
}

// "I/N" → (I, N). 0 ≤ I < N ≤ runs.
std::pair<int, int> ParseShard(const std::string& text, int runs) {
  if (text.empty()) return {0, 1};
  static const std::regex pattern(R"(([0-9]{1,6})/([0-9]{1,6}))");
  std::smatch m;
  const std::string usage = "--shard " + text + ": expected I/N with 0 <= I < N, e.g. --shard 0/4 … 3/4";
  if (!std::regex_match(text, m, pattern)) throw UsageError(usage);
  const int i = std::stoi(m[1].str()), n = std::stoi(m[2].str());
  if (n < 1 || i >= n) throw UsageError(usage);
  if (n > runs) {
    throw UsageError("--shard " + text + ": " + std::to_string(n) + " shards for " +
                     std::to_string(runs) + " runs would leave shards empty; use at most --runs shards");
  }
  return {i, n};
}

// The sweep's configuration: config.json's keys but the seed (the sweep's first) and the
// estimator (the sweep lists its estimators), with the world's path and SHA-256 and the
// version. Shards of one sweep must agree on all of it but the path.
std::string SweepConfigJson(const RunConfig& base, const std::string& world_path,
                            const worlds::World& world) {
  RunConfigFile file;
  file.config = base;
  file.world = {world_path, Sha256OfFile(world_path), world.name};
  file.version = VersionLine();
  ordered_json j = ordered_json::parse(RunConfigToJson(file));
  j.erase("seed");
  j["estimator"].erase("kind");
  return j.dump();
}

std::vector<std::string> Concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The files of a sweep (or of one shard: no report) and, for a whole sweep, its report and
// plots. The report is computed from the shard in memory, visiting it as a merge visits the
// shards it reads (McShard round-trips through its files exactly), so a merged sweep and a
// single-machine one agree byte for byte. With two threads or more the shard's files and the
// report are formatted at once, and the plot processes import matplotlib meanwhile.
void WriteSweep(const fs::path& dir, const McShard& shard, bool report, bool plots,
                const std::string& python, bool quiet, int threads) {
  std::optional<PlotProcesses> plotters;
  const bool overlap = threads >= 2;
  if (report && plots && overlap) plotters.emplace(dir, python, threads, shard.sweep.estimators);
  std::future<void> shard_files =
      std::async(overlap ? std::launch::async : std::launch::deferred, [&] { WriteShard(dir, shard); });
  if (report) WriteReport(dir, shard);
  shard_files.get();
  if (!report) return;
  if (plots) {
    if (!plotters) plotters.emplace(dir, python, threads, shard.sweep.estimators);
    plotters->Draw();
  }
  if (!quiet) std::printf("%s", ReportLines(shard).c_str());
}
}  // namespace

int McCommand(const McOptions& o) {
  const ResolvedRun base = ResolveRun(o.run);
  const worlds::World world = LoadResolvedWorld(base);
  const worlds::TrueMap true_map = worlds::ComputeTrueMap(world);
  const std::vector<std::string> estimators = ResolveEstimators(o, base.config);
  const auto [shard_index, shard_count] = ParseShard(o.shard, o.runs);
  const bool whole = shard_count == 1;

  McShard shard;
  shard.sweep.world_name = world.name;
  shard.sweep.estimators = estimators;
  shard.sweep.first_seed = base.config.seed;
  shard.sweep.runs = o.runs;
  shard.sweep.anees_skip_steps = AneesSkipSteps(world);
  shard.sweep.config_json = SweepConfigJson(base.config, base.world_path, world);
  shard.index = shard_index;
  shard.count = shard_count;
  shard.seeds = ShardSeeds(base.config.seed, o.runs, shard_index, shard_count);

  std::vector<std::string> outputs = ShardOutputs(estimators);
  if (whole) outputs = Concat(outputs, ReportOutputs(estimators, o.plots));
  if (o.keep_runs) outputs.push_back("runs");
  // Locked before its outputs are checked: two sweeps into one --out would interleave.
  PrepareOutputDir(o.run.out_dir, {}, /*overwrite=*/true);
  const DirectoryLock lock(o.run.out_dir);
  PrepareOutputDir(o.run.out_dir, outputs, o.run.overwrite);
  const std::string python = whole && o.plots ? FindPlotPython() : "";
  const fs::path dir(o.run.out_dir);

  const auto wall_start = std::chrono::steady_clock::now();
  std::map<std::string, std::vector<McRow>> rows;
  for (const std::string& estimator : estimators) {
    RunConfig config = base.config;
    config.estimator = ParseEstimatorKind(estimator);
    CheckRunnable(world, config);
    McEstimatorPart& part = shard.parts[estimator];
    std::map<std::uint64_t, McRow> by_seed;
    std::mutex mutex;
    ProgressBar bar("mc " + estimator, !o.run.quiet && ProgressBar::StderrIsTerminal());
    SweepSinks sinks;
    // Each run's own files need all its steps; the sweep's sums take them as they come.
    sinks.storage = o.keep_runs ? StepStorage::kKeep : StepStorage::kStream;
    sinks.steps = [&](const RunConfig& c, std::size_t first, const std::vector<StepRecord>& batch) {
      std::lock_guard<std::mutex> lock(mutex);
      part.series.AddSteps(first, batch);  // exact sums: the order steps of runs come in does not matter
      if (c.seed != shard.sweep.first_seed) return;
      if (!part.first_run) part.first_run = RunErrorSeries{c.seed, {}};
      for (const StepRecord& s : batch) part.first_run->steps.push_back(ErrorStep(s));
    };
    sinks.run = [&](const RunConfig& c, const RunResult& result, const StepMetrics& steps) {
      const RunMetrics metrics = ComputeMetrics(world, true_map, c, result, steps);
      if (o.keep_runs) {
        const fs::path run_dir = dir / "runs" / estimator / ("seed_" + std::to_string(c.seed));
        fs::create_directories(run_dir);
        WriteMetrics(run_dir / "metrics.json", metrics);
        WriteTiming(run_dir / "timing.json", metrics);
        WriteTrajectoryCsv(run_dir / "trajectory.csv", result, world.robot.sensors.size());
        WriteMapJson(run_dir / "map.json", result, c);
        WriteTumTrajectories(run_dir, result);
        WriteRunConfig(run_dir / "config.json", c, base.world_path, world);
      }
      McRow row = MakeRow(estimator, metrics);
      std::lock_guard<std::mutex> lock(mutex);
      by_seed[c.seed] = std::move(row);
      shard.timing.simulated_s += metrics.duration_s;
    };
    RunSeeds(world, config, shard.seeds, o.threads, sinks, [&bar](double f) { bar.Update(f); });
    bar.Finish();
    for (auto& [seed, row] : by_seed) shard.rows.push_back(std::move(row));
  }
  shard.timing.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  WriteSweep(dir, shard, whole, o.plots, python, o.run.quiet,
             o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency()));
  if (!whole && !o.run.quiet) {
    std::printf("mc shard %d/%d: %zu seeds x %zu estimators into %s; merge the %d shards with "
                "irslam mc-merge\n",
                shard_index, shard_count, shard.seeds.size(), estimators.size(),
                o.run.out_dir.c_str(), shard_count);
  }
  return 0;
}

int McMergeCommand(const McMergeOptions& o) {
  std::vector<McShard> shards;
  for (const std::string& d : o.shard_dirs) shards.push_back(ReadShard(d));
  McShard merged = MergeShards(std::move(shards));
  PrepareOutputDir(o.out_dir, {}, /*overwrite=*/true);
  const DirectoryLock lock(o.out_dir);
  PrepareOutputDir(o.out_dir,
                   Concat(ShardOutputs(merged.sweep.estimators),
                          ReportOutputs(merged.sweep.estimators, o.plots)),
                   o.overwrite);
  const std::string python = o.plots ? FindPlotPython() : "";
  WriteSweep(o.out_dir, merged, /*report=*/true, o.plots, python, o.quiet,
             static_cast<int>(std::thread::hardware_concurrency()));
  return 0;
}

}  // namespace irslam::app
