// `irslam mc` on several threads (apps/monte_carlo.cc, issue 14): the runs are shared among the
// workers in any order, and every result file must still be the bytes one thread writes.
//
// The runs are independent (each seed's own streams, core/random.h) and the per-step sums are
// exact (apps/mc_sums.h), so the threads may finish in any order; this test catches a worker
// that shares state with another (a stream, a cache, an output row) or a sink that depends on
// the order runs finish in. Three threads on two cores force interleaving; --keep-runs adds every
// run's own outputs to the comparison.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/apps/program_runner.h"

namespace irslam::app {
namespace {

namespace fs = std::filesystem;
using irslam::testing::FreshDir;
using irslam::testing::Irslam;
using irslam::testing::kWorldsDir;
using irslam::testing::Lines;
using irslam::testing::Slurp;

// Every file under `dir` except the wall-clock ones (timing.json), relative to it.
std::vector<fs::path> ResultFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().filename() != "timing.json" &&
        entry.path().filename() != ".irslam.lock") {
      files.push_back(fs::relative(entry.path(), dir));
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

void ExpectSameResults(const fs::path& a, const fs::path& b) {
  const std::vector<fs::path> fa = ResultFiles(a), fb = ResultFiles(b);
  ASSERT_EQ(fa, fb);
  for (const fs::path& f : fa) EXPECT_TRUE(Slurp(a / f) == Slurp(b / f)) << f << " differs";
}

TEST(McThreadsTest, TwoAndThreeThreadsWriteTheBytesOfOneThread) {
  const fs::path root = FreshDir("mc_threads");
  const std::string args = "mc " + kWorldsDir + "l_room.json --runs 7 --duration 20 --seed 300 "
                           "--estimators fej,ekf --association scenario --keep-runs --no-plots -q";
  for (const char* threads : {"1", "2", "3"}) {
    const auto r = Irslam(args + " --threads " + threads + " --out " + (root / threads).string());
    ASSERT_EQ(r.status, 0) << r.output;
  }
  // The sweep really ran: 7 seeds × 2 estimators, each with its own kept run.
  EXPECT_EQ(Lines(Slurp(root / "1" / "runs.csv")).size(), 1u + 2 * 7);
  EXPECT_TRUE(fs::exists(root / "1" / "runs" / "ekf" / "seed_306" / "trajectory.csv"));
  ExpectSameResults(root / "1", root / "2");
  ExpectSameResults(root / "1", root / "3");
  fs::remove_all(root);
}

}  // namespace
}  // namespace irslam::app
