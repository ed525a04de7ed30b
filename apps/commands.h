// The subcommands of the irslam program and their options (SPEC §8).
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "worlds/world.h"

namespace irslam::app {

struct RunOptions {
  std::string world_path;
  std::uint64_t seed{1};
  double duration_s{600.0};
  double physics_rate_hz{200.0};
  std::string controller{"wall-follow"};
  std::string script_path;
  double follow_distance_m{0.25};
  double speed_m_s{0.2};
  std::string estimator{"none"};
  std::string association{"oracle"};
  double wheel_tolerance{0.001};
  bool model_spot{false};
  bool estimate_wheels{false};
  std::vector<double> odometry_noise;  // {a_u, b_u}; empty ⇒ the calibrated constants
  std::string out_dir{"out/run"};
  std::string png_path;
  std::string frames_dir;
  std::string video_path;
  double fps{30.0};
  double speedup{20.0};
  int width{1280};
  int height{720};
  bool overwrite{false};
  bool quiet{false};
};

struct ValidateOptions {
  std::vector<std::string> paths;
  bool warnings_as_errors{false};
};

struct RenderOptions {
  std::string world_path;
  std::string out_path;
  int width{1280};
  int height{720};
  bool overwrite{false};
};

struct McOptions {
  RunOptions run;
  int runs{50};
  std::vector<std::string> estimators{"fej", "ekf"};
  int threads{0};  // 0 = all cores
  std::string shard;      // "I/N": this process runs shard I (0 ≤ I < N) of the seeds; "" = all
  bool keep_runs{false};  // every run's own outputs under DIR/runs/<estimator>/seed_<N>/
  bool plots{true};
  // Which of the options the user gave (set by the parser): mc refuses contradictions.
  bool estimator_given{false}, estimators_given{false}, association_given{false};
};

struct McMergeOptions {
  std::vector<std::string> shard_dirs;
  std::string out_dir;
  bool overwrite{false};
  bool plots{true};
  bool quiet{false};
};

struct ImportOptions {
  std::string plan_path;
  double px_per_m{0.0};
  std::string out_path;
  double snap_px{3.0};
  double thickness_m{0.10};
  bool keep_fixtures{false};
  bool overwrite{false};
};

struct GenerateOptions {
  int rooms{3};
  std::uint64_t seed{1};
  std::string out_path;
  bool overwrite{false};
};

struct CalibrateOptions {
  std::vector<std::string> world_paths;
  int runs{2};
  double duration_s{300.0};
  double window_s{5.0};  // about 1 m of travel at cruise speed
  std::uint64_t seed{1};
  std::vector<double> speeds{0.1, 0.2, 0.3};  // cruise speeds driven: |u| must vary for a_u vs b_u
  double wheel_tolerance{0.001};
  bool remove_wheel_bias{false};  // fit the white part only (for --estimate-wheels)
};

int RunCommand(const RunOptions& options);
int CalibrateOdometryCommand(const CalibrateOptions& options);
// The run configuration a set of run options describes (reads --script).
struct RunConfig;
RunConfig MakeRunConfig(const RunOptions& options);
// Throws UsageError naming the world file when its robot cannot run with `config`: the
// encoder rate must divide the physics rate, and the wall follower needs two IR sensors.
void CheckRunnable(const worlds::World& world, const RunConfig& config);
int ValidateCommand(const ValidateOptions& options);
int RenderCommand(const RenderOptions& options);
int McCommand(const McOptions& options);
int McMergeCommand(const McMergeOptions& options);
int ImportR2vCommand(const ImportOptions& options);
int GenerateCommand(const GenerateOptions& options);

// Holds every subcommand's options and knows which one was chosen.
struct CommandSet {
  RunOptions run;
  ValidateOptions validate;
  RenderOptions render;
  McOptions mc;
  McMergeOptions mc_merge;
  ImportOptions import_r2v;
  GenerateOptions generate;
  CalibrateOptions calibrate;
  std::function<int()> chosen;

  int Dispatch() const { return chosen(); }
};

void RegisterCommands(CLI::App& cli, CommandSet& commands);

}  // namespace irslam::app
