// The irslam program as a user meets it: exit status 0 / 2 with a message naming the file
// and cause, outputs never overwritten unasked, byte-identical outputs for a seed.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Result {
  int status{-1};
  std::string output;  // stdout and stderr
};

Result Irslam(const std::string& args, const std::string& env = "") {
  const std::string command = env + " " + IRSLAM_EXE + " " + args + " 2>&1";
  Result r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("irslam_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

const std::string kWorlds = std::string(IRSLAM_SOURCE_DIR) + "/worlds/";

TEST(CliTest, MissingWorldFileExitsTwoNamingTheFile) {
  const Result r = Irslam("run /nonexistent/room.json --duration 1 --out " + TempDir("missing").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("/nonexistent/room.json"), std::string::npos) << r.output;
}

TEST(CliTest, BadFlagValueExitsTwo) {
  const Result r = Irslam("run " + kWorlds + "rectangle.json --duration -5");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--duration"), std::string::npos) << r.output;
  const Result e = Irslam("run " + kWorlds + "rectangle.json --estimator kalman");
  EXPECT_EQ(e.status, 2);
  EXPECT_NE(e.output.find("kalman"), std::string::npos) << e.output;
}

TEST(CliTest, InvalidWorldExitsTwoWithPathAndCause) {
  const std::string bad = std::string(IRSLAM_SOURCE_DIR) + "/tests/worlds/invalid/friction_above_two.json";
  const Result r = Irslam("run " + bad + " --duration 1 --out " + TempDir("invalid").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("friction_above_two.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("friction"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("terminate"), std::string::npos) << r.output;
}

TEST(CliTest, ValidateReturnsZeroForGoodAndTwoForBadFiles) {
  EXPECT_EQ(Irslam("validate " + kWorlds + "rectangle.json " + kWorlds + "l_room.json").status, 0);
  const std::string bad = std::string(IRSLAM_SOURCE_DIR) + "/tests/worlds/invalid/missing_name.json";
  const Result r = Irslam("validate " + kWorlds + "rectangle.json " + bad);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("missing_name.json"), std::string::npos) << r.output;
}

TEST(CliTest, HelpExitsZeroForEverySubcommand) {
  for (const char* sub : {"run", "validate", "render", "mc", "import-r2v", "generate", "calibrate-odometry"}) {
    const Result r = Irslam(std::string(sub) + " --help");
    EXPECT_EQ(r.status, 0) << sub;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << sub << ": " << r.output;
  }
}

TEST(CliTest, RefusesToOverwriteOutputsUnlessAsked) {
  const fs::path out = TempDir("overwrite");
  ASSERT_EQ(Irslam("run " + kWorlds + "rectangle.json --duration 2 -q --out " + out.string()).status, 0);
  const std::string before = Slurp(out / "metrics.json");
  const Result again = Irslam("run " + kWorlds + "rectangle.json --duration 3 -q --out " + out.string());
  EXPECT_EQ(again.status, 2);
  EXPECT_NE(again.output.find("--overwrite"), std::string::npos) << again.output;
  EXPECT_EQ(Slurp(out / "metrics.json"), before);
  EXPECT_EQ(Irslam("run " + kWorlds + "rectangle.json --duration 3 -q --overwrite --out " + out.string()).status, 0);
  EXPECT_NE(Slurp(out / "metrics.json"), before);
  fs::remove_all(out);
}

TEST(CliTest, SameSeedGivesByteIdenticalOutputsAndAnotherSeedDiffers) {
  const fs::path a = TempDir("seed_a"), b = TempDir("seed_b"), c = TempDir("seed_c");
  const std::string args = "run " + kWorlds + "l_room.json --duration 30 --estimator fej -q ";
  ASSERT_EQ(Irslam(args + "--seed 5 --out " + a.string()).status, 0);
  ASSERT_EQ(Irslam(args + "--seed 5 --out " + b.string()).status, 0);
  ASSERT_EQ(Irslam(args + "--seed 6 --out " + c.string()).status, 0);
  EXPECT_EQ(Slurp(a / "trajectory.csv"), Slurp(b / "trajectory.csv"));
  EXPECT_EQ(Slurp(a / "map.json"), Slurp(b / "map.json"));
  EXPECT_NE(Slurp(a / "trajectory.csv"), Slurp(c / "trajectory.csv"));
  for (const fs::path& d : {a, b, c}) fs::remove_all(d);
}

TEST(CliTest, MissingFfmpegIsReportedBeforeTheRun) {
  const fs::path out = TempDir("ffmpeg");
  const Result r = Irslam("run " + kWorlds + "rectangle.json --duration 600 -q --video " +
                              (out / "run.mp4").string() + " --out " + out.string(),
                          "PATH=/nonexistent");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("ffmpeg"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "metrics.json"));
  fs::remove_all(out);
}

TEST(CliTest, UnsupportedVideoExtensionExitsTwo) {
  const fs::path out = TempDir("ext");
  const Result r = Irslam("run " + kWorlds + "rectangle.json --duration 1 -q --video " +
                          (out / "run.avi").string() + " --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("run.avi"), std::string::npos) << r.output;
  fs::remove_all(out);
}

}  // namespace
