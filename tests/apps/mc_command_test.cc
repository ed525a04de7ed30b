// `irslam mc` and `irslam mc-merge` as a researcher uses them: per-run rows, ANEES(k) that a
// person recomputes from the kept runs' trajectory.csv, plots, shards merged by GNU parallel
// into the single-machine bytes, and clear refusals.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <map>
#include <set>

#include "tests/apps/program_runner.h"

namespace irslam::app {
namespace {

namespace fs = std::filesystem;
using irslam::testing::FreshDir;
using irslam::testing::Irslam;
using irslam::testing::kWorldsDir;
using irslam::testing::Lines;
using irslam::testing::Shell;
using irslam::testing::Slurp;
using irslam::testing::Split;

struct Table {
  std::map<std::string, std::size_t> column;
  std::vector<std::vector<std::string>> rows;
  const std::string& at(std::size_t r, const std::string& c) const { return rows[r][column.at(c)]; }
};

Table ReadCsv(const fs::path& path) {
  Table t;
  const std::vector<std::string> lines = Lines(Slurp(path));
  if (lines.empty()) return t;
  const std::vector<std::string> header = Split(lines[0], ',');
  for (std::size_t i = 0; i < header.size(); ++i) t.column[header[i]] = i;
  for (std::size_t i = 1; i < lines.size(); ++i) t.rows.push_back(Split(lines[i], ','));
  return t;
}

bool IsPng(const fs::path& p) {
  const std::string s = Slurp(p);
  return s.size() > 1000 && s.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

// NEES of one trajectory.csv row, computed here from the printed numbers (independent of the
// program's code: explicit inverse, definiteness from the eigenvalues), and a bound on how far
// the printing can have moved it: poses carry 6 decimals (each error component is off by at
// most 1e-6), covariances 7 significant digits (each entry by 5e-7 of itself). First order,
//   |Δε| ≤ 2 Σ|w_i| δe_i + Σ|w_i||w_j| δP_ij,  w = P⁻¹e,
// plus the second-order terms δeᵀ|P⁻¹|δe and ε·η²/(1−η), η = ‖P⁻¹‖_F‖δP‖_F.
struct NeesFromCsv {
  bool valid{false};
  double nees{0.0}, bound{0.0};
};

NeesFromCsv RowNees(const Table& t, std::size_t r) {
  auto v = [&](const char* c) { return std::strtod(t.at(r, c).c_str(), nullptr); };
  Eigen::Vector3d e(v("true_x") - v("est_x"), v("true_y") - v("est_y"),
                    std::remainder(v("true_theta") - v("est_theta"), 2 * M_PI));
  Eigen::Matrix3d P;
  P << v("est_cov_xx"), v("est_cov_xy"), v("est_cov_xtheta"), v("est_cov_xy"), v("est_cov_yy"),
      v("est_cov_ytheta"), v("est_cov_xtheta"), v("est_cov_ytheta"), v("est_cov_thetatheta");
  NeesFromCsv out;
  if (Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(P).eigenvalues().minCoeff() <= 0.0) return out;
  const Eigen::Matrix3d Pi = P.inverse();
  const Eigen::Vector3d w = Pi * e;
  out.valid = true;
  out.nees = e.dot(w);
  const Eigen::Matrix3d dP = 5e-7 * P.cwiseAbs();
  const double de = 1e-6;
  const double eta = Pi.norm() * dP.norm();
  out.bound = 2 * w.cwiseAbs().sum() * de + w.cwiseAbs().dot(dP * w.cwiseAbs()) +
              Pi.cwiseAbs().sum() * de * de +
              (eta < 0.5 ? out.nees * eta * eta / (1 - eta) : std::numeric_limits<double>::infinity());
  return out;
}

TEST(McCommandTest, FiftyRunsWriteRowsNeesAndPlotsAndTheNeesIsTheKeptRunsOwn) {
  const fs::path out = FreshDir("mc50");
  const auto r = Irslam("mc " + kWorldsDir + "l_room.json --runs 50 --duration 20 --seed 300 -q "
                        "--keep-runs --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;

  // runs.csv: one row per run and estimator, with the metrics of that run's metrics.json.
  const Table runs = ReadCsv(out / "runs.csv");
  ASSERT_EQ(runs.rows.size(), 100u);
  std::set<std::pair<std::string, std::string>> keys;
  for (std::size_t i = 0; i < runs.rows.size(); ++i) keys.insert({runs.at(i, "estimator"), runs.at(i, "seed")});
  EXPECT_EQ(keys.size(), 100u);
  for (const char* column : {"distance_m", "odometry.ate_rmse_m", "slam.ate_rmse_m", "slam.anees_pose",
                             "slam.map.walls_found", "slam.beams.used"}) {
    EXPECT_TRUE(runs.column.count(column)) << column;
  }
  EXPECT_FALSE(runs.column.count("wall_time_s"));
  EXPECT_FALSE(runs.column.count("realtime_factor"));
  for (std::size_t i : {0u, 57u}) {
    const std::string metrics = Slurp(out / "runs" / runs.at(i, "estimator") /
                                      ("seed_" + runs.at(i, "seed")) / "metrics.json");
    const std::string ate = runs.at(i, "slam.ate_rmse_m");
    EXPECT_NE(metrics.find("\"ate_rmse_m\": " + ate), std::string::npos) << ate << "\n" << metrics;
  }

  // nees.csv against ANEES(k) recomputed from the 50 kept trajectory.csv files.
  const Table nees = ReadCsv(out / "nees.csv");
  for (const std::string estimator : {"fej", "ekf"}) {
    SCOPED_TRACE(estimator);
    std::vector<double> sum, bound;
    std::vector<int> valid;
    for (int seed = 300; seed < 350; ++seed) {
      const Table traj = ReadCsv(out / "runs" / estimator / ("seed_" + std::to_string(seed)) / "trajectory.csv");
      sum.resize(traj.rows.size(), 0.0);
      bound.resize(traj.rows.size(), 0.0);
      valid.resize(traj.rows.size(), 0);
      for (std::size_t k = 0; k < traj.rows.size(); ++k) {
        const NeesFromCsv n = RowNees(traj, k);
        if (!n.valid) continue;
        sum[k] += n.nees;
        bound[k] += n.bound;
        ++valid[k];
      }
    }
    std::size_t compared = 0;
    for (std::size_t i = 0; i < nees.rows.size(); ++i) {
      if (nees.at(i, "estimator") != estimator) continue;
      const std::size_t k = std::stoul(nees.at(i, "step"));
      ASSERT_LT(k, sum.size());
      const double written = std::strtod(nees.at(i, "anees_pose").c_str(), nullptr);
      if (valid[k] < 50) {
        EXPECT_TRUE(std::isnan(written)) << "step " << k << ": defined in only " << valid[k] << " runs";
        continue;
      }
      if (!std::isfinite(bound[k])) {
        // The covariance's 7 printed digits do not determine its inverse here (η ≥ 0.5: right
        // after the start, P is nearly singular); only the first steps may be like that.
        EXPECT_LT(k, 10u) << "step " << k;
        continue;
      }
      // nees.csv prints 9 significant digits: 5e-9 of the value on top.
      EXPECT_NEAR(written, sum[k] / 50, bound[k] / 50 + 5e-9 * written) << "step " << k;
      ++compared;
    }
    EXPECT_GE(compared, sum.size() - 10) << "all but the first steps (singular covariance) are compared";
    const double lower = std::strtod(nees.at(0, "pose_band_lower").c_str(), nullptr);
    const double upper = std::strtod(nees.at(0, "pose_band_upper").c_str(), nullptr);
    EXPECT_NEAR(lower, 2.36, 0.005);  // SPEC §6: χ²_150/50, 95 % two-sided
    EXPECT_NEAR(upper, 3.72, 0.005);
  }

  // A kept run's config.json reproduces that run, byte for byte.
  const fs::path again = FreshDir("mc50_again");
  ASSERT_EQ(Irslam("run --config " + (out / "runs" / "ekf" / "seed_317" / "config.json").string() +
                   " -q --out " + again.string()).status, 0);
  EXPECT_TRUE(Slurp(again / "trajectory.csv") == Slurp(out / "runs" / "ekf" / "seed_317" / "trajectory.csv"));
  EXPECT_TRUE(Slurp(again / "map.json") == Slurp(out / "runs" / "ekf" / "seed_317" / "map.json"));
  fs::remove_all(again);

  const std::string summary = Slurp(out / "summary.json");
  EXPECT_NE(summary.find("\"anees_pose_mean\""), std::string::npos);
  EXPECT_NE(summary.find("\"slam.ate_rmse_m\""), std::string::npos);
  for (const char* png : {"anees.png", "errors_fej.png", "errors_ekf.png", "ate_boxplot.png"}) {
    EXPECT_TRUE(IsPng(out / png)) << png;
  }
  fs::remove_all(out);
}

// The files a whole sweep writes that must not differ: everything but timing.json.
std::vector<fs::path> ResultFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().filename() != "timing.json") {
      files.push_back(fs::relative(entry.path(), dir));
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(McShardTest, TwentyRunsInFourShardsUnderGnuParallelMergeToTheUnshardedBytes) {
  ASSERT_EQ(Shell("parallel --version").status, 0)
      << "GNU parallel is not installed (scripts/setup.sh installs Debian's 'parallel')";
  const fs::path root = FreshDir("shards");
  const std::string args = "mc " + kWorldsDir + "rectangle.json --runs 20 --duration 15 --seed 40 "
                           "--estimators fej,none -q --threads 1";
  ASSERT_EQ(Irslam(args + " --out " + (root / "whole").string()).status, 0);
  // The README's one-liner: one process per shard, as many at once as there are cores.
  const auto p = Shell("seq 0 3 | parallel --halt now,fail=1 " + std::string(IRSLAM_EXE) + " " + args +
                       " --shard {}/4 --out " + (root / "shard_{}").string());
  ASSERT_EQ(p.status, 0) << p.output;
  const auto m = Irslam("mc-merge " + (root / "shard_0").string() + " " + (root / "shard_2").string() +
                        " " + (root / "shard_1").string() + " " + (root / "shard_3").string() +
                        " -q --out " + (root / "merged").string());
  ASSERT_EQ(m.status, 0) << m.output;

  const std::vector<fs::path> whole = ResultFiles(root / "whole"), merged = ResultFiles(root / "merged");
  EXPECT_EQ(whole, merged);
  EXPECT_GE(whole.size(), 12u);  // summary, runs, nees, errors, 4 plots, shard/ files
  for (const fs::path& f : whole) {
    EXPECT_TRUE(Slurp(root / "whole" / f) == Slurp(root / "merged" / f)) << f << " differs";
  }
  // The shards really split the work: each holds 5 of the 20 seeds.
  EXPECT_EQ(Lines(Slurp(root / "shard_2" / "runs.csv")).size(), 1u + 2 * 5);
  fs::remove_all(root);
}

TEST(McShardTest, MergeRefusesMissingRepeatedAndForeignShards) {
  const fs::path root = FreshDir("shard_refusals");
  const std::string args = "mc " + kWorldsDir + "rectangle.json --runs 6 --duration 2 --estimators none -q";
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(Irslam(args + " --shard " + std::to_string(i) + "/3 --out " + (root / std::to_string(i)).string()).status, 0);
  }
  const std::string other = "mc " + kWorldsDir + "rectangle.json --runs 6 --duration 3 --estimators none -q";
  ASSERT_EQ(Irslam(other + " --shard 2/3 --out " + (root / "other").string()).status, 0);
  const std::string d0 = (root / "0").string(), d1 = (root / "1").string(), d2 = (root / "2").string();

  const auto missing = Irslam("mc-merge " + d0 + " " + d2 + " --out " + (root / "m1").string());
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.output.find("missing shard 1/3 (seeds 3-4)"), std::string::npos) << missing.output;

  const auto twice = Irslam("mc-merge " + d0 + " " + d1 + " " + d1 + " " + d2 + " --out " + (root / "m2").string());
  EXPECT_EQ(twice.status, 2);
  EXPECT_NE(twice.output.find("shard 1/3 given twice"), std::string::npos) << twice.output;

  const auto foreign = Irslam("mc-merge " + d0 + " " + d1 + " " + (root / "other").string() + " --out " + (root / "m3").string());
  EXPECT_EQ(foreign.status, 2);
  EXPECT_NE(foreign.output.find("/config/duration_s: 2.0 vs 3.0"), std::string::npos) << foreign.output;

  // A hand-edited shard.json with a number beyond a double's range.
  {
    const fs::path json = root / "2" / "shard" / "shard.json";
    std::string text = Slurp(json);
    const std::size_t at = text.find("\"runs\": 6");
    ASSERT_NE(at, std::string::npos) << text;
    text.replace(at, 10, "\"runs\": 6e999");
    std::ofstream(json, std::ios::binary) << text;
    const auto overflow = Irslam("mc-merge " + d0 + " " + d1 + " " + d2 + " --out " + (root / "m5").string());
    EXPECT_EQ(overflow.status, 2) << overflow.output;
    EXPECT_NE(overflow.output.find("shard.json: expected a finite number (within ±1.8e308), got 6e999"),
              std::string::npos) << overflow.output;
  }

  const auto not_mc = Irslam("mc-merge " + kWorldsDir + " --out " + (root / "m4").string());
  EXPECT_EQ(not_mc.status, 2);
  EXPECT_NE(not_mc.output.find("no shard/shard.json"), std::string::npos) << not_mc.output;
  fs::remove_all(root);
}

TEST(McCommandTest, EstimatorOptionsAreHonouredOrRefused) {
  const fs::path root = FreshDir("mc_estimators");
  const std::string base = "mc " + kWorldsDir + "rectangle.json --duration 2 -q --no-plots ";

  // --estimator none is honoured: dead reckoning only (it used to run fej and ekf).
  ASSERT_EQ(Irslam(base + "--runs 2 --estimator none --out " + (root / "none").string()).status, 0);
  const Table none = ReadCsv(root / "none" / "runs.csv");
  ASSERT_EQ(none.rows.size(), 2u);
  EXPECT_EQ(none.at(0, "estimator"), "none");
  EXPECT_EQ(none.at(1, "estimator"), "none");

  const auto both = Irslam(base + "--estimator fej --estimators ekf --out " + (root / "b").string());
  EXPECT_EQ(both.status, 2);
  EXPECT_NE(both.output.find("not both"), std::string::npos) << both.output;
  const auto twice = Irslam(base + "--estimators fej,fej --out " + (root / "t").string());
  EXPECT_EQ(twice.status, 2);
  EXPECT_NE(twice.output.find("fej is listed twice"), std::string::npos) << twice.output;
  const auto scenario = Irslam(base + "--estimators none --association scenario --out " + (root / "s").string());
  EXPECT_EQ(scenario.status, 2);
  EXPECT_NE(scenario.output.find("--association scenario needs an estimator"), std::string::npos) << scenario.output;
  const auto unknown = Irslam(base + "--estimators fej,kalman --out " + (root / "u").string());
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.output.find("kalman"), std::string::npos) << unknown.output;
  for (const char* shard : {"4/4", "1/0", "a/4", "0/3"}) {
    const auto s = Irslam(base + "--runs 2 --shard " + shard + " --out " + (root / "sh").string());
    EXPECT_EQ(s.status, 2) << shard;
    EXPECT_NE(s.output.find(std::string("--shard ") + shard), std::string::npos) << s.output;
  }
  fs::remove_all(root);
}

}  // namespace
}  // namespace irslam::app
