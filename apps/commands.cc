#include "apps/commands.h"

#include <utility>
#include <vector>

#include "apps/value_checks.h"

namespace irslam::app {
namespace {

// Parses an enumeration from its names at the border: the option's value becomes the
// enumerator, a wrong name gets "--estimator: expected one of none, ekf, fej, oc, got \"kalman\"".
template <typename Enum>
CLI::Validator Names(std::vector<std::pair<std::string, Enum>> names) {
  std::string list;
  for (const auto& [name, value] : names) list += (list.empty() ? "" : ", ") + name;
  return CLI::Validator(
      [names, list](std::string& input) -> std::string {
        for (const auto& [name, value] : names) {
          if (input == name) {
            input = std::to_string(static_cast<int>(value));
            return "";
          }
        }
        return "expected one of " + list + ", got \"" + input + "\"";
      },
      list);
}

// A run flag bound to a field of the run configuration: `field` gives the field of any
// RunConfig, so the flag writes o.config and, when given, overrides a --config file's value.
template <typename Field>
CLI::Option* Bind(CLI::App* sub, RunOptions& o, const std::string& name, Field field,
                  const std::string& help) {
  CLI::Option* option = sub->add_option(name, field(o.config), help);
  o.bindings.push_back({option, [field](RunConfig& to, const RunConfig& from) {
                          field(to) = field(const_cast<RunConfig&>(from));
                        }});
  return option;
}

template <typename Field>
CLI::Option* BindFlag(CLI::App* sub, RunOptions& o, const std::string& name, Field field,
                      const std::string& help) {
  CLI::Option* option = sub->add_flag(name, field(o.config), help);
  o.bindings.push_back({option, [field](RunConfig& to, const RunConfig& from) {
                          field(to) = field(const_cast<RunConfig&>(from));
                        }});
  return option;
}

void AddRunOptions(CLI::App* sub, RunOptions& o, bool with_outputs) {
  sub->add_option("WORLD", o.world_path, "World file (worlds/*.json); with --config: the config's world");
  sub->add_option("--config", o.config_path,
                  "Start from a run's config.json (reproduces it); flags given and --set override it")
      ->check(CLI::ExistingFile);
  sub->add_option("--set", o.settings,
                  "KEY=VALUE for any config.json key, dotted: --set estimator.scenario.max_branches=16");
  Bind(sub, o, "--seed", [](RunConfig& c) -> std::uint64_t& { return c.seed; },
       "Run seed: every random stream derives from it")->transform(SeedNumber())->capture_default_str();
  Bind(sub, o, "--duration", [](RunConfig& c) -> double& { return c.duration_s; }, "Simulated seconds")
      ->check(NumberIn(kDurationBounds))->capture_default_str();
  Bind(sub, o, "--physics-rate", [](RunConfig& c) -> double& { return c.physics_rate_hz; },
       "Physics steps per second")->check(NumberIn(kPhysicsRateBounds))->capture_default_str();
  Bind(sub, o, "--controller", [](RunConfig& c) -> std::string& { return c.controller.kind; },
       "vacuum | wall-follow | bounce | script")
      ->check(CLI::IsMember({"vacuum", "wall-follow", "bounce", "script"}))->capture_default_str();
  sub->add_option("--script", o.script_path,
                  "Script for --controller script: JSON list of {\"drive_m\"|\"turn_deg\"|\"wait_s\": value}");
  Bind(sub, o, "--follow-distance", [](RunConfig& c) -> double& { return c.controller.follow_distance_m; },
       "Wall-following distance (m)")->check(NumberIn(kFollowDistanceBounds))->capture_default_str();
  Bind(sub, o, "--edge-distance", [](RunConfig& c) -> double& { return c.controller.vacuum.edge_distance_m; },
       "Vacuum: the side beam's distance to the wall while edge cleaning (m)")
      ->check(NumberIn(kEdgeDistanceBounds))->capture_default_str();
  Bind(sub, o, "--speed", [](RunConfig& c) -> double& { return c.controller.speed_m_s; }, "Cruise speed (m/s)")
      ->check(NumberIn(kSpeedBounds))->capture_default_str();
  // Typed at the border: the names map to the enumerations, the message lists the valid ones.
  Bind(sub, o, "--estimator", [](RunConfig& c) -> EstimatorKind& { return c.estimator; },
       "none | ekf | fej | oc (default none; oc: observability-constrained EKF)")
      ->transform(Names<EstimatorKind>({{"none", EstimatorKind::kNone},
                                        {"ekf", EstimatorKind::kEkf},
                                        {"fej", EstimatorKind::kFej},
                                        {"oc", EstimatorKind::kOc}}));
  o.association_option =
      Bind(sub, o, "--association", [](RunConfig& c) -> AssociationKind& { return c.association; },
           "oracle | scenario (default oracle; needs --estimator ekf, fej or oc)")
          ->transform(Names<AssociationKind>(
              {{"oracle", AssociationKind::kOracle}, {"scenario", AssociationKind::kScenario}}));
  Bind(sub, o, "--wheel-tolerance", [](RunConfig& c) -> double& { return c.wheel_radius_tolerance_rel; },
       "Relative sigma of each wheel's true radius, drawn per run (unknown to the estimator)")
      ->check(NumberIn(kWheelToleranceBounds))->capture_default_str();
  BindFlag(sub, o, "--estimate-wheels,!--no-estimate-wheels", [](RunConfig& c) -> bool& { return c.estimate_wheels; },
           "The estimator estimates each wheel's radius error (prior sigma: --wheel-tolerance)");
  Bind(sub, o, "--contact-slip", [](RunConfig& c) -> double& { return c.contact_slip_sigma_rel; },
       "Relative sigma of the wheels' counts while the bumper is pressed (one scale error per contact episode; 0: not modelled)")
      ->check(NumberIn(kContactSlipBounds))->capture_default_str();
  Bind(sub, o, "--contact-slip-correlation", [](RunConfig& c) -> double& { return c.contact_slip_correlation; },
       "Correlation of the two wheels' contact slip (1: both slip together, pinned head-on; 0: independent)")
      ->check(NumberIn(kContactSlipCorrelationBounds))->capture_default_str();
  BindFlag(sub, o, "--model-quantisation,!--no-model-quantisation", [](RunConfig& c) -> bool& { return c.model_quantisation; },
           "The estimator reports the encoder counts' quantisation (floors of the wheel angles) with the pose covariance");
  BindFlag(sub, o, "--model-spot,!--no-model-spot", [](RunConfig& c) -> bool& { return c.model_spot; },
           "The estimator models the IR spot (nearest of its fan of rays) instead of one ray");
  sub->add_option("--odometry-noise", o.odometry_noise,
                  "Estimator odometry noise a_u,b_u[,c_u] (sigma_u = a_u*|u| + c_u*|u_R - u_L|/2 + b_u counts; "
                  "wheels uncorrelated); default: calibrated")
      ->expected(2, 3)->delimiter(',')
      ->check(NumberIn(kOdometryNoiseABounds).application_index(0))
      ->check(NumberIn(kOdometryNoiseBBounds).application_index(1))
      ->check(NumberIn(kOdometryNoiseABounds).application_index(2));
  sub->add_option("--out", o.out_dir, "Output directory")->capture_default_str();
  sub->add_flag("--overwrite", o.overwrite, "Replace outputs that already exist");
  sub->add_flag("-q,--quiet", o.quiet, "No progress bar and no summary line");
  if (!with_outputs) return;
  sub->add_option("--png", o.png_path,
                  "Write the final frame to this PNG (a bare file name goes into --out)");
  sub->add_option("--frames", o.frames_dir, "Write numbered PNG frames into this directory");
  sub->add_option("--video", o.video_path,
                  "Write a video (.mp4 H.264 or .gif) with ffmpeg (a bare file name goes into --out)");
  sub->add_option("--fps", o.fps, "Video frames per second")
      ->check(NumberIn(kFpsBounds))->capture_default_str();
  sub->add_option("--speedup", o.speedup, "Simulated seconds per video second")
      ->check(NumberIn(kSpeedupBounds))->capture_default_str();
  sub->add_option("--width", o.width, "Frame width (px)")
      ->transform(IntegerIn(kWidthBounds))->capture_default_str();
  sub->add_option("--height", o.height, "Frame height (px)")
      ->transform(IntegerIn(kHeightBounds))->capture_default_str();
}

}  // namespace

void RegisterCommands(CLI::App& cli, CommandSet& c) {
  CLI::App* run = cli.add_subcommand("run", "Run a robot in a world headless; write metrics, trajectory, map, pictures");
  // The program's default controller is the robot-vacuum mix (engine/vacuum_controller.h);
  // the library's RunConfig keeps the wall follower its loop tests were measured with, and so
  // does `mc` (its consistency figures).
  c.run.config.controller.kind = "vacuum";
  AddRunOptions(run, c.run, /*with_outputs=*/true);
  run->callback([&c] { c.chosen = [&c] { return RunCommand(c.run); }; });

  CLI::App* validate = cli.add_subcommand("validate", "Validate world files: exit 0 when all are valid, 2 otherwise");
  validate->add_option("FILES", c.validate.paths, "World files")->required();
  validate->add_flag("--strict", c.validate.warnings_as_errors, "Treat geometry warnings as errors");
  validate->callback([&c] { c.chosen = [&c] { return ValidateCommand(c.validate); }; });

  CLI::App* render = cli.add_subcommand("render", "Preview a world as a PNG: true map, corner types, patches, start");
  render->add_option("WORLD", c.render.world_path, "World file")->required();
  render->add_option("-o,--output", c.render.out_path, "PNG file to write")->required();
  render->add_option("--width", c.render.width, "Width (px)")
      ->transform(IntegerIn(kWidthBounds))->capture_default_str();
  render->add_option("--height", c.render.height, "Height (px)")
      ->transform(IntegerIn(kHeightBounds))->capture_default_str();
  render->add_flag("--overwrite", c.render.overwrite, "Replace the PNG if it exists");
  render->callback([&c] { c.chosen = [&c] { return RenderCommand(c.render); }; });

  CLI::App* mc = cli.add_subcommand("mc", "Monte Carlo over seeds: ANEES with its 95 % chi-square band, metric spreads");
  c.mc.run.out_dir = "out/mc";
  c.mc.run.config.duration_s = 120.0;
  AddRunOptions(mc, c.mc.run, /*with_outputs=*/false);
  mc->add_option("--runs", c.mc.runs, "Number of seeds (seed, seed+1, …)")
      ->transform(IntegerIn(kRunsBounds))->capture_default_str();
  CLI::Option* estimators = mc->add_option("--estimators", c.mc.estimators,
                                            "Estimators to compare, each over the same seeds (none, ekf, fej, oc)")
      ->check(CLI::IsMember({"ekf", "fej", "oc", "none"}))->delimiter(',')->capture_default_str();
  mc->add_option("--threads", c.mc.threads, "Worker threads (0 = all cores)")
      ->transform(IntegerIn(kThreadsBounds))->capture_default_str();
  mc->add_option("--shard", c.mc.shard,
                 "Run shard I of N (0 <= I < N) of the seeds; combine the shards with mc-merge");
  mc->add_flag("--keep-runs", c.mc.keep_runs,
               "Also write every run's own outputs into DIR/runs/<estimator>/seed_<N>/");
  mc->add_flag("--plots,!--no-plots", c.mc.plots, "Draw the PNG plots (matplotlib); default on");
  mc->callback([&c, mc, estimators] {
    c.mc.estimator_given = mc->get_option("--estimator")->count() > 0;
    c.mc.estimators_given = estimators->count() > 0;
    c.chosen = [&c] { return McCommand(c.mc); };
  });

  CLI::App* merge = cli.add_subcommand(
      "mc-merge", "Merge the shards of one mc sweep into exactly the single-machine outputs");
  merge->add_option("SHARDS", c.mc_merge.shard_dirs, "Output directories of `mc --shard I/N`")
      ->required();
  merge->add_option("--out", c.mc_merge.out_dir, "Output directory")->required();
  merge->add_flag("--overwrite", c.mc_merge.overwrite, "Replace outputs that already exist");
  merge->add_flag("--plots,!--no-plots", c.mc_merge.plots, "Draw the PNG plots (matplotlib); default on");
  merge->add_flag("-q,--quiet", c.mc_merge.quiet, "No summary lines");
  merge->callback([&c] { c.chosen = [&c] { return McMergeCommand(c.mc_merge); }; });

  CLI::App* imp = cli.add_subcommand("import-r2v", "Import a Raster-to-Vector floor plan as a world file");
  imp->add_option("PLAN", c.import_r2v.plan_path, "R2V annotation (.txt)")->required();
  imp->add_option("--px-per-m", c.import_r2v.px_per_m, "Plan scale: pixels per metre")
      ->required()->check(NumberIn({1.0, 10000.0, "plan scale in pixels per metre"}));
  imp->add_option("-o,--output", c.import_r2v.out_path, "World file to write (default: stdout)");
  imp->add_option("--snap-px", c.import_r2v.snap_px, "Endpoint snapping tolerance (px)")
      ->check(NumberIn({0.0, 20.0, "snapping tolerance in pixels"}))->capture_default_str();
  imp->add_option("--thickness", c.import_r2v.thickness_m, "Wall thickness (m)")
      ->check(NumberIn({0.02, 0.5, "wall thickness in metres"}))->capture_default_str();
  imp->add_flag("--keep-fixtures", c.import_r2v.keep_fixtures, "Keep fixture icons (bathtub, toilet, …) as obstacles");
  imp->add_flag("--overwrite", c.import_r2v.overwrite, "Replace the output if it exists");
  imp->callback([&c] { c.chosen = [&c] { return ImportR2vCommand(c.import_r2v); }; });

  CLI::App* cal = cli.add_subcommand("calibrate-odometry",
      "Fit the odometry noise sigma_u = a_u*|u| + b_u to the simulator's real encoder error");
  cal->add_option("WORLDS", c.calibrate.world_paths, "World files to drive in")->required();
  cal->add_option("--runs", c.calibrate.runs, "Seeds per world")
      ->transform(IntegerIn({1, 1000, "seeds per world"}))->capture_default_str();
  cal->add_option("--duration", c.calibrate.duration_s, "Simulated seconds per run")
      ->check(NumberIn(kDurationBounds))->capture_default_str();
  cal->add_option("--window", c.calibrate.window_s, "Error window (s)")
      ->check(NumberIn({0.01, 60.0, "error window in seconds"}))->capture_default_str();
  cal->add_option("--seed", c.calibrate.seed, "First seed")
      ->transform(SeedNumber())->capture_default_str();
  cal->add_option("--speeds", c.calibrate.speeds, "Cruise speeds to drive at (m/s)")
      ->delimiter(',')->check(NumberIn(kSpeedBounds));
  cal->add_option("--wheel-tolerance", c.calibrate.wheel_tolerance,
                  "Relative sigma of each wheel's true radius, drawn per run")
      ->check(NumberIn(kWheelToleranceBounds))->capture_default_str();
  cal->add_flag("--remove-wheel-bias", c.calibrate.remove_wheel_bias,
                "Take each run's wheel-radius error out first: the noise for --estimate-wheels");
  cal->add_option("--controllers", c.calibrate.controllers,
                  "Driving to fit the noise to, each in every world")
      ->delimiter(',')->check(CLI::IsMember({"wall-follow", "vacuum", "bounce"}))->capture_default_str();
  cal->add_flag("--skip-contact", c.calibrate.skip_contact,
                "Leave out intervals with the bumper pressed (the estimator's contact slip model covers them)");
  cal->add_flag("--fit-turn", c.calibrate.fit_turn,
                "Also fit a per-turn term: sigma_u = a_u*|u| + c_u*|u_R - u_L|/2 + b_u");
  cal->add_option("--wheel-base-scale", c.calibrate.wheel_base_scale,
                  "Recover the true counts with the world's wheel base times this (the estimator's "
                  "estimator.wheel_base_scale); the fitted effective one is printed either way")
      ->check(NumberIn(kWheelBaseScaleBounds))->capture_default_str();
  cal->callback([&c] { c.chosen = [&c] { return CalibrateOdometryCommand(c.calibrate); }; });

  CLI::App* cov = cli.add_subcommand("coverage",
      "Coverage sweep: worlds x seeds for their cleaning time (20 min per 25 m2, at least 20 min); prints the table");
  cov->add_option("WORLDS", c.coverage.world_paths, "World files");
  cov->add_option("--generated", c.coverage.generated,
                  "Also generated apartments with these seeds, e.g. 1-100 (rooms = 1 + (seed-1) % 8)");
  cov->add_option("--seeds", c.coverage.seeds, "Run seeds, e.g. 1-3")->capture_default_str();
  cov->add_option("--controller", c.coverage.controller, "vacuum | wall-follow | bounce")
      ->check(CLI::IsMember({"vacuum", "wall-follow", "bounce"}))->capture_default_str();
  cov->add_option("--duration", c.coverage.duration_s, "Simulated seconds per run (default: the cleaning time)")
      ->check(NumberIn(kDurationBounds));
  cov->add_option("--threads", c.coverage.threads, "Runs in parallel")->check(CLI::Range(1, 64))->capture_default_str();
  cov->add_option("--json", c.coverage.json_path, "Also write every run's figures to this JSON file");
  cov->add_flag("--overwrite", c.coverage.overwrite, "Replace the JSON file if it exists");
  cov->add_flag("-q,--quiet", c.coverage.quiet, "No progress bar");
  cov->callback([&c] { c.chosen = [&c] { return CoverageCommand(c.coverage); }; });

  CLI::App* gen = cli.add_subcommand("generate", "Generate a random rectilinear apartment (valid by construction)");
  gen->add_option("--rooms", c.generate.rooms, "Number of rooms")
      ->transform(IntegerIn({1, 40, "number of rooms"}))->capture_default_str();
  gen->add_option("--seed", c.generate.seed, "Seed")->transform(SeedNumber())->capture_default_str();
  gen->add_option("-o,--output", c.generate.out_path, "World file to write")->required();
  gen->add_flag("--overwrite", c.generate.overwrite, "Replace the output if it exists");
  gen->callback([&c] { c.chosen = [&c] { return GenerateCommand(c.generate); }; });
}

}  // namespace irslam::app
