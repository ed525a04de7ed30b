// Monte Carlo over seeds, in parallel over the machine's cores: ANEES(k) of the pose against
// its two-sided 95 % chi-square band (SPEC §6) and the spread of every run metric.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "apps/run_metrics.h"
#include "slam/chi_square.h"

namespace irslam::app {

struct AneesSummary {
  double mean{0.0};              // time average of ANEES(k)
  double in_band_fraction{0.0};  // share of steps k with ANEES(k) inside the band
  slam::ChiSquareBand band;
};

struct MonteCarloResult {
  int runs{0};
  AneesSummary pose, position, heading;  // 3, 2 and 1 DOF
  double skipped_s{0.0};                 // leading time left out of ANEES
  std::vector<RunMetrics> metrics;       // one per run, in seed order
};

// Runs seeds config.seed, config.seed + 1, … (runs of them) with `threads` workers
// (0 = all cores). `progress` is called with the completed fraction (serialised).
MonteCarloResult RunMonteCarlo(const worlds::World& world, const worlds::TrueMap& true_map,
                               const RunConfig& config, int runs, int threads,
                               const std::function<void(double)>& progress = {});

}  // namespace irslam::app
