// Reproducible runs: the same configuration gives the same bytes in every output but
// timing.json (wall-clock figures live there and only there).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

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

// Options that differ from the defaults everywhere they can.
const std::string kManyOptions =
    "--duration 30 --seed 9 --estimator fej --association scenario --speed 0.15 --physics-rate 400 "
    "--wheel-tolerance 0.002 --odometry-noise 0.03,0.007 --model-spot "
    "--set estimator.scenario.max_branches=4 --set estimator.wall_init.min_spread_m=0.1 -q";

TEST(ReproducibilityTest, RunConfigReproducesTrajectoryAndMapByteForByte) {
  const fs::path a = FreshDir("config_a"), b = FreshDir("config_b");
  ASSERT_EQ(Irslam("run " + kWorldsDir + "l_room.json " + kManyOptions + " --out " + a.string()).status, 0);
  const auto r = Irslam("run --config " + (a / "config.json").string() + " -q --out " + b.string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"trajectory.csv", "map.json", "metrics.json", "config.json", "trajectory_est.tum"}) {
    EXPECT_TRUE(Slurp(a / f) == Slurp(b / f)) << f << " not reproduced";
  }
  const std::string config = Slurp(a / "config.json");
  for (const char* text : {"\"seed\": 9", "\"physics_rate_hz\": 400.0", "\"speed_m_s\": 0.15",
                           "\"max_branches\": 4", "\"min_spread_m\": 0.1", "\"source\": \"given\"",
                           "\"sha256\": \"", "\"version\": \"irslam "}) {
    EXPECT_NE(config.find(text), std::string::npos) << text << "\n" << config;
  }
  fs::remove_all(a);
  fs::remove_all(b);
}

// Each option that changes a result changes config.json, and that config.json reproduces it.
TEST(ReproducibilityTest, EveryOptionThatChangesAResultIsInConfigJson) {
  const std::vector<std::string> base = {"--duration 8", "--estimator fej", "--association scenario"};
  // The base's flags, but the one `option` gives instead (a flag may be given once).
  auto args = [&](const std::string& option, const fs::path& out) {
    std::string a = "run " + kWorldsDir + "l_room.json -q --out " + out.string() + " " + option;
    for (const std::string& b : base) {
      if (option.empty() || b.substr(0, b.find(' ')) != option.substr(0, option.find(' '))) a += " " + b;
    }
    return a;
  };
  const fs::path ref = FreshDir("option_ref");
  ASSERT_EQ(Irslam(args("", ref)).status, 0);
  const std::vector<std::string> options = {
      "--seed 2", "--duration 5", "--physics-rate 400", "--controller bounce", "--controller wall-follow",
      "--speed 0.1", "--estimator ekf", "--association oracle", "--wheel-tolerance 0.01",
      "--no-estimate-wheels", "--no-model-spot", "--no-model-quantisation", "--estimator oc",
      "--odometry-noise 0.05,0.01",
      "--set estimator.scenario.gate_one_beam_chi2=2", "--set estimator.wall_init.min_samples=6"};
  for (const std::string& option : options) {
    SCOPED_TRACE(option);
    const fs::path d = FreshDir("option"), again = FreshDir("option_again");
    ASSERT_EQ(Irslam(args(option, d)).status, 0);
    const bool changed = Slurp(d / "trajectory.csv") != Slurp(ref / "trajectory.csv") ||
                         Slurp(d / "map.json") != Slurp(ref / "map.json");
    EXPECT_TRUE(changed) << "the option changes nothing here: pick a value that does";
    EXPECT_NE(Slurp(d / "config.json"), Slurp(ref / "config.json"));
    ASSERT_EQ(Irslam("run --config " + (d / "config.json").string() + " -q --out " + again.string()).status, 0);
    EXPECT_TRUE(Slurp(d / "trajectory.csv") == Slurp(again / "trajectory.csv"));
    EXPECT_TRUE(Slurp(d / "map.json") == Slurp(again / "map.json"));
    fs::remove_all(d);
    fs::remove_all(again);
  }
  fs::remove_all(ref);
}

TEST(ReproducibilityTest, FlagsGivenOverrideTheConfigFile) {
  const fs::path a = FreshDir("override_a"), b = FreshDir("override_b");
  ASSERT_EQ(Irslam("run " + kWorldsDir + "rectangle.json --duration 4 --seed 5 -q --out " + a.string()).status, 0);
  ASSERT_EQ(Irslam("run --config " + (a / "config.json").string() + " --seed 6 -q --out " + b.string()).status, 0);
  EXPECT_NE(Slurp(b / "config.json").find("\"seed\": 6"), std::string::npos);
  EXPECT_NE(Slurp(b / "config.json").find("\"duration_s\": 4.0"), std::string::npos);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(ReproducibilityTest, BadConfigurationsExitTwoNamingFileKeyAndValidValues) {
  const fs::path d = FreshDir("bad_config");
  ASSERT_EQ(Irslam("run " + kWorldsDir + "rectangle.json --duration 2 -q --out " + d.string()).status, 0);
  std::string text = Slurp(d / "config.json");
  const std::string bad = (d / "bad.json").string();
  {
    std::string edited = text;
    edited.replace(edited.find("\"kind\": \"none\""), 14, "\"kind\": \"kalman\"");
    std::ofstream(bad) << edited;
  }
  const auto r = Irslam("run --config " + bad + " -q --out " + (d / "o").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(bad + ": /estimator/kind: expected one of none, ekf, fej, oc, got \"kalman\""),
            std::string::npos) << r.output;
  const auto s = Irslam("run " + kWorldsDir + "rectangle.json --set estimator.scenario.gate=3 -q --out " +
                        (d / "o").string());
  EXPECT_EQ(s.status, 2);
  EXPECT_NE(s.output.find("unknown key estimator.scenario.gate"), std::string::npos) << s.output;
  // Another world than the one the configuration ran in.
  const auto w = Irslam("run " + kWorldsDir + "l_room.json --config " + (d / "config.json").string() +
                        " -q --out " + (d / "o").string());
  EXPECT_EQ(w.status, 2);
  EXPECT_NE(w.output.find("not the same world"), std::string::npos) << w.output;
  fs::remove_all(d);
}

TEST(ReproducibilityTest, ScenarioAssociationWithoutAnEstimatorIsRefused) {
  const auto r = Irslam("run " + kWorldsDir + "rectangle.json --association scenario --duration 2 -q --out " +
                        FreshDir("scenario_none").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--association scenario needs --estimator ekf, fej or oc"), std::string::npos) << r.output;
}

TEST(ReproducibilityTest, BarePngFileNameLandsInTheOutputDirectory) {
  const fs::path d = FreshDir("png_in_out");
  ASSERT_EQ(Irslam("run " + kWorldsDir + "rectangle.json --duration 2 -q --png final.png --out " + d.string()).status, 0);
  EXPECT_TRUE(fs::exists(d / "final.png"));
  fs::remove_all(d);
}

}  // namespace
}  // namespace irslam::app
