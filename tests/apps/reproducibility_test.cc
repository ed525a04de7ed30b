// Reproducible runs: the same configuration gives the same bytes in every output but
// timing.json (wall-clock figures live there and only there).
#include <gtest/gtest.h>

#include <algorithm>

#include "tests/apps/program_runner.h"

namespace irslam::app {
namespace {

namespace fs = std::filesystem;
using irslam::testing::FreshDir;
using irslam::testing::Irslam;
using irslam::testing::kWorldsDir;
using irslam::testing::Slurp;

std::vector<std::string> Files(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(ReproducibilityTest, SameSeedGivesIdenticalBytesInEveryOutputButTiming) {
  const fs::path a = FreshDir("repro_a"), b = FreshDir("repro_b");
  const std::string args = "run " + kWorldsDir + "l_room.json --duration 20 --estimator fej "
                           "--association scenario -q --seed 3 --out ";
  ASSERT_EQ(Irslam(args + a.string()).status, 0);
  ASSERT_EQ(Irslam(args + b.string()).status, 0);
  ASSERT_EQ(Files(a), Files(b));
  for (const std::string& f : Files(a)) {
    if (f == "timing.json") continue;
    EXPECT_TRUE(Slurp(a / f) == Slurp(b / f)) << f << " differs between two runs of seed 3";
  }
  const std::string metrics = Slurp(a / "metrics.json");
  EXPECT_EQ(metrics.find("wall_time_s"), std::string::npos);
  EXPECT_EQ(metrics.find("realtime_factor"), std::string::npos);
  const std::string timing = Slurp(a / "timing.json");
  EXPECT_NE(timing.find("\"wall_time_s\""), std::string::npos) << timing;
  EXPECT_NE(timing.find("\"realtime_factor\""), std::string::npos) << timing;
  fs::remove_all(a);
  fs::remove_all(b);
}

}  // namespace
}  // namespace irslam::app
