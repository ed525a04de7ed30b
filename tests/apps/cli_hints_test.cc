// Did-you-mean hints for mistyped flags and subcommands (apps/cli_hints.h) and
// `irslam --version`, as the program shows them.
#include "apps/cli_hints.h"

#include <gtest/gtest.h>

#include "tests/apps/program_runner.h"

namespace irslam::app {
namespace {

using irslam::testing::Irslam;
using irslam::testing::kWorldsDir;
using irslam::testing::Shell;

TEST(CliHintsTest, EditDistanceCountsATranspositionAsOneEdit) {
  EXPECT_EQ(EditDistance("--seed", "--seed"), 0);
  EXPECT_EQ(EditDistance("--sede", "--seed"), 1);      // transposition
  EXPECT_EQ(EditDistance("--seeds", "--seed"), 1);     // insertion
  EXPECT_EQ(EditDistance("--estimater", "--estimator"), 1);
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);     // the textbook pair
  EXPECT_EQ(EditDistance("", "abc"), 3);
}

TEST(CliHintsTest, MistypedFlagGetsTheClosestFlagOfItsSubcommand) {
  const auto r = Irslam("run " + kWorldsDir + "rectangle.json --sede 3 --ovrwrite");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("irslam run: unknown option --sede; did you mean --seed?"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("unknown option --ovrwrite; did you mean --overwrite?"), std::string::npos) << r.output;
  const auto mc = Irslam("mc " + kWorldsDir + "rectangle.json --keep-run");
  EXPECT_EQ(mc.status, 2);
  EXPECT_NE(mc.output.find("irslam mc: unknown option --keep-run; did you mean --keep-runs?"), std::string::npos) << mc.output;
  const auto value = Irslam("run " + kWorldsDir + "rectangle.json --duration=3 --estimater=fej");
  EXPECT_NE(value.output.find("did you mean --estimator?"), std::string::npos) << value.output;
}

TEST(CliHintsTest, MistypedSubcommandGetsTheClosestSubcommand) {
  const auto r = Irslam("rnu " + kWorldsDir + "rectangle.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("unknown subcommand rnu; did you mean run?"), std::string::npos) << r.output;
  const auto merge = Irslam("mc-merg a b --out c");
  EXPECT_NE(merge.output.find("did you mean mc-merge?"), std::string::npos) << merge.output;
}

TEST(CliHintsTest, FarFromEveryFlagGetsNoGuess) {
  const auto r = Irslam("run " + kWorldsDir + "rectangle.json --zzzzzz");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.output.find("did you mean"), std::string::npos) << r.output;
}

TEST(VersionTest, VersionNamesTheProjectVersionAndTheCommitBuiltFrom) {
  const auto r = Irslam("--version");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.output.rfind("irslam 0.1.0 (git ", 0), 0u) << r.output;
  const auto git = Shell("git -C " + std::string(IRSLAM_SOURCE_DIR) + " describe --always --tags");
  const std::string describe = git.status == 0 ? git.output.substr(0, git.output.find('\n')) : "no git";
  EXPECT_NE(r.output.find("(git " + describe), std::string::npos) << r.output << " vs " << describe;
}

}  // namespace
}  // namespace irslam::app
