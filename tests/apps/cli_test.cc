// The irslam program as a user meets it: exit status 0 / 2 with a message naming the file
// and cause, outputs never overwritten unasked, byte-identical outputs for a seed.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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


// --- Hostile input (issue 13): every value checked where it enters, exit 2 with a message
// naming the option or file, the place and the valid range; failed writes exit 1. -------

const std::string kSource = IRSLAM_SOURCE_DIR;
const std::string kRect = kWorlds + "rectangle.json";
const std::string kPlan = kSource + "/data/r2v_lifull/07285a6938a6da95b630a01ecaa7463f_0001.txt";

struct HostileCase {
  const char* name;
  std::string args;       // after "irslam"; OUT stands for a fresh output path
  int status;
  std::string expected;   // a substring of the message
};

std::ostream& operator<<(std::ostream& out, const HostileCase& c) { return out << c.name; }

std::string WriteTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("irslam_cli_" + name + "_" + std::to_string(::getpid()));
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

std::string OneSensorWorld() {
  return WriteTemp("one_sensor.json", R"({"name": "one sensor",
    "walls": [{"points": [[-0.05, -0.05], [4.05, -0.05], [4.05, 3.05], [-0.05, 3.05]], "closed": true}],
    "start": {"x": 1, "y": 1}, "robot": {"sensors": [{"x": 0, "y": -0.17, "heading_deg": -90}]}})");
}

