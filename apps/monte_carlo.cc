#include "apps/monte_carlo.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

namespace irslam::app {

void RunSeeds(const worlds::World& world, const RunConfig& config,
              const std::vector<std::uint64_t>& seeds, int threads, const SweepSinks& sinks,
              const std::function<void(double)>& progress) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int runs = static_cast<int>(seeds.size());
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr failure;
  int done = 0;
  std::mutex mutex;
  auto worker = [&] {
    for (int i = next++; i < runs && !failed; i = next++) {
      try {
        RunConfig c = config;
        c.seed = seeds[static_cast<std::size_t>(i)];
        StepMetrics metrics(world);
        std::vector<StepRecord> batch;
        std::size_t first = 0;
        auto flush = [&] {
          if (sinks.steps && !batch.empty()) sinks.steps(c, first, batch);
          first += batch.size();
          batch.clear();
        };
        const RunResult result = Run(world, c, [&](const StepView& view) {
          metrics.Add(view.step);
          if (!sinks.steps) return;
          batch.push_back(view.step);
          if (batch.size() == kStepBatch) flush();
        }, {}, {}, sinks.storage);
        flush();
        if (sinks.run) sinks.run(c, result, metrics);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        failed = true;
        return;
      }
      std::lock_guard<std::mutex> lock(mutex);
      ++done;
      if (progress) progress(static_cast<double>(done) / runs);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::min(threads, runs); ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

std::size_t AneesSkipSteps(const worlds::World& world) {
  return static_cast<std::size_t>(std::llround(kAneesSkip_s * world.robot.encoder_rate_hz));
}

MonteCarloResult RunMonteCarlo(const worlds::World& world, const worlds::TrueMap& true_map,
                               const RunConfig& config, int runs, int threads,
                               const std::function<void(double)>& progress) {
  MonteCarloResult out;
  out.runs = runs;
  out.skipped_s = kAneesSkip_s;
  out.metrics.resize(static_cast<std::size_t>(runs));
  std::vector<std::uint64_t> seeds;
  for (int i = 0; i < runs; ++i) seeds.push_back(config.seed + static_cast<std::uint64_t>(i));
  McSeries series;
  std::mutex mutex;
  SweepSinks sinks;
  sinks.steps = [&](const RunConfig&, std::size_t first, const std::vector<StepRecord>& batch) {
    std::lock_guard<std::mutex> lock(mutex);
    series.AddSteps(first, batch);  // exact sums: the order steps of runs come in does not matter
  };
  sinks.run = [&](const RunConfig& c, const RunResult& result, const StepMetrics& steps) {
    RunMetrics metrics = ComputeMetrics(world, true_map, c, result, steps);
    std::lock_guard<std::mutex> lock(mutex);
    out.metrics[static_cast<std::size_t>(c.seed - config.seed)] = std::move(metrics);
  };
  RunSeeds(world, config, seeds, threads, sinks, progress);

  const std::size_t skip = AneesSkipSteps(world);
  out.pose = SummariseAnees(series, NeesPart::kPose, runs, skip);
  out.position = SummariseAnees(series, NeesPart::kPosition, runs, skip);
  out.heading = SummariseAnees(series, NeesPart::kHeading, runs, skip);
  return out;
}

}  // namespace irslam::app
