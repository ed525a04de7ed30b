#include "apps/monte_carlo.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>

namespace irslam::app {
namespace {

struct NeesSeries {
  std::vector<double> pose, position, heading;
};

AneesSummary Summarise(const std::vector<NeesSeries>& series,
                       std::vector<double> NeesSeries::*member, int dof, std::size_t skip) {
  AneesSummary s;
  const int runs = static_cast<int>(series.size());
  s.band = slam::AverageNeesBand(runs, dof);
  std::size_t steps = std::numeric_limits<std::size_t>::max();
  for (const NeesSeries& r : series) steps = std::min(steps, (r.*member).size());
  double sum = 0.0;
  std::size_t inside = 0, counted = 0;
  for (std::size_t k = skip; k < steps; ++k) {
    double anees = 0.0;
    for (const NeesSeries& r : series) anees += (r.*member)[k];
    anees /= runs;
    if (std::isnan(anees)) continue;  // undefined in some run
    sum += anees;
    inside += s.band.Contains(anees) ? 1 : 0;
    ++counted;
  }
  if (counted > 0) {
    s.mean = sum / static_cast<double>(counted);
    s.in_band_fraction = static_cast<double>(inside) / static_cast<double>(counted);
  }
  return s;
}

}  // namespace

MonteCarloResult RunMonteCarlo(const worlds::World& world, const worlds::TrueMap& true_map,
                               const RunConfig& config, int runs, int threads,
                               const std::function<void(double)>& progress) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  MonteCarloResult out;
  out.runs = runs;
  out.skipped_s = kAneesSkip_s;
  out.metrics.resize(static_cast<std::size_t>(runs));
  std::vector<NeesSeries> series(static_cast<std::size_t>(runs));
  std::atomic<int> next{0};
  int done = 0;
  std::mutex mutex;
  auto worker = [&] {
    for (int i = next++; i < runs; i = next++) {
      RunConfig c = config;
      c.seed = config.seed + static_cast<std::uint64_t>(i);
      const RunResult result = Run(world, c);
      NeesSeries s;
      s.pose.reserve(result.steps.size());
      for (const StepRecord& step : result.steps) {
        const slam::PoseNees nees =
            slam::ComputePoseNees(step.truth, step.estimate, ToMatrix(step.estimate_cov));
        // NaN marks a step whose covariance is singular (the exactly known start pose):
        // NEES is undefined there and the step is left out, as in EvaluateTrajectory.
        const double nan = std::nan("");
        s.pose.push_back(nees.valid ? nees.pose : nan);
        s.position.push_back(nees.valid ? nees.position : nan);
        s.heading.push_back(nees.valid ? nees.heading : nan);
      }
      out.metrics[static_cast<std::size_t>(i)] = ComputeMetrics(world, true_map, c, result);
      series[static_cast<std::size_t>(i)] = std::move(s);
      std::lock_guard<std::mutex> lock(mutex);
      ++done;
      if (progress) progress(static_cast<double>(done) / runs);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::min(threads, runs); ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();

  const auto skip = static_cast<std::size_t>(std::llround(kAneesSkip_s * world.robot.encoder_rate_hz));
  out.pose = Summarise(series, &NeesSeries::pose, 3, skip);
  out.position = Summarise(series, &NeesSeries::position, 2, skip);
  out.heading = Summarise(series, &NeesSeries::heading, 1, skip);
  return out;
}

}  // namespace irslam::app