std::vector<HostileCase> HostileCases() {
  const std::string run = "run " + kRect + " -q --out OUT ";
  return {
      {"duration_nan", run + "--duration nan", 2,
       "--duration: expected simulated seconds in [0.1, 86400] as a decimal number, got \"nan\""},
      {"duration_1e308", run + "--duration 1e308", 2,
       "--duration: expected simulated seconds in [0.1, 86400], got 1e+308"},
      {"duration_1e12", run + "--duration 1e12", 2, "in [0.1, 86400], got 1e+12"},
      {"duration_negative", run + "--duration -5", 2, "in [0.1, 86400], got -5"},
      {"duration_hex", run + "--duration 0x10", 2, "as a decimal number, got \"0x10\""},
      {"calibrate_duration_nan", "calibrate-odometry " + kRect + " --duration nan", 2,
       "--duration: expected simulated seconds in [0.1, 86400] as a decimal number"},
      {"fps_nan", run + "--fps nan", 2, "--fps: expected video frames per second in [1, 120]"},
      {"speedup_nan", run + "--speedup nan", 2,
       "--speedup: expected simulated seconds per video second in [0.1, 1000]"},
      {"physics_rate_nan", run + "--physics-rate nan", 2,
       "--physics-rate: expected physics steps per second in [50, 2000]"},
      {"physics_rate_1e308_human", run + "--physics-rate 1e308", 2,
       "--physics-rate: expected physics steps per second in [50, 2000], got 1e+308"},
      {"wheel_tolerance_nan", run + "--wheel-tolerance nan", 2,
       "--wheel-tolerance: expected relative wheel radius sigma in [0, 0.05]"},
      {"speed_nan", run + "--speed nan", 2, "--speed: expected cruise speed in m/s in [0.02, 0.3]"},
      {"follow_distance_nan", run + "--follow-distance nan", 2,
       "--follow-distance: expected wall-following distance in metres in [0.12, 0.6]"},
      {"odometry_noise_nan", run + "--odometry-noise nan,nan", 2,
       "expected odometry noise a_u (sigma per count) in [0, 1] as a decimal number"},
      {"odometry_noise_b_nan", run + "--odometry-noise 0.03,nan", 2,
       "expected odometry noise b_u in counts in [0, 100] as a decimal number"},
      {"seed_minus_one", run + "--seed -1", 2,
       "--seed: expected a seed: a decimal integer in [0, 18446744073709551615], got \"-1\""},
      {"seed_two_to_the_64", run + "--seed 18446744073709551616", 2,
       "--seed: expected a seed: a decimal integer in [0, 18446744073709551615], got "
       "\"18446744073709551616\""},
      {"seed_hex", run + "--seed 0x10", 2, "got \"0x10\""},
      {"width_fraction", run + "--width 12.5", 2,
       "--width: expected frame width in pixels in [64, 7680] as a decimal integer, got \"12.5\""},
      {"mc_runs_negative", "mc " + kRect + " --runs -5 --out OUT", 2,
       "--runs: expected number of runs in [1, 100000], got -5"},
      {"generate_rooms_overflow", "generate --rooms 99999999999999999999 -o OUT", 2,
       "--rooms: expected number of rooms in [1, 40] as a decimal integer"},
      {"import_px_per_m_nan", "import-r2v " + kPlan + " --px-per-m nan -o OUT", 2,
       "--px-per-m: expected plan scale in pixels per metre in [1, 10000] as a decimal number"},
      {"import_thickness_1mm", "import-r2v " + kPlan + " --px-per-m 48.7 --thickness 1e-3 -o OUT", 2,
       "--thickness: expected wall thickness in metres in [0.02, 0.5], got 0.001"},
      {"physics_rate_not_a_multiple", run + "--duration 1 --physics-rate 150", 2,
       "rectangle.json: /robot/encoder_rate_hz: expected an encoder rate that divides the physics "
       "rate (150 Hz, --physics-rate) a whole number of times, e.g. 150, 75, 37.5 or 30, got 100"},
      {"vacuum_with_one_sensor", "run " + OneSensorWorld() + " -q --duration 1 --out OUT", 2,
       "/robot/sensors: the vacuum controller needs two IR sensors"},
      {"wall_follower_with_one_sensor", "run " + OneSensorWorld() + " -q --duration 1 --controller wall-follow --out OUT", 2,
       "/robot/sensors: the wall-follow controller needs two IR sensors"},
      {"png_into_proc", run + "--duration 1 --png /proc/irslam.png", 2,
       "/proc/irslam.png: cannot write into /proc"},
      {"png_into_missing_directory", run + "--duration 1 --png /nonexistent/final.png", 2,
       "/nonexistent/final.png: directory /nonexistent does not exist"},
      {"video_into_proc", run + "--duration 1 --video /proc/irslam.mp4", 2,
       "/proc/irslam.mp4: cannot write into /proc"},
      {"render_into_proc", "render " + kRect + " -o /proc/irslam.png", 2,
       "/proc/irslam.png: cannot write into /proc"},
      {"out_under_proc", "run " + kRect + " -q --duration 1 --out /proc/irslam_out", 2,
       "/proc/irslam_out: cannot create directory"},
      {"script_distance_1e300",
       run + "--duration 1 --controller script --script " +
           WriteTemp("script_far.json", R"([{"drive_m": 1e300}])"),
       2, "/0/drive_m: expected a distance in metres in [-1000, 1000], got 1e+300"},
      {"script_unknown_segment",
       run + "--duration 1 --controller script --script " +
           WriteTemp("script_fly.json", R"([{"drive_m": 1}, {"fly_m": 2}])"),
       2, "/1: expected one of {\"drive_m\": d}, {\"turn_deg\": a}, {\"wait_s\": t}, got an unknown segment \"fly_m\""},
      // A number beyond a double (nlohmann's out_of_range.406) was an "internal error".
      {"script_number_overflow",
       run + "--duration 1 --controller script --script " +
           WriteTemp("script_overflow.json", R"([{"drive_m": 1e3081}])"),
       2, ": expected a finite number (within ±1.8e308), got 1e3081"},
      {"set_number_overflow", run + "--duration 1 --set seed=1e3081", 2,
       "--set seed=1e3081: expected a non-negative integer below 2^64, got 1e3081"},
      {"generate_to_full_device", "generate --rooms 2 -o /dev/full", 1,
       "/dev/full: write failed: No space left on device"},
      {"import_to_full_device", "import-r2v " + kPlan + " --px-per-m 48.7 -o /dev/full", 1,
       "/dev/full: write failed: No space left on device"},
  };
}

class HostileCliTest : public testing::TestWithParam<HostileCase> {};

