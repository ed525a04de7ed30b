// The subcommands of the irslam program and their options (SPEC §8).
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "apps/run_loop.h"
#include "worlds/world.h"

namespace irslam::app {

// A run as the command line gives it. The flags bind to `config` directly, so RunConfig's
// in-class defaults (and the engine's and estimator's definition structs they hold) are the
// only defaults; --config FILE starts from a config.json instead, and the flags given on the
// command line, then --set, override it.
struct RunOptions {
  std::string world_path;             // WORLD; optional with --config (its world is used)
  std::string config_path;            // --config: a config.json written by a run
  std::vector<std::string> settings;  // --set KEY=VALUE, config.json's keys dotted
  std::string script_path;            // --script for --controller script
  std::vector<double> odometry_noise;  // --odometry-noise a_u,b_u[,c_u]; empty ⇒ calibrated
  RunConfig config;
  // Each run flag with the copy of its value, so that flags given override --config.
  struct Binding {
    const CLI::Option* option;
    std::function<void(RunConfig& to, const RunConfig& from)> copy;
  };
  std::vector<Binding> bindings;
  const CLI::Option* association_option{nullptr};
  // Outputs: they change no result and are not part of config.json.
  std::string out_dir{"out/run"};
  std::string png_path;  // a bare file name goes into out_dir; a path with a directory as given
  std::string frames_dir;
  std::string video_path;
  double fps{30.0};
  double speedup{20.0};
  int width{1280};
  int height{720};
  bool overwrite{false};
  bool quiet{false};
};

// The configuration a run's options resolve to, and the world it runs in.
struct ResolvedRun {
  RunConfig config;
  std::string world_path;
  std::string expected_world_sha256;  // from --config: the world must be the one it ran in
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
  bool estimator_given{false}, estimators_given{false};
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

// `irslam coverage`: the coverage sweep (apps/coverage_command.cc).
struct CoverageOptions {
  std::vector<std::string> world_paths;
  std::string generated;           // generated apartments' seeds, "1-100"; rooms: GeneratedRooms
  std::string seeds{"1-3"};        // run seeds
  std::string controller{"vacuum"};
  double duration_s{0.0};          // 0: each world's cleaning time (CleaningTime_s)
  int threads{1};
  std::string json_path;
  bool overwrite{false};
  bool quiet{false};
};

// Rooms of the generated apartment with seed `seed` in the coverage sweep: 1 + (seed − 1) % 8,
// so seeds 1–100 hold flats of 1 to 8 rooms, each count 12 or 13 times.
int GeneratedRooms(std::uint64_t seed);

struct CalibrateOptions {
  std::vector<std::string> world_paths;
  int runs{2};
  double duration_s{300.0};
  double window_s{5.0};  // about 1 m of travel at cruise speed
  std::uint64_t seed{1};
  std::vector<double> speeds{0.1, 0.2, 0.3};  // cruise speeds driven: |u| must vary for a_u vs b_u
  double wheel_tolerance{0.001};
  bool remove_wheel_bias{false};  // fit the white part only (for --estimate-wheels)
  std::vector<std::string> controllers{"wall-follow"};  // the driving the noise is fitted to, each
  bool fit_turn{false};      // fit the per-turn term c_u as well (σ_u = a_u|u| + c_u t + b_u)
  bool skip_contact{false};  // leave out intervals with the bumper pressed (contact slip models them)
  // The true counts are recovered with the world's wheel base times this (the estimator's
  // estimator.wheel_base_scale): the noise fitted is then what is left beside that wheel base.
  double wheel_base_scale{1.0};
};

int RunCommand(const RunOptions& options);
int CalibrateOdometryCommand(const CalibrateOptions& options);
int CoverageCommand(const CoverageOptions& options);
// The run configuration a set of run options describes: --config, the flags given, --script,
// --set. Throws UsageError for a bad file or a combination that cannot run (scenario
// association without an estimator, a script without --controller script).
ResolvedRun ResolveRun(const RunOptions& options);
// Loads the run's world; with --config, checks it is the world the configuration ran in
// (same SHA-256). Throws WorldError or UsageError.
worlds::World LoadResolvedWorld(const ResolvedRun& run);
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
  CoverageOptions coverage;
  std::function<int()> chosen;

  int Dispatch() const { return chosen(); }
};

void RegisterCommands(CLI::App& cli, CommandSet& commands);

}  // namespace irslam::app
