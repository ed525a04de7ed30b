// Long-run health (issue 13): a run that streams its steps keeps none of them and gives the
// bytes and numbers of one that keeps them all; the estimate stays finite with a symmetric
// positive definite covariance at every step; and the program's peak memory does not grow
// with the simulated duration. The hour-long version is scripts/long_run.sh (README, "Long
// runs").
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <optional>
#include <string>

#include "apps/output_guard.h"
#include "apps/run_loop.h"
#include "apps/run_metrics.h"
#include "apps/run_outputs.h"
#include "slam/trajectory_evaluation.h"
#include "tests/apps/program_runner.h"
#include "worlds/true_map.h"
#include "worlds/world_loader.h"

namespace irslam::app {
namespace {

using irslam::testing::FreshDir;
using irslam::testing::kWorldsDir;
using irslam::testing::Slurp;

RunConfig Config(double duration_s, EstimatorKind estimator, AssociationKind association,
                 std::uint64_t seed) {
  RunConfig c;
  c.duration_s = duration_s;
  c.estimator = estimator;
  c.association = association;
  c.seed = seed;
  return c;
}

struct Case {
  std::string world;
  RunConfig config;
};

class StreamedRunTest : public ::testing::TestWithParam<int> {};

// What `irslam run` does (stream) against what the library's kept steps give, file by file.
TEST_P(StreamedRunTest, GivesTheBytesOfTheKeptSteps) {
  const Case cases[] = {
      {"rectangle.json", Config(120.0, EstimatorKind::kFej, AssociationKind::kScenario, 3)},
      {"l_room.json", Config(90.0, EstimatorKind::kEkf, AssociationKind::kOracle, 5)},
      {"furniture_room.json", Config(90.0, EstimatorKind::kNone, AssociationKind::kOracle, 7)},
  };
  const Case& c = cases[GetParam()];
  const worlds::World world = worlds::LoadWorld(kWorldsDir + c.world);
  const worlds::TrueMap true_map = worlds::ComputeTrueMap(world);
  const std::filesystem::path dir = FreshDir("long_run_stream_" + std::to_string(GetParam()));
  std::filesystem::create_directories(dir);

  const RunResult kept = app::Run(world, c.config);
  ASSERT_EQ(kept.step_count, static_cast<std::int64_t>(kept.steps.size()));
  const RunMetrics kept_metrics = ComputeMetrics(world, true_map, c.config, kept);
  WriteTrajectoryCsv(dir / "kept.csv", kept, world.robot.sensors.size());

  StepMetrics sums(world);
  std::int64_t seen = 0;
  RunResult streamed;
  {
    OutputFile csv(dir / "streamed.csv");
    TrajectoryCsvWriter rows(csv, world.robot.sensors.size());
    streamed = app::Run(world, c.config, [&](const StepView& view) {
      EXPECT_TRUE(view.steps.empty());
      rows.Add(view.step);
      sums.Add(view.step);
      ++seen;
    }, {}, {}, StepStorage::kStream);
    rows.Finish();
    csv.Commit();
  }
  EXPECT_TRUE(streamed.steps.empty());
  EXPECT_EQ(streamed.step_count, kept.step_count);
  EXPECT_EQ(seen, kept.step_count);
  EXPECT_EQ(sums.steps(), kept.step_count);
  EXPECT_EQ(Slurp(dir / "streamed.csv"), Slurp(dir / "kept.csv"));
  RunMetrics streamed_metrics = ComputeMetrics(world, true_map, c.config, streamed, sums);
  streamed_metrics.wall_time_s = kept_metrics.wall_time_s;  // wall clock: timing.json's, not compared
  streamed_metrics.realtime_factor = kept_metrics.realtime_factor;
  EXPECT_EQ(MetricsToJson(streamed_metrics), MetricsToJson(kept_metrics));
  // The streamed accumulation is the batch evaluation, bit for bit.
  std::vector<slam::TrajectorySample> est;
  for (const StepRecord& s : kept.steps) est.push_back({s.time_s, s.truth, s.estimate, ToMatrix(s.estimate_cov)});
  const slam::TrajectoryMetrics batch = slam::EvaluateTrajectory(est, kAneesSkip_s);
  const slam::TrajectoryMetrics& mine = streamed_metrics.slam ? *streamed_metrics.slam : streamed_metrics.odometry;
  EXPECT_EQ(mine.ate_rmse_m, batch.ate_rmse_m);
  EXPECT_EQ(mine.rpe_translation_per_m, batch.rpe_translation_per_m);
  EXPECT_EQ(mine.mean_nees_pose, batch.mean_nees_pose);
  EXPECT_GT(batch.rpe_translation_per_m, 0.0);  // the runs travel metres: the RPE has terms
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Worlds, StreamedRunTest, ::testing::Values(0, 1, 2));

// Every entry finite, symmetric within rounding, positive semidefinite (no eigenvalue below
// −1e-12 of the largest) — and, with `definite`, positive definite: the smallest eigenvalue
// of the correlation matrix above 1e-9 (slam::IsPositiveDefinite).
void ExpectHealthy(const Eigen::Matrix3d& P, const Pose2& pose, double t, bool definite) {
  ASSERT_TRUE(std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.theta_rad))
      << "pose at t = " << t;
  ASSERT_TRUE(P.allFinite()) << "covariance at t = " << t;
  const double scale = P.cwiseAbs().maxCoeff();
  ASSERT_LE((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-12 * scale) << "at t = " << t;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(P);
  ASSERT_GE(eig.eigenvalues()(0), -1e-12 * scale) << "at t = " << t << ":\n" << P;
  if (definite) {
    ASSERT_TRUE(slam::IsPositiveDefinite(P)) << "at t = " << t << ":\n" << P;
  }
}

class LongRunHealthTest : public ::testing::TestWithParam<int> {};

// Every step of a run of several minutes, both Jacobian modes, both associations: the pose
// and its covariance finite, the covariance symmetric positive semidefinite at every step
// and positive definite from the robot's first metre on (standing at the known start, and
// driving straight off it, the pose's covariance is singular: no heading error has yet been
// turned into a lateral one); the map's covariances too, every 10 simulated seconds.
TEST_P(LongRunHealthTest, EstimateStaysFiniteWithAPositiveDefiniteCovariance) {
  const Case cases[] = {
      {"rectangle.json", Config(600.0, EstimatorKind::kFej, AssociationKind::kScenario, 11)},
      {"l_room.json", Config(400.0, EstimatorKind::kEkf, AssociationKind::kOracle, 12)},
      {"two_rooms.json", Config(400.0, EstimatorKind::kFej, AssociationKind::kOracle, 13)},
  };
  const Case& c = cases[GetParam()];
  const worlds::World world = worlds::LoadWorld(kWorldsDir + c.world);
  std::int64_t k = 0, definite_steps = 0;
  std::size_t features_max = 0;
  double travel_m = 0.0;
  std::optional<Vec2> last;
  auto check_map = [&](const slam::Estimator& e, double t) {
    const std::vector<slam::MapFeature> map = e.map();
    features_max = std::max(features_max, map.size());
    for (const slam::MapFeature& f : map) {
      const int n = f.type == slam::MapFeature::Type::kWall ? 2 : 3;
      const Eigen::MatrixXd P = f.covariance.topLeftCorner(n, n);
      ASSERT_TRUE(P.allFinite()) << "feature " << f.id << " at t = " << t;
      ASSERT_LE((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-12 * P.cwiseAbs().maxCoeff());
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(P);
      ASSERT_GT(eig.eigenvalues()(0), 0.0) << "feature " << f.id << " at t = " << t;
    }
  };
  const RunResult run = app::Run(world, c.config, [&](const StepView& view) {
    ++k;
    if (::testing::Test::HasFatalFailure()) return;
    ASSERT_NE(view.slam, nullptr);
    const Vec2 p = view.step.truth.translation();
    if (last) travel_m += Distance(p, *last);
    last = p;
    const bool definite = travel_m >= 1.0;
    definite_steps += definite;
    ExpectHealthy(view.slam->pose_covariance(), view.slam->pose(), view.step.time_s, definite);
    if (k % 1000 == 0) check_map(*view.slam, view.step.time_s);
  }, {}, {}, StepStorage::kStream);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  EXPECT_EQ(run.step_count, k);
  EXPECT_GT(k, 30000);
  EXPECT_GT(definite_steps, k * 9 / 10);  // the first metre is a few seconds of the run
  EXPECT_GE(features_max, 1u);  // a map was built, so its covariances were looked at
}

INSTANTIATE_TEST_SUITE_P(Worlds, LongRunHealthTest, ::testing::Values(0, 1, 2));

// Peak resident memory (KB) of `irslam run` for `duration_s`, from the kernel's accounting
// of the finished child.
long PeakRssKb(double duration_s, const std::filesystem::path& out) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string d = std::to_string(duration_s);
    ::execl(IRSLAM_EXE, IRSLAM_EXE, "run", (kWorldsDir + "rectangle.json").c_str(), "-q",
            "--duration", d.c_str(), "--seed", "1", "--estimator", "fej", "--association",
            "scenario", "--out", out.c_str(), "--overwrite", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  rusage usage{};
  if (::wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return -1;
  }
  return usage.ru_maxrss;
}

// Before streaming, every step was kept: peak memory grew by about 50 KB per simulated second
// (86 MB at 600 s, 236 MB at 3600 s). Now what grows is what the estimator and the metrics
// must keep (per-second coverage bins, the scan labels for the association score, the
// estimator's own decisions): a bound of 10 KB per simulated second, a fifth of before.
TEST(LongRunMemoryTest, PeakMemoryBarelyGrowsWithTheDuration) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's quarantine keeps freed memory: RSS says nothing here";
#endif
  const std::filesystem::path dir = FreshDir("long_run_rss");
  const long short_kb = PeakRssKb(60.0, dir / "short");
  const long long_kb = PeakRssKb(540.0, dir / "long");
  ASSERT_GT(short_kb, 0);
  ASSERT_GT(long_kb, 0);
  const double kb_per_s = static_cast<double>(long_kb - short_kb) / 480.0;
  EXPECT_LT(kb_per_s, 10.0) << "peak RSS " << short_kb << " KB at 60 s, " << long_kb
                            << " KB at 540 s";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace irslam::app
