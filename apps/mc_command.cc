// `irslam mc`: Monte Carlo over seeds, in parallel over the machine's cores. Writes
// summary.json with, per estimator, the time-averaged ANEES of the pose, the fraction of
// steps inside the two-sided 95 % chi-square band of χ²_{3N}/N, and each metric's mean
// and spread (SPEC §6, §8).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "apps/commands.h"
#include "apps/output_guard.h"
#include "apps/progress_bar.h"
#include "apps/run_metrics.h"
#include "apps/run_outputs.h"
#include "slam/chi_square.h"
#include "slam/evaluation.h"
#include "worlds/true_map.h"
#include "worlds/world_loader.h"

namespace irslam::app {
namespace {

using nlohmann::ordered_json;

struct Stat {
  double mean{0.0}, stddev{0.0}, min{0.0}, max{0.0};
};

Stat Summarise(const std::vector<double>& v) {
  Stat s;
  if (v.empty()) return s;
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.stddev = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  return s;
}

ordered_json StatJson(const Stat& s) {
  return {{"mean", s.mean}, {"std", s.stddev}, {"min", s.min}, {"max", s.max}};
}

// Per-run numbers kept for the summary.
struct RunRow {
  RunMetrics metrics;
  std::vector<double> nees_pose, nees_position, nees_heading;  // per step
};

}  // namespace

int McCommand(const McOptions& o) {
  const worlds::World world = worlds::LoadWorld(o.run.world_path);
  const worlds::TrueMap true_map = worlds::ComputeTrueMap(world);
  PrepareOutputDir(o.run.out_dir, {"summary.json"}, o.run.overwrite);
  const int threads =
      o.threads > 0 ? o.threads : std::max(1u, std::thread::hardware_concurrency());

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
    const RunConfig base = MakeRunConfig(run_options);
    std::vector<RunRow> rows(static_cast<std::size_t>(o.runs));
    std::atomic<int> next{0};
    std::atomic<int> done{0};
    std::mutex progress_mutex;
    ProgressBar bar("mc " + estimator, !o.run.quiet && ProgressBar::StderrIsTerminal());
    auto worker = [&] {
      for (int i = next++; i < o.runs; i = next++) {
        RunConfig config = base;
        config.seed = o.run.seed + static_cast<std::uint64_t>(i);
        const RunResult result = Run(world, config);
        RunRow row;
        row.metrics = ComputeMetrics(world, true_map, config, result);
        for (const StepRecord& s : result.steps) {
          const slam::PoseNees nees = slam::ComputePoseNees(s.truth, s.estimate, ToMatrix(s.estimate_cov));
          row.nees_pose.push_back(nees.pose);
          row.nees_position.push_back(nees.position);
          row.nees_heading.push_back(nees.heading);
        }
        rows[static_cast<std::size_t>(i)] = std::move(row);
        std::lock_guard<std::mutex> lock(progress_mutex);
        bar.Update(static_cast<double>(++done) / o.runs);
      }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < std::min(threads, o.runs); ++t) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
    bar.Finish();

    // ANEES(k) = (1/N) Σᵢ εᵢ(k) at each step k, then its time average and the fraction of
    // steps inside the band.
    const std::size_t steps = rows.front().nees_pose.size();
    const auto skip = static_cast<std::size_t>(std::llround(kAneesSkip_s * world.robot.encoder_rate_hz));
    const slam::ChiSquareBand band3 = slam::AverageNeesBand(o.runs, 3);
    const slam::ChiSquareBand band2 = slam::AverageNeesBand(o.runs, 2);
    const slam::ChiSquareBand band1 = slam::AverageNeesBand(o.runs, 1);
    double sum3 = 0, sum2 = 0, sum1 = 0;
    std::size_t in3 = 0, in2 = 0, in1 = 0, counted = 0;
    for (std::size_t k = skip; k < steps; ++k) {
      double a3 = 0, a2 = 0, a1 = 0;
      for (const RunRow& r : rows) {
        a3 += r.nees_pose[k];
        a2 += r.nees_position[k];
        a1 += r.nees_heading[k];
      }
      a3 /= o.runs;
      a2 /= o.runs;
      a1 /= o.runs;
      sum3 += a3;
      sum2 += a2;
      sum1 += a1;
      in3 += band3.Contains(a3);
      in2 += band2.Contains(a2);
      in1 += band1.Contains(a1);
      ++counted;
    }
    const double n = std::max<std::size_t>(counted, 1);
    ordered_json e;
    e["anees_pose_mean"] = sum3 / n;
    e["anees_pose_in_band_fraction"] = in3 / n;
    e["anees_band"] = {band3.lower, band3.upper};
    e["anees_position_mean"] = sum2 / n;
    e["anees_position_in_band_fraction"] = in2 / n;
    e["anees_position_band"] = {band2.lower, band2.upper};
    e["anees_heading_mean"] = sum1 / n;
    e["anees_heading_in_band_fraction"] = in1 / n;
    e["anees_heading_band"] = {band1.lower, band1.upper};
    e["anees_skipped_s"] = kAneesSkip_s;
    std::map<std::string, std::vector<double>> columns;
    for (const RunRow& r : rows) {
      const RunMetrics& m = r.metrics;
      columns["distance_m"].push_back(m.distance_m);
      columns["realtime_factor"].push_back(m.realtime_factor);
      columns["odometry.ate_rmse_m"].push_back(m.odometry.ate_rmse_m);
      columns["odometry.final_heading_error_rad"].push_back(m.odometry.final_heading_error_rad);
      if (m.slam) {
        columns["slam.ate_rmse_m"].push_back(m.slam->ate_rmse_m);
        columns["slam.final_position_error_m"].push_back(m.slam->final_position_error_m);
        columns["slam.final_heading_error_rad"].push_back(m.slam->final_heading_error_rad);
        columns["slam.anees_pose"].push_back(m.slam->mean_nees_pose);
        columns["slam.map.walls_found"].push_back(m.map.walls_found);
        columns["slam.map.walls_spurious"].push_back(m.map.walls_spurious);
        columns["slam.map.wall_angle_rmse_rad"].push_back(m.map.wall_angle_rmse_rad);
        columns["slam.map.wall_offset_rmse_m"].push_back(m.map.wall_offset_rmse_m);
      }
    }
    ordered_json metrics;
    for (const auto& [name, values] : columns) metrics[name] = StatJson(Summarise(values));
    e["metrics"] = metrics;
    per_estimator[estimator] = e;
    if (!o.run.quiet) {
      std::printf("%s: %d runs x %.0f s: ANEES(pose) %.2f (band [%.2f, %.2f], %.0f%% of steps inside)\n",
                  estimator.c_str(), o.runs, o.run.duration_s, sum3 / n, band3.lower,
                  band3.upper, 100.0 * in3 / n);
    }
  }
  summary["estimators"] = per_estimator;
  std::ofstream out(std::filesystem::path(o.run.out_dir) / "summary.json", std::ios::binary);
  if (!out) throw UsageError(o.run.out_dir + "/summary.json: cannot open for writing");
  out << summary.dump(2) << "\n";
  return 0;
}

}  // namespace irslam::app