TEST_P(HostileCliTest, ExitsWithTheStatusAndMessage) {
  const HostileCase& c = GetParam();
  const fs::path out = TempDir(std::string("hostile_") + c.name);
  std::string args = c.args;
  for (std::size_t at; (at = args.find("OUT")) != std::string::npos;) args.replace(at, 3, out.string());
  const Result r = Irslam(args);
  EXPECT_EQ(r.status, c.status) << r.output;
  EXPECT_NE(r.output.find(c.expected), std::string::npos) << "expected \"" << c.expected << "\" in\n"
                                                          << r.output;
  EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
  EXPECT_LT(r.output.size(), 600u) << "a message a person reads, not a dump: " << r.output;
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Inputs, HostileCliTest, testing::ValuesIn(HostileCases()),
                         [](const testing::TestParamInfo<HostileCase>& info) {
                           return std::string(info.param.name);
                         });

TEST(CliTest, ReadsIntegersAsDecimalNeverOctal) {
  const fs::path a = TempDir("seed_010"), b = TempDir("seed_10");
  const std::string args = "run " + kRect + " --duration 2 -q ";
  ASSERT_EQ(Irslam(args + "--seed 010 --out " + a.string()).status, 0);
  ASSERT_EQ(Irslam(args + "--seed 10 --out " + b.string()).status, 0);
  EXPECT_NE(Slurp(a / "metrics.json").find("\"seed\": 10,"), std::string::npos);
  EXPECT_EQ(Slurp(a / "trajectory.csv"), Slurp(b / "trajectory.csv"));
}

TEST(CliTest, ScriptControllerDrivesAValidScript) {
  // 1 m out, a half turn, 1 m back: the robot ends where it started (within slip).
  const std::string script =
      WriteTemp("script_ok.json", R"([{"drive_m": 1.0}, {"turn_deg": 180}, {"drive_m": 1.0}, {"wait_s": 1}])");
  const fs::path out = TempDir("script_ok");
  const Result r = Irslam("run " + kRect + " -q --duration 30 --controller script --script " +
                          script + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string metrics = Slurp(out / "metrics.json");
  const std::size_t at = metrics.find("\"distance_m\": ");
  ASSERT_NE(at, std::string::npos);
  const double distance = std::stod(metrics.substr(at + 14));
  EXPECT_GT(distance, 1.9);  // both legs driven (the turn in place adds almost nothing)
  EXPECT_LT(distance, 2.3);
}

// Starts `irslam run` in the background, returning its pid; output to `log`.
// `prefix` goes before the program ("setsid ": a session and process group of its own).
pid_t StartRun(const std::string& args, const fs::path& log, const std::string& prefix = "") {
  const std::string command =
      prefix + IRSLAM_EXE + " " + args + " >" + log.string() + " 2>&1 & echo $!";
  FILE* pipe = popen(command.c_str(), "r");
  int pid = -1;
  if (pipe && std::fscanf(pipe, "%d", &pid) != 1) pid = -1;
  if (pipe) pclose(pipe);
  return pid;
}

// Waits until the run has created its temporary outputs (it is past every check and
// simulating), at most 60 s.
bool WaitForTemporaries(const fs::path& dir) {
  for (int i = 0; i < 6000; ++i) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      if (e.path().filename().string().rfind(".trajectory.csv.tmp-", 0) == 0) return true;
    }
    usleep(10000);
  }
  return false;
}

// True while `pid` runs (a zombie, which nobody may reap here, counts as ended).
bool Alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (!std::getline(stat, text)) return false;
  const std::size_t paren = text.rfind(')');
  return paren != std::string::npos && paren + 2 < text.size() && text[paren + 2] != 'Z';
}

// Waits up to 60 s for `pid` to end: 0 when it did.
int WaitStatus(pid_t pid) {
  for (int i = 0; i < 6000 && Alive(pid); ++i) usleep(10000);
  return Alive(pid) ? -1 : 0;
}

std::vector<std::string> VisibleFiles(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name[0] != '.') names.push_back(name);
  }
  return names;
}

