// Builds render::Scene snapshots of a live run: the world, the true robot and its beams,
// the three trajectories, the estimate and its map, and the text overlay.
#pragma once

#include <optional>

#include "apps/run_loop.h"
#include "render/scene.h"

namespace irslam::app {

class SceneBuilder {
 public:
  // `world` as the simulation has it (sensors filled in). Computes the static part once.
  explicit SceneBuilder(const worlds::World& world);

  // The scene after the latest step of `view`. `speedup` is shown when set (videos).
  render::Scene Build(const StepView& view, std::optional<double> speedup) const;

  // The scene of a finished run (no live simulation): final poses, paths and map.
  render::Scene BuildFinal(const RunResult& result, const std::string& estimator) const;

 private:
  void AddPaths(const std::vector<StepRecord>& steps, bool with_estimate,
                render::Scene* scene) const;
  static void AddMap(const std::vector<slam::MapFeature>& map, render::Scene* scene);

  worlds::World world_;
  render::Scene base_;
};

}  // namespace irslam::app
