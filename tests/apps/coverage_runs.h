// Runs the coverage tests share: a world cleaned for its cleaning time, and the shipped worlds.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "apps/coverage.h"
#include "apps/run_loop.h"
#include "apps/run_metrics.h"
#include "worlds/true_map.h"

namespace irslam::app::testing {

struct Outcome {
  RunMetrics metrics;
  RunResult run;
};

// `world` cleaned by `controller` for `duration_s` (0: its cleaning time, CleaningTime_s).
inline Outcome CleanFor(const worlds::World& world, std::uint64_t seed,
                        const std::string& controller = "vacuum", double duration_s = 0.0) {
  RunConfig config;
  config.seed = seed;
  config.controller.kind = controller;
  config.duration_s = duration_s > 0.0 ? duration_s : CleaningTime_s(CoverageTracker(world).reachable_m2());
  Outcome out;
  out.run = Run(world, config);
  out.metrics = ComputeMetrics(world, worlds::ComputeTrueMap(world), config, out.run);
  return out;
}

// Every world file under worlds/ (the shipped rooms and apartments), sorted.
inline std::vector<std::string> ShippedWorlds() {
  std::vector<std::string> paths;
  for (const auto& e : std::filesystem::recursive_directory_iterator(std::string(IRSLAM_SOURCE_DIR) + "/worlds")) {
    if (e.path().extension() == ".json") paths.push_back(e.path().string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

// A gtest name for a world file: its stem, '-' as '_'.
inline std::string WorldTestName(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = std::filesystem::path(info.param).stem().string();
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

}  // namespace irslam::app::testing