TEST(CliTest, KilledRunLeavesNoOutputThatLooksFinished) {
  for (int sig : {SIGKILL, SIGINT}) {
    SCOPED_TRACE(sig == SIGKILL ? "SIGKILL" : "SIGINT");
    const fs::path out = TempDir(sig == SIGKILL ? "kill9" : "kill2");
    fs::create_directories(out);
    const fs::path log = out.string() + ".log";
    const pid_t pid = StartRun("run " + kRect + " -q --duration 20000 --out " + out.string(), log);
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(WaitForTemporaries(out)) << Slurp(log);
    ASSERT_EQ(kill(pid, sig), 0);
    ASSERT_EQ(WaitStatus(pid), 0);
    // Nothing has a final name: no metrics.json saying 20000 s beside a cut trajectory.
    EXPECT_TRUE(VisibleFiles(out).empty()) << VisibleFiles(out).front();
    if (sig == SIGINT) {
      EXPECT_NE(Slurp(log).find("interrupted at "), std::string::npos) << Slurp(log);
      EXPECT_NE(Slurp(log).find("nothing was written"), std::string::npos) << Slurp(log);
      for (const auto& e : fs::directory_iterator(out)) {  // its temporaries are gone too
        EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
      }
    }
    // The next run into the directory clears what the killed one left and completes.
    ASSERT_EQ(Irslam("run " + kRect + " -q --duration 2 --out " + out.string()).status, 0);
    for (const auto& e : fs::directory_iterator(out)) {
      EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
    }
    EXPECT_TRUE(fs::exists(out / "metrics.json"));
    fs::remove_all(out);
    fs::remove(log);
  }
}

TEST(CliTest, SecondRunIntoTheSameOutIsRefusedWhileTheFirstWrites) {
  const fs::path out = TempDir("lock");
  fs::create_directories(out);
  const fs::path log = out.string() + ".log";
  const pid_t pid = StartRun("run " + kRect + " -q --duration 20000 --out " + out.string(), log);
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(WaitForTemporaries(out)) << Slurp(log);
  const Result second = Irslam("run " + kRect + " -q --duration 2 --overwrite --out " + out.string());
  kill(pid, SIGKILL);
  WaitStatus(pid);
  EXPECT_EQ(second.status, 2);
  EXPECT_NE(second.output.find("another irslam run is writing into this directory"), std::string::npos)
      << second.output;
  fs::remove_all(out);
  fs::remove(log);
}

// The pid of a process that has ended (and been reaped): no file can still be open in it.
pid_t EndedPid() {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  int status = 0;
  waitpid(child, &status, 0);
  return child;
}

