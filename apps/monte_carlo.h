// Monte Carlo over seeds, in parallel over the machine's cores: each run's result goes to a
// sink (files, exact per-step sums), and ANEES(k) of the pose is checked against its
// two-sided 95 % chi-square band (SPEC §6).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "apps/mc_sums.h"
#include "apps/run_metrics.h"
#include "slam/chi_square.h"

namespace irslam::app {

// What a sweep does with its runs, called from the worker threads and possibly several at
// once: the sinks synchronise whatever they share.
struct SweepSinks {
  // Each finished run, with the metrics' sums of its steps (ComputeMetrics).
  std::function<void(const RunConfig& config, const RunResult& result, const StepMetrics& steps)> run;
  // A run's steps while it runs, in order, kStepBatch at a time: steps first, first + 1, …
  std::function<void(const RunConfig& config, std::size_t first, const std::vector<StepRecord>& batch)> steps;
  // kStream: a run keeps none of its steps (memory does not grow with the duration);
  // kKeep: result.steps holds them all too (to write each run's trajectory).
  StepStorage storage{StepStorage::kStream};
};
inline constexpr std::size_t kStepBatch = 4096;

// Runs `config` once for each seed of `seeds` (config.seed is replaced) with `threads`
// workers (0 = all cores). `progress` is called with the completed fraction (serialised). The
// first exception a run or a sink throws is rethrown here once the workers have stopped.
void RunSeeds(const worlds::World& world, const RunConfig& config,
              const std::vector<std::uint64_t>& seeds, int threads, const SweepSinks& sinks,
              const std::function<void(double)>& progress = {});

struct MonteCarloResult {
  int runs{0};
  AneesSummary pose, position, heading;  // 3, 2 and 1 DOF
  double skipped_s{0.0};                 // leading time left out of ANEES
  std::vector<RunMetrics> metrics;       // one per run, in seed order
};

// Runs seeds config.seed, config.seed + 1, … (runs of them) with `threads` workers
// (0 = all cores) and summarises them. `progress` is called with the completed fraction.
MonteCarloResult RunMonteCarlo(const worlds::World& world, const worlds::TrueMap& true_map,
                               const RunConfig& config, int runs, int threads,
                               const std::function<void(double)>& progress = {});

// The number of leading steps ANEES leaves out (kAneesSkip_s at the world's encoder rate).
std::size_t AneesSkipSteps(const worlds::World& world);

}  // namespace irslam::app
