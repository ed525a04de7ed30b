// Builds render::Scene snapshots of a live run: the world, the floor swept so far, the true
// robot and its beams, the three trajectories, the estimate and its map, and the text overlay.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "apps/coverage.h"
#include "apps/run_loop.h"
#include "render/scene.h"

namespace irslam::app {

class SceneBuilder {
 public:
  // `world` with its sensors filled in (as LoadWorld gives it); without `with_estimate` no
  // estimate; `scenario` shows the live hypothesis count. Computes the static part once.
  SceneBuilder(const worlds::World& world, bool with_estimate, bool scenario);

  ~SceneBuilder();

  // For a run that streams its steps (StepStorage::kStream): gives the builder every step,
  // in order, as the run goes (it keeps the paths it draws, every 5th step, and the swept
  // floor). A run that keeps its steps needs no Add: Build and BuildFinal read them.
  void Add(const StepRecord& step);

  // The scene after the latest step of `view`. `speedup` is shown when set (videos). The
  // paths and the coverage overlay are swept on from the steps since the previous call (the
  // view's kept steps, or those given to Add), so calls must follow one run in order.
  render::Scene Build(const StepView& view, std::optional<double> speedup) const;

  // The scene of a finished run (no live simulation): final poses, paths and map; in
  // scenario mode the overlay shows the run's largest hypothesis count. The paths are the
  // result's steps when it kept them, else the steps given to Add.
  render::Scene BuildFinal(const RunResult& result) const;

 private:
  struct Trace;  // the paths, the latest step and the swept floor of the steps seen
  static void AddPaths(const Trace& trace, bool with_estimate, render::Scene* scene);
  static void AddMap(const std::vector<slam::MapFeature>& map, render::Scene* scene);
  // Time, errors and the estimated pose after the latest step.
  static void AddLatest(const StepRecord& last, bool with_estimate, render::Scene* scene);

  static render::CoverageLayer Layer(const CoverageGrid& grid, double fraction);

  worlds::World world_;
  bool with_estimate_{false};
  bool scenario_;
  render::Scene base_;
  // The live trace is a cache of the steps seen so far, not part of the builder's value.
  mutable std::unique_ptr<Trace> live_;
};

}  // namespace irslam::app
