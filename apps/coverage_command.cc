// `irslam coverage`: the coverage sweep of issue 11 — every given world (and generated
// apartments) × seeds, each for its cleaning time (CleaningTime_s), with the default
// controller; prints one row per world and a summary of the bounds
// (boundary_seen_fraction ≥ 0.9, floor_coverage_fraction ≥ 0.6, no trap window).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "apps/commands.h"
#include "apps/coverage.h"
#include "apps/output_guard.h"
#include "apps/progress_bar.h"
#include "apps/run_metrics.h"
#include "worlds/true_map.h"
#include "worlds/authoring/world_generator.h"
#include "worlds/world_loader.h"

namespace irslam::app {
namespace {

using nlohmann::ordered_json;

struct Job {
  std::string label;       // file stem or "generated rooms R seed S"
  std::string path;        // empty for a generated world
  int rooms{0};
  std::uint64_t world_seed{0};
  std::uint64_t seed{1};   // run seed
};

struct Outcome {
  RunMetrics metrics;
  double cleaning_time_s{0.0};
  std::string error;
};

// "1-100", "1,2,5", "3": decimal, ascending ranges, each value ≥ 1.
std::vector<std::uint64_t> ParseList(const std::string& text, const char* option) {
  std::vector<std::uint64_t> out;
  std::size_t pos = 0;
  auto number = [&](std::size_t& at) {
    std::size_t end = at;
    while (end < text.size() && std::isdigit(static_cast<unsigned char>(text[end]))) ++end;
    if (end == at || end - at > 9) {
      throw UsageError(std::string(option) + " " + text + ": expected numbers like 1-100 or 1,2,5");
    }
    const std::uint64_t v = std::stoull(text.substr(at, end - at));
    at = end;
    return v;
  };
  while (pos < text.size()) {
    const std::uint64_t a = number(pos);
    std::uint64_t b = a;
    if (pos < text.size() && text[pos] == '-') {
      ++pos;
      b = number(pos);
    }
    if (a < 1 || b < a || b - a > 100000) {
      throw UsageError(std::string(option) + " " + text + ": expected ascending ranges of numbers ≥ 1");
    }
    for (std::uint64_t v = a; v <= b; ++v) out.push_back(v);
    if (pos < text.size()) {
      if (text[pos] != ',') throw UsageError(std::string(option) + " " + text + ": expected ',' between items");
      ++pos;
    }
  }
  return out;
}

worlds::World JobWorld(const Job& job) {
  if (!job.path.empty()) return worlds::LoadWorld(job.path);
  // What a user gets from `irslam generate`: the JSON, loaded back strictly.
  const worlds::World generated = worlds::GenerateApartment(job.rooms, job.world_seed);
  return worlds::ParseWorld(worlds::WorldToJson(generated), job.label + ".json");
}

Outcome RunJob(const Job& job, const CoverageOptions& o) {
  Outcome out;
  const worlds::World world = JobWorld(job);
  const worlds::TrueMap map = worlds::ComputeTrueMap(world);
  RunConfig config;
  config.seed = job.seed;
  config.controller.kind = o.controller;
  {
    const CoverageTracker tracker(world);
    out.cleaning_time_s = o.duration_s > 0.0 ? o.duration_s : CleaningTime_s(tracker.reachable_m2());
  }
  config.duration_s = out.cleaning_time_s;
  const RunResult result = Run(world, config);
  out.metrics = ComputeMetrics(world, map, config, result);
  return out;
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string Minutes(const std::optional<double>& t) {
  if (!t) return "   -  ";
  char buf[16];
  std::snprintf(buf, sizeof buf, "%6.1f", *t / 60.0);
  return buf;
}

}  // namespace

int CoverageCommand(const CoverageOptions& o) {
  const std::vector<std::uint64_t> seeds = ParseList(o.seeds, "--seeds");
  std::vector<std::uint64_t> generated;
  if (!o.generated.empty()) generated = ParseList(o.generated, "--generated");
  if (o.world_paths.empty() && generated.empty()) {
    throw UsageError("coverage: expected world files and/or --generated SEEDS");
  }
  if (!o.json_path.empty()) CheckWritableFile(o.json_path, o.overwrite);

  std::vector<Job> jobs;
  for (const std::string& path : o.world_paths) {
    worlds::LoadWorld(path);  // bad input fails before any run
    for (std::uint64_t s : seeds) {
      jobs.push_back({std::filesystem::path(path).stem().string(), path, 0, 0, s});
    }
  }
  for (std::uint64_t g : generated) {
    const int rooms = GeneratedRooms(g);
    for (std::uint64_t s : seeds) {
      jobs.push_back({"generated-" + std::to_string(rooms) + "r-s" + std::to_string(g), "", rooms, g, s});
    }
  }

  std::vector<Outcome> outcomes(jobs.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex progress_mutex;
  ProgressBar bar("coverage", !o.quiet && ProgressBar::StderrIsTerminal());
  auto worker = [&] {
    for (std::size_t k = next++; k < jobs.size(); k = next++) {
      try {
        outcomes[k] = RunJob(jobs[k], o);
      } catch (const std::exception& e) {
        outcomes[k].error = e.what();
      }
      const std::size_t d = ++done;
      std::lock_guard<std::mutex> lock(progress_mutex);
      bar.Update(static_cast<double>(d) / static_cast<double>(jobs.size()));
    }
  };
  const int threads = std::max(1, std::min<int>(o.threads, static_cast<int>(jobs.size())));
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  bar.Finish();

  // One row per world: reachable floor, cleaning time, then per seed coverage / boundary.
  std::printf("%-34s %7s %6s | %-24s | %-20s | %6s %6s | %5s | %s\n", "world", "floor", "time",
              "floor coverage per seed", "boundary seen", "t50", "t90", "bumps", "trap windows");
  std::printf("%-34s %7s %6s | %-24s | %-20s | %6s %6s | %5s | %s\n", "", "m²", "min", "", "",
              "min", "min", "/min", "");
  std::vector<double> coverage, boundary, t50, t90, bumps;
  int runs_ok = 0, below_coverage = 0, below_boundary = 0, trapped = 0, never_50 = 0, never_90 = 0, errors = 0;
  ordered_json json_runs = ordered_json::array();
  for (std::size_t k = 0; k < jobs.size();) {
    std::size_t end = k;
    while (end < jobs.size() && jobs[end].label == jobs[k].label) ++end;
    std::string cov_text, seen_text;
    std::vector<double> row_t50, row_t90, row_bumps;
    int row_traps = 0;
    double floor_m2 = 0.0, time_s = 0.0;
    for (std::size_t i = k; i < end; ++i) {
      const Outcome& out = outcomes[i];
      if (!out.error.empty()) {
        ++errors;
        cov_text += " error";
        std::fprintf(stderr, "irslam: coverage: %s seed %llu: %s\n", jobs[i].label.c_str(),
                     static_cast<unsigned long long>(jobs[i].seed), out.error.c_str());
        continue;
      }
      const RunMetrics& m = out.metrics;
      const CoverageMetrics& c = m.coverage;
      ++runs_ok;
      floor_m2 = c.reachable_floor_m2;
      time_s = out.cleaning_time_s;
      char buf[32];
      std::snprintf(buf, sizeof buf, " %.3f", c.floor_coverage_fraction);
      cov_text += buf;
      std::snprintf(buf, sizeof buf, " %.3f", m.boundary_seen_fraction);
      seen_text += buf;
      coverage.push_back(c.floor_coverage_fraction);
      boundary.push_back(m.boundary_seen_fraction);
      if (c.time_to_50_s) { t50.push_back(*c.time_to_50_s); row_t50.push_back(*c.time_to_50_s); } else { ++never_50; }
      if (c.time_to_90_s) { t90.push_back(*c.time_to_90_s); row_t90.push_back(*c.time_to_90_s); } else { ++never_90; }
      bumps.push_back(c.bumps_per_minute);
      row_bumps.push_back(c.bumps_per_minute);
      row_traps += c.trap_windows;
      below_coverage += c.floor_coverage_fraction < 0.6;
      below_boundary += m.boundary_seen_fraction < 0.9;
      trapped += c.trap_windows > 0;
      ordered_json r;
      r["world"] = jobs[i].label;
      r["seed"] = jobs[i].seed;
      r["cleaning_time_s"] = out.cleaning_time_s;
      r["reachable_floor_m2"] = c.reachable_floor_m2;
      r["floor_coverage_fraction"] = c.floor_coverage_fraction;
      r["boundary_seen_fraction"] = m.boundary_seen_fraction;
      r["coverage_time_50_s"] = c.time_to_50_s ? ordered_json(*c.time_to_50_s) : ordered_json(nullptr);
      r["coverage_time_90_s"] = c.time_to_90_s ? ordered_json(*c.time_to_90_s) : ordered_json(nullptr);
      r["bumps_per_minute"] = c.bumps_per_minute;
      r["trap_windows"] = c.trap_windows;
      r["low_gain_windows"] = c.low_gain_windows;
      r["first_trap_s"] = c.first_trap_s ? ordered_json(*c.first_trap_s) : ordered_json(nullptr);
      r["in_place_turning_s"] = c.in_place_turning_s;
      r["bumper_pressed_s"] = c.bumper_pressed_s;
      json_runs.push_back(r);
    }
    auto median_opt = [](const std::vector<double>& v) {
      return v.empty() ? std::optional<double>{} : std::optional<double>{Median(v)};
    };
    std::printf("%-34s %7.1f %6.0f |%-25s |%-21s | %s %s | %5.2f | %d\n", jobs[k].label.c_str(), floor_m2,
                time_s / 60.0, cov_text.c_str(), seen_text.c_str(), Minutes(median_opt(row_t50)).c_str(),
                Minutes(median_opt(row_t90)).c_str(), Median(row_bumps), row_traps);
    k = end;
  }
  auto worst = [](const std::vector<double>& v) {
    return v.empty() ? std::nan("") : *std::min_element(v.begin(), v.end());
  };
  std::printf("\n%d runs (%d failed to run). floor_coverage_fraction: median %.3f, worst %.3f, "
              "%d runs below 0.6\n", runs_ok, errors, Median(coverage), worst(coverage), below_coverage);
  std::printf("boundary_seen_fraction: median %.3f, worst %.3f, %d runs below 0.9\n", Median(boundary),
              worst(boundary), below_boundary);
  std::printf("time to 50 %%: median %.1f min (%d runs never); time to 90 %%: median %.1f min "
              "(%d runs never); bumps per minute: median %.2f\n",
              Median(t50) / 60.0, never_50, Median(t90) / 60.0, never_90, Median(bumps));
  std::printf("runs with a trap window (60 s, < 0.25 m² new floor, bumping or turning in place): %d\n",
              trapped);
  if (!o.json_path.empty()) {
    ordered_json j;
    j["controller"] = o.controller;
    j["seeds"] = o.seeds;
    j["generated"] = o.generated;
    j["rooms_rule"] = "rooms = 1 + (seed - 1) % 8";
    j["runs"] = json_runs;
    WriteOutputFile(o.json_path, j.dump(2) + "\n");
  }
  return errors > 0 ? 1 : 0;
}

int GeneratedRooms(std::uint64_t seed) { return 1 + static_cast<int>((seed - 1) % 8); }

}  // namespace irslam::app
