// One world's 10-minute loop, for profiling (`perf record -g build/bench/loop_profile W A`):
// runs irslam::app::Run (no outputs written) `repeat` times and prints the loop thread's CPU
// time, the real-time factor in simulated s per CPU s, and scenario association's counters.
//
//   build/bench/loop_profile apartments/r2v_01d1a3c5_typical scenario [repeat] [dense|compressed]
//                            [controller] [checkpoint budget bytes]
// controller: default wall-follow (irslam run's default: vacuum); budget: the scenario
// estimator's replay checkpoints (default ScenarioEstimator's, 0: every replay from the root).
#include <cstdio>
#include <ctime>
#include <memory>
#include <string>

#include "apps/commands.h"
#include "apps/run_loop.h"
#include "slam/scenario/scenario_estimator.h"
#include "worlds/world_loader.h"

namespace {

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Forwards to a scenario estimator that outlives the run (its counters are read after it).
class Keep final : public irslam::slam::Estimator {
 public:
  explicit Keep(std::shared_ptr<irslam::slam::scenario::ScenarioEstimator> e) : e_(std::move(e)) {}
  std::string_view name() const override { return e_->name(); }
  void Predict(std::int32_t l, std::int32_t r) override { e_->Predict(l, r); }
  void SetBumper(bool pressed) override { e_->SetBumper(pressed); }
  void Update(const std::vector<irslam::RangeReading>& scan,
              const std::vector<irslam::slam::OracleLabel>* oracle) override {
    e_->Update(scan, oracle);
  }
  irslam::Pose2 pose() const override { return e_->pose(); }
  Eigen::Matrix3d pose_covariance() const override { return e_->pose_covariance(); }
  std::vector<irslam::slam::MapFeature> map() const override { return e_->map(); }
  irslam::slam::EstimatorCounters counters() const override { return e_->counters(); }
  int hypotheses() const override { return e_->hypotheses(); }
  std::vector<irslam::slam::BeamDecision> decisions() const override { return e_->decisions(); }

 private:
  std::shared_ptr<irslam::slam::scenario::ScenarioEstimator> e_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s WORLD ASSOCIATION(oracle|scenario) [repeat] [dense|compressed] [controller] [budget]\n", argv[0]);
    return 2;
  }
  const std::string world_name = argv[1];
  const int repeat = argc > 3 ? std::stoi(argv[3]) : 1;
  const irslam::worlds::World world = irslam::worlds::LoadWorld(
      std::string(IRSLAM_SOURCE_DIR) + "/worlds/" + world_name + ".json");
  irslam::app::RunConfig config;
  config.duration_s = 600.0;
  config.estimator = irslam::app::EstimatorKind::kFej;
  config.association = irslam::app::ParseAssociationKind(argv[2]);
  config.compressed_filter.enabled = argc > 4 && std::string(argv[4]) == "compressed";
  if (argc > 5) config.controller.kind = argv[5];
  const std::size_t budget =
      argc > 6 ? std::stoull(argv[6])
               : irslam::slam::scenario::ScenarioEstimator::kDefaultCheckpointBudgetBytes;
  std::shared_ptr<irslam::slam::scenario::ScenarioEstimator> scenario;
  irslam::app::RunPlugins plugins;
  if (config.association == irslam::app::AssociationKind::kScenario) {
    plugins.estimator = [&](const irslam::slam::EstimatorDef& def) {
      scenario = std::make_shared<irslam::slam::scenario::ScenarioEstimator>(def, budget);
      return std::unique_ptr<irslam::slam::Estimator>(std::make_unique<Keep>(scenario));
    };
  }
  for (int r = 0; r < repeat; ++r) {
    const double t0 = ThreadCpuSeconds();
    const irslam::app::RunResult result = irslam::app::Run(world, config, {}, {}, plugins);
    const double cpu_s = ThreadCpuSeconds() - t0;
    std::printf("%s %s: %.3f CPU s, %.0fx real time, hypotheses_max %d\n", world_name.c_str(),
                argv[2], cpu_s, config.duration_s / cpu_s, result.hypotheses_max);
    if (scenario != nullptr) {
      const auto& c = scenario->scenario_counters();
      std::printf("  scans %lld children %lld materialised %lld merged %lld commits %lld "
                  "dropped %lld replays %lld max_branches %d\n",
                  static_cast<long long>(c.scans), static_cast<long long>(c.children_scored),
                  static_cast<long long>(c.branches_materialised), static_cast<long long>(c.merged),
                  static_cast<long long>(c.commits), static_cast<long long>(c.beams_dropped),
                  static_cast<long long>(c.replays), c.max_branches);
      std::printf("  replays from a checkpoint %lld, scans replayed %lld, checkpoints kept %lld, "
                  "checkpoint bytes max %lld\n",
                  static_cast<long long>(c.replays_from_checkpoint),
                  static_cast<long long>(c.scans_replayed),
                  static_cast<long long>(c.checkpoints_kept),
                  static_cast<long long>(c.checkpoint_bytes_max));
      std::printf("  map features %zu, state %d\n", scenario->map().size(),
                  scenario->best().filter.state_size());
    }
  }
  return 0;
}