TEST(CliTest, RunRemovesOnlyItsOwnStaleTemporaries) {
  const fs::path out = TempDir("stale");
  fs::create_directories(out);
  const std::string dead = std::to_string(EndedPid());
  const std::string live = std::to_string(::getpid());  // this test: a writer that still runs
  const std::vector<std::string> removed = {".metrics.json.tmp-" + dead,
                                            ".trajectory.csv.tmp-" + dead,
                                            ".final.tmp-" + dead + ".png", ".final.png.tmp-" + dead};
  const std::vector<std::string> kept = {
      ".metrics.json.tmp-" + live,  // its writer runs
      ".notes.tmp-" + dead,         // not an output of a run: the user's own file
      ".trajectory.csv.tmp-12ab",   // not a pid
      ".map.json.tmp-" + dead + "~",
      "metrics.json.tmp-" + dead,   // not hidden: not a name irslam gives its temporaries
  };
  for (const auto& names : {removed, kept}) {
    for (const std::string& name : names) std::ofstream(out / name) << "x";
  }
  const Result r =
      Irslam("run " + kRect + " -q --duration 2 --png final.png --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const std::string& name : removed) EXPECT_FALSE(fs::exists(out / name)) << name;
  for (const std::string& name : kept) EXPECT_EQ(Slurp(out / name), "x") << name;
  EXPECT_TRUE(fs::exists(out / "final.png"));
  fs::remove_all(out);
}

// Waits up to 60 s until another process holds the flock of DIR/.irslam.lock.
bool WaitUntilLocked(const fs::path& dir) {
  for (int i = 0; i < 6000; ++i) {
    const int fd = ::open((dir / ".irslam.lock").c_str(), O_RDONLY | O_CLOEXEC);
    if (fd >= 0) {
      const bool held = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
      ::close(fd);  // releases it at once when we got it
      if (held) return true;
    }
    usleep(10000);
  }
  return false;
}

TEST(CliTest, SecondMcIntoTheSameOutIsRefusedWhileTheFirstWrites) {
  const fs::path out = TempDir("mc_lock");
  fs::create_directories(out);
  const fs::path log = out.string() + ".log";
  const pid_t pid = StartRun("mc " + kRect + " -q --runs 200 --duration 600 --threads 1 --out " +
                                 out.string(),
                             log);
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(WaitUntilLocked(out)) << Slurp(log);
  const Result second =
      Irslam("mc " + kRect + " -q --runs 2 --duration 2 --overwrite --out " + out.string());
  kill(pid, SIGKILL);
  WaitStatus(pid);
  EXPECT_EQ(second.status, 2) << second.output;
  EXPECT_NE(second.output.find("another irslam run is writing into this directory"),
            std::string::npos)
      << second.output;
  // The killed sweep wrote nothing under a final name.
  EXPECT_TRUE(VisibleFiles(out).empty()) << VisibleFiles(out).front();
  fs::remove_all(out);
  fs::remove(log);
}

// Ctrl-C during --video goes to the terminal's foreground process group (setsid makes the
// run the leader of its own, as a shell's job is); SIGINT can also be sent to irslam alone.
// Either way the run stops cleanly, says so, and leaves no video, no temporary and no ffmpeg
// behind (before ffmpeg had a process group of its own, the group's SIGINT stopped it
// mid-frame and the run hung in a write to its pipe, or ended in "internal error").
TEST(CliTest, InterruptedVideoRunLeavesNoVideoAndNoFfmpeg) {
  for (const bool whole_group : {true, false}) {
    SCOPED_TRACE(whole_group ? "SIGINT to the process group" : "SIGINT to irslam alone");
    const fs::path out = TempDir(whole_group ? "video_int_group" : "video_int_pid");
    fs::create_directories(out);
    const fs::path log = out.string() + ".log";
    const pid_t pid = StartRun("run " + kRect + " -q --duration 20000 --video run.mp4 --out " +
                                   out.string(),
                               log, "setsid ");
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(WaitForTemporaries(out)) << Slurp(log);
    usleep(300000);  // some frames into ffmpeg
    ASSERT_EQ(kill(whole_group ? -pid : pid, SIGINT), 0);
    ASSERT_EQ(WaitStatus(pid), 0);
    EXPECT_NE(Slurp(log).find("interrupted at "), std::string::npos) << Slurp(log);
    EXPECT_EQ(Slurp(log).find("internal error"), std::string::npos) << Slurp(log);
    EXPECT_TRUE(VisibleFiles(out).empty()) << VisibleFiles(out).front();
    for (const auto& e : fs::directory_iterator(out)) {
      EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
    }
    // No process of the run's session (its ffmpeg) outlives it.
    for (const auto& e : fs::directory_iterator("/proc")) {
      const std::string name = e.path().filename().string();
      if (name.find_first_not_of("0123456789") != std::string::npos) continue;
      const pid_t other = std::atoi(name.c_str());
      if (Alive(other)) {
        EXPECT_NE(getsid(other), pid) << "process " << other << " left";
      }
    }
    fs::remove_all(out);
    fs::remove(log);
  }
}

TEST(CliTest, FullDiskWhileWritingTheTrajectoryIsExitOneNamingTheFile) {
  // A file size limit of 64 KiB makes write() fail with EFBIG once trajectory.csv passes it,
  // as a full disk would (SIGXFSZ ignored, so the write returns the error).
  const fs::path out = TempDir("full_disk");
  const Result r = Irslam("run " + kRect + " -q --duration 60 --out " + out.string(),
                          "ulimit -f 64; trap '' XFSZ;");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("trajectory.csv: write failed: File too large"), std::string::npos)
      << r.output;
  // Nothing looks complete: no metrics.json, no cut trajectory.csv under its name.
  EXPECT_FALSE(fs::exists(out / "metrics.json"));
  EXPECT_FALSE(fs::exists(out / "trajectory.csv"));
  fs::remove_all(out);
}

}  // namespace
