// `irslam mc`: Monte Carlo over seeds. Writes summary.json with, per estimator, the
// time-averaged ANEES of the pose, the fraction of steps inside the two-sided 95 %
// chi-square band of χ²_{3N}/N, the band, and each metric's mean and spread (SPEC §6, §8).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "apps/monte_carlo.h"
#include "apps/output_guard.h"
#include "apps/progress_bar.h"
#include "worlds/true_map.h"
#include "worlds/world_loader.h"

namespace irslam::app {
namespace {

using nlohmann::ordered_json;

ordered_json Spread(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  const double mean = v.empty() ? 0.0 : sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  const double sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  return {{"mean", mean},
          {"std", sd},
          {"min", v.empty() ? 0.0 : *std::min_element(v.begin(), v.end())},
          {"max", v.empty() ? 0.0 : *std::max_element(v.begin(), v.end())}};
}

ordered_json AneesJson(const AneesSummary& a) {
  return {{"mean", a.mean}, {"in_band_fraction", a.in_band_fraction}, {"band", {a.band.lower, a.band.upper}}};
}

}  // namespace

int McCommand(const McOptions& o) {
  const worlds::World world = worlds::LoadWorld(o.run.world_path);
  const worlds::TrueMap true_map = worlds::ComputeTrueMap(world);
  PrepareOutputDir(o.run.out_dir, {"summary.json"}, o.run.overwrite);

  ordered_json summary;
  summary["world"] = world.name;
  summary["runs"] = o.runs;
  summary["first_seed"] = o.run.seed;
  summary["duration_s"] = o.run.duration_s;
  summary["controller"] = o.run.controller;
  summary["association"] = o.run.association;
  ordered_json per_estimator;
  for (const std::string& estimator : o.estimators) {
    RunOptions run_options = o.run;
    run_options.estimator = estimator;
    const RunConfig config = MakeRunConfig(run_options);
    ProgressBar bar("mc " + estimator, !o.run.quiet && ProgressBar::StderrIsTerminal());
    const MonteCarloResult mc = RunMonteCarlo(world, true_map, config, o.runs, o.threads,
                                              [&bar](double f) { bar.Update(f); });
    bar.Finish();

    ordered_json e;
    e["anees_pose_mean"] = mc.pose.mean;
    e["anees_pose_in_band_fraction"] = mc.pose.in_band_fraction;
    e["anees_band"] = {mc.pose.band.lower, mc.pose.band.upper};
    e["anees_position"] = AneesJson(mc.position);
    e["anees_heading"] = AneesJson(mc.heading);
    e["anees_skipped_s"] = mc.skipped_s;
    std::map<std::string, std::vector<double>> columns;
    for (const RunMetrics& m : mc.metrics) {
      columns["distance_m"].push_back(m.distance_m);
      columns["realtime_factor"].push_back(m.realtime_factor);
      columns["odometry.ate_rmse_m"].push_back(m.odometry.ate_rmse_m);
      columns["odometry.final_position_error_m"].push_back(m.odometry.final_position_error_m);
      columns["odometry.final_heading_error_rad"].push_back(m.odometry.final_heading_error_rad);
      if (!m.slam) continue;
      columns["slam.ate_rmse_m"].push_back(m.slam->ate_rmse_m);
      columns["slam.final_position_error_m"].push_back(m.slam->final_position_error_m);
      columns["slam.final_heading_error_rad"].push_back(m.slam->final_heading_error_rad);
      columns["slam.anees_pose"].push_back(m.slam->mean_nees_pose);
      columns["slam.map.walls_found"].push_back(m.map.walls_found);
      columns["slam.map.walls_spurious"].push_back(m.map.walls_spurious);
      columns["slam.map.wall_angle_rmse_rad"].push_back(m.map.wall_angle_rmse_rad);
      columns["slam.map.wall_offset_rmse_m"].push_back(m.map.wall_offset_rmse_m);
      columns["slam.map.corners_found"].push_back(m.map.corners_found);
    }
    ordered_json metrics;
    for (const auto& [name, values] : columns) metrics[name] = Spread(values);
    e["metrics"] = metrics;
    per_estimator[estimator] = e;
    if (!o.run.quiet) {
      std::printf("%s: %d runs x %.0f s: ANEES(pose) %.2f, band [%.2f, %.2f], %.0f%% of steps inside\n",
                  estimator.c_str(), o.runs, o.run.duration_s, mc.pose.mean, mc.pose.band.lower,
                  mc.pose.band.upper, 100.0 * mc.pose.in_band_fraction);
    }
  }
  summary["estimators"] = per_estimator;
  const std::filesystem::path path = std::filesystem::path(o.run.out_dir) / "summary.json";
  std::ofstream out(path, std::ios::binary);
  if (!out) throw UsageError(path.string() + ": cannot open for writing");
  out << summary.dump(2) << "\n";
  return 0;
}

}  // namespace irslam::app
