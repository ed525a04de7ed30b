// `irslam run`: one headless run with metrics, trajectory, map and pictures.
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <deque>
#include <exception>
#include <fstream>
#include <functional>
#include <mutex>
#include <thread>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/commands.h"
#include "apps/output_guard.h"
#include "apps/progress_bar.h"
#include "apps/run_metrics.h"
#include "apps/script_json.h"
#include "core/bounded_read.h"
#include "apps/run_outputs.h"
#include "apps/scene_builder.h"
#include "apps/tum_trajectory.h"
#include "apps/file_hash.h"
#include "apps/run_config_io.h"
#include "apps/value_checks.h"
#include "render/frame_clock.h"
#include "render/png.h"
#include "render/png_writer_pool.h"
#include "render/render_error.h"
#include "render/renderer.h"
#include "render/video_writer.h"
#include "core/angle.h"
#include "worlds/true_map.h"
#include "worlds/world_loader.h"

namespace irslam::app {
namespace {

// A script file of at most 4 MiB (kMaxScriptSegments segments of 40 bytes).
constexpr std::size_t kMaxScriptBytes = 4u << 20;

// Reads a script file: the JSON list of segments config.json's controller.script holds.
std::vector<engine::ScriptSegment> LoadScript(const std::string& path) {
  const BoundedRead file = ReadFileAtMost(path, kMaxScriptBytes);
  switch (file.status) {
    case BoundedRead::Status::kDirectory: throw UsageError(path + ": expected a script file, got a directory");
    case BoundedRead::Status::kCannotOpen: throw UsageError(path + ": cannot open script file");
    case BoundedRead::Status::kReadError: throw UsageError(path + ": cannot read script file");
    case BoundedRead::Status::kTooLarge: throw UsageError(path + ": expected a script of at most 4 MiB");
    case BoundedRead::Status::kOk: break;
  }
  nlohmann::ordered_json j;
  try {
    j = nlohmann::ordered_json::parse(file.text);
  } catch (const nlohmann::json::parse_error& e) {
    throw UsageError(path + ": not valid JSON: " + e.what());
  } catch (const nlohmann::json::out_of_range& e) {
    throw UsageError(path + ": " + NumberOverflowMessage(e));
  }
  try {
    std::vector<engine::ScriptSegment> script = ScriptFromJson(j);
    if (script.empty()) {
      throw ScriptValueError{"", "a non-empty list of segments like {\"drive_m\": 1.0}", "[]"};
    }
    return script;
  } catch (const ScriptValueError& e) {
    throw UsageError(path + ": " + (e.at.empty() ? "" : e.at + ": ") + "expected " + e.expected + ", got " + e.got);
  }
}

// Index of the sensor whose heading is nearest ψ (as the wall follower picks them).
int NearestSensor(const worlds::RobotDef& robot, double psi_rad) {
  int best = 0;
  for (int i = 1; i < static_cast<int>(robot.sensors.size()); ++i) {
    if (std::abs(WrapAngle(robot.sensors[i].robot_from_sensor.theta_rad - psi_rad)) <
        std::abs(WrapAngle(robot.sensors[best].robot_from_sensor.theta_rad - psi_rad))) {
      best = i;
    }
  }
  return best;
}

}  // namespace

ResolvedRun ResolveRun(const RunOptions& o) {
  ResolvedRun run;
  run.config = o.config;
  run.world_path = o.world_path;
  if (!o.config_path.empty()) {
    const RunConfigFile file = ReadRunConfigFile(o.config_path);
    run.config = file.config;
    for (const RunOptions::Binding& b : o.bindings) {
      if (b.option->count() > 0) b.copy(run.config, o.config);  // a flag given wins
    }
    if (run.world_path.empty()) run.world_path = file.world.path;
    run.expected_world_sha256 = file.world.sha256;
  }
  if (run.world_path.empty()) throw UsageError("run: give a WORLD file (or --config FILE)");
  if (o.odometry_noise.size() >= 2) {
    slam::OdometryNoise noise;
    noise.a_u = o.odometry_noise[0];
    noise.b_u = o.odometry_noise[1];
    if (o.odometry_noise.size() == 3) noise.c_u = o.odometry_noise[2];
    run.config.odometry_noise = noise;
  }
  if (!o.script_path.empty()) run.config.controller.script = LoadScript(o.script_path);
  for (const std::string& setting : o.settings) ApplySetting(run.config, setting);
  if (run.config.controller.kind == "script" && run.config.controller.script.empty()) {
    throw UsageError("--controller script needs --script FILE");
  }
  if (run.config.controller.kind != "script" && !o.script_path.empty()) {
    throw UsageError("--script is only used with --controller script");
  }
  return run;
}

worlds::World LoadResolvedWorld(const ResolvedRun& run) {
  worlds::World world = worlds::LoadWorld(run.world_path);
  if (!run.expected_world_sha256.empty()) {
    const std::string sha = Sha256OfFile(run.world_path);
    if (sha != run.expected_world_sha256) {
      throw UsageError(run.world_path + ": SHA-256 " + sha + " differs from the world the configuration " +
                       "was run in (" + run.expected_world_sha256 + "): not the same world");
    }
  }
  return world;
}

void CheckRunnable(const worlds::World& world, const RunConfig& config) {
  const std::string file = world.source_path.empty() ? world.name : world.source_path;
  const double encoder_hz = world.robot.encoder_rate_hz;
  const double ratio = config.physics_rate_hz / encoder_hz;
  if (ratio < 1.0 - 1e-9 || std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
    std::string examples;
    for (int k : {1, 2, 4, 5}) {
      examples += (examples.empty() ? "" : k == 5 ? " or " : ", ") +
                  HumanNumber(config.physics_rate_hz / k);
    }
    throw UsageError(file + ": /robot/encoder_rate_hz: expected an encoder rate that divides the "
                     "physics rate (" + HumanNumber(config.physics_rate_hz) +
                     " Hz, --physics-rate) a whole number of times, e.g. " + examples + ", got " +
                     HumanNumber(encoder_hz));
  }
  if (config.controller.kind == "wall-follow" || config.controller.kind == "vacuum") {
    const worlds::RobotDef& robot = world.robot;
    const std::size_t n = robot.sensors.empty() ? 2 : robot.sensors.size();
    if (n < 2 || NearestSensor(robot, DegToRad(-90.0)) == NearestSensor(robot, DegToRad(-45.0))) {
      throw UsageError(file + ": /robot/sensors: the " + config.controller.kind +
                       " controller needs two IR sensors, "
                       "one looking right (-90°) and one front-right (-45°), got " +
                       std::to_string(n) + (n < 2 ? "" : " whose nearest to both is the same") +
                       "; use --controller bounce or script");
    }
  }
}

namespace {

// Set by SIGINT; the run stops at its next progress report (every 10 simulated seconds).
volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void OnInterrupt(int) { g_interrupted = 1; }

// Thrown out of the run when SIGINT arrived; carries the simulated time reached.
struct Interrupted {
  double time_s;
};

// Installs OnInterrupt for SIGINT while alive, restoring the previous handler after.
class InterruptGuard {
 public:
  InterruptGuard() {
    g_interrupted = 0;
    struct sigaction action {};
    action.sa_handler = OnInterrupt;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &previous_);
  }
  ~InterruptGuard() { sigaction(SIGINT, &previous_, nullptr); }

 private:
  struct sigaction previous_ {};
};

// Draws the run's frames on a thread of its own, so that the simulation, the estimator and
// the scenes of the next frames go on while a frame is drawn, read back and handed to its
// writers (issue 14). Scenes are drawn in the order they were pushed; `sink` gets each
// drawn frame with its index, on the drawing thread. An exception there (a writer's
// RenderError: ffmpeg stopped) is rethrown by the next Push or by Finish.
class FrameThread {
 public:
  using Sink = std::function<void(const render::Image& frame, std::int64_t index)>;
  FrameThread(render::Renderer* renderer, Sink sink, std::size_t capacity = 3)
      : renderer_(renderer), sink_(std::move(sink)), capacity_(capacity),
        thread_([this] { Loop(); }) {}
  // Without Finish (the run failed or was interrupted): the queued scenes are dropped.
  ~FrameThread() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closing_ = true;
      queue_.clear();
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  FrameThread(const FrameThread&) = delete;
  FrameThread& operator=(const FrameThread&) = delete;

  // Queues a scene; waits while `capacity` scenes wait to be drawn.
  void Push(render::Scene scene) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [this] { return queue_.size() < capacity_ || error_; });
    if (error_) std::rethrow_exception(error_);
    queue_.push_back(std::move(scene));
    lock.unlock();
    cv_.notify_all();
  }
  // Draws the queued scenes and stops the thread.
  void Finish() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closing_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void Loop() {
    for (std::int64_t index = 0;; ++index) {
      render::Scene scene;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [this] { return !queue_.empty() || closing_; });
        if (queue_.empty()) return;
        scene = std::move(queue_.front());
        queue_.pop_front();
      }
      cv_.notify_all();
      try {
        sink_(renderer_->Draw(scene), index);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        error_ = std::current_exception();
        queue_.clear();
        cv_.notify_all();
        return;
      }
    }
  }

  render::Renderer* renderer_;
  Sink sink_;
  std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<render::Scene> queue_;
  bool closing_{false};
  std::exception_ptr error_;
  std::thread thread_;  // last: started once everything above is set up
};

// --png final.png lands in --out; a path with a directory part is used as given.
std::string InOutDir(const std::string& path, const std::string& out_dir) {
  if (path.empty() || std::filesystem::path(path).has_parent_path()) return path;
  return (std::filesystem::path(out_dir) / path).string();
}

}  // namespace

int RunCommand(const RunOptions& options) {
  const ResolvedRun run = ResolveRun(options);
  if (run.config.association == AssociationKind::kScenario && run.config.estimator == EstimatorKind::kNone) {
    throw UsageError("run: --association scenario needs --estimator ekf, fej or oc (dead reckoning associates nothing)");
  }
  RunOptions o = options;
  o.png_path = InOutDir(options.png_path, options.out_dir);
  o.video_path = InOutDir(options.video_path, options.out_dir);
  const worlds::World world = LoadResolvedWorld(run);
  const worlds::TrueMap true_map = worlds::ComputeTrueMap(world);
  const RunConfig& config = run.config;
  CheckRunnable(world, config);

  // Every output is checked before the run starts, so a bad path or a missing ffmpeg costs
  // nothing. The directory is locked first (two runs into one --out would interleave), then
  // its outputs are checked, then each output's temporary file is created: a place that
  // cannot be written is refused now (exit 2), and until the run is complete no output has
  // its final name.
  // SIGINT is caught from here on (a Ctrl-C while the outputs and the renderer are set up
  // stops the run at its first step), so that it always ends as an interrupted run.
  const InterruptGuard interrupt_guard;
  const std::filesystem::path dir(o.out_dir);
  PrepareOutputDir(dir, {}, /*overwrite=*/true);  // exists, is a directory, can be written
  const DirectoryLock lock(dir);
  std::vector<std::string> outputs = kRunOutputs;
  outputs.insert(outputs.end(), kTumOutputs.begin(), kTumOutputs.end());
  outputs.push_back("config.json");
  PrepareOutputDir(dir, outputs, o.overwrite);
  // Temporaries that runs killed before left for these outputs (we hold the lock), and for
  // the pictures where they go.
  std::vector<std::string> stale = outputs;
  for (const std::string& picture : {o.png_path, o.video_path}) {
    if (picture.empty()) continue;
    const std::filesystem::path p(picture);
    const std::filesystem::path where = p.parent_path().empty() ? "." : p.parent_path();
    std::error_code ec;
    if (std::filesystem::equivalent(where, dir, ec)) {
      stale.push_back(p.filename().string());
    } else if (std::filesystem::is_directory(where, ec)) {
      RemoveStaleTemporaries(where, {p.filename().string()});
    }
  }
  RemoveStaleTemporaries(dir, stale);
  OutputFile metrics_file(dir / "metrics.json");
  OutputFile trajectory_file(dir / "trajectory.csv");
  OutputFile map_file(dir / "map.json");
  OutputFile config_file(dir / "config.json");
  // The steps are streamed, not kept: each is written to trajectory.csv and the TUM files
  // (under their temporary names) and summed into the metrics as the run goes, so memory
  // does not grow with the duration.
  TrajectoryCsvWriter trajectory_rows(trajectory_file, world.robot.sensors.size());
  TumWriter tum_rows(dir);
  StepMetrics step_metrics(world);
  std::unique_ptr<OutputFile> png_file;
  if (!o.png_path.empty()) {
    CheckWritableFile(o.png_path, o.overwrite);
    png_file = std::make_unique<OutputFile>(o.png_path);
  }
  if (!o.frames_dir.empty()) PrepareOutputDir(o.frames_dir, {"frame_000000.png"}, o.overwrite);
  std::unique_ptr<render::VideoWriter> video;
  std::filesystem::path video_temporary;
  if (!o.video_path.empty()) {
    CheckWritableFile(o.video_path, o.overwrite);
    try {
      const render::VideoFormat format = render::VideoWriter::FormatForPath(o.video_path);
      render::VideoWriter::CheckFfmpeg("ffmpeg", format);
    } catch (const render::RenderError& e) {
      throw UsageError(std::string("--video ") + o.video_path + ": " + e.what());
    }
    // ffmpeg picks the container from the extension: ".run.tmp-PID.mp4" beside run.mp4.
    const std::filesystem::path target(o.video_path);
    video_temporary = TemporaryPath(target, ::getpid(), /*keep_extension=*/true);
  }
  const bool pictures = !o.png_path.empty() || !o.frames_dir.empty() || !o.video_path.empty();
  std::unique_ptr<render::Renderer> renderer;
  std::unique_ptr<SceneBuilder> scenes;
  if (pictures) {
    render::RendererOptions ro;
    ro.width_px = o.width;
    ro.height_px = o.height;
    renderer = std::make_unique<render::Renderer>(ro);
    scenes = std::make_unique<SceneBuilder>(  // LoadWorld fills in the sensors
        world, config.estimator != EstimatorKind::kNone,
        config.association == AssociationKind::kScenario);
  }
  // Removes the video's temporary unless it was renamed (a failed or interrupted run), once
  // ffmpeg has ended (it writes its trailer when its input closes).
  struct RemoveOnExit {
    std::filesystem::path path;
    std::unique_ptr<render::VideoWriter>* writer;
    ~RemoveOnExit() {
      writer->reset();
      if (!path.empty()) ::unlink(path.c_str());
    }
  } video_cleanup{{}, &video};
  if (!o.video_path.empty()) {
    render::VideoOptions vo;
    vo.path = video_temporary.string();
    vo.width_px = o.width;
    vo.height_px = o.height;
    vo.fps = o.fps;
    video_cleanup.path = video_temporary;
    video = std::make_unique<render::VideoWriter>(vo);
  }

  // Frames are drawn on a thread of their own (FrameThread); the video writer converts and
  // pipes them to ffmpeg and the PNG pool encodes them on threads of their own, so the
  // simulation, drawing, encoding and ffmpeg overlap on the machine's cores.
  std::unique_ptr<render::PngWriterPool> pngs;
  if (!o.frames_dir.empty()) pngs = std::make_unique<render::PngWriterPool>();
  std::unique_ptr<FrameThread> frames;  // destroyed (stopped) before the writers it feeds
  if (pngs || video) {
    frames = std::make_unique<FrameThread>(
        renderer.get(), [&](const render::Image& image, std::int64_t index) {
          if (pngs) {
            char name[32];
            std::snprintf(name, sizeof name, "frame_%06lld.png", static_cast<long long>(index));
            pngs->Write(image, (std::filesystem::path(o.frames_dir) / name).string());
          }
          if (video) video->AddFrame(image);
        });
  }
  StepObserver observer;
  render::FrameClock clock(o.fps, o.speedup);
  {
    observer = [&](const StepView& view) {
      trajectory_rows.Add(view.step);
      tum_rows.Add(view.step);
      step_metrics.Add(view.step);
      if (scenes) scenes->Add(view.step);
      if (!frames || !clock.Due(view.sim.time_s())) return;
      // A SIGINT sent to ffmpeg as well (it has a process group of its own, but a user can
      // signal it) stops its reading: the frame that finds the pipe closed belongs to the
      // interrupted run, not to a fault.
      if (g_interrupted) throw Interrupted{view.sim.time_s()};
      try {
        frames->Push(scenes->Build(view, o.speedup));
      } catch (const render::RenderError&) {
        if (g_interrupted) throw Interrupted{view.sim.time_s()};
        throw;
      }
      while (clock.Due(view.sim.time_s())) clock.Advance();
    };
  }

  ProgressBar bar(world.name, !o.quiet && ProgressBar::StderrIsTerminal());
  RunResult result;
  {
    try {
      result = Run(world, config, observer, [&](double f) {
        bar.Update(f);
        if (g_interrupted) throw Interrupted{f * config.duration_s};
      }, {}, StepStorage::kStream);
      if (frames) {
        try {
          frames->Finish();  // the frames still queued
        } catch (const render::RenderError&) {
          if (g_interrupted) throw Interrupted{config.duration_s};
          throw;
        }
      }
    } catch (const Interrupted& stop) {
      bar.Finish();
      std::fprintf(stderr,
                   "irslam: interrupted at %.1f of %.1f simulated seconds; nothing was written: "
                   "%s keeps what it held before (its temporary files are removed)\n",
                   stop.time_s, config.duration_s, dir.string().c_str());
      return 130;  // 128 + SIGINT, as a shell reports it
    }
  }
  bar.Finish();
  if (video) video->Close();
  if (pngs) pngs->Finish();
  if (png_file) {
    const std::vector<unsigned char> png =
        render::EncodePng(renderer->Render(scenes->BuildFinal(result)));
    png_file->Write({reinterpret_cast<const char*>(png.data()), png.size()});
  }

  const RunMetrics metrics = ComputeMetrics(world, true_map, config, result, step_metrics);
  WriteMetrics(metrics_file, metrics);
  trajectory_rows.Finish();
  WriteMapJson(map_file, result, config);
  config_file.Write(RunConfigText(config, run.world_path, world));
  // Names are given when everything is written, metrics.json last: a directory whose
  // metrics.json is new holds a complete run. An older metrics.json goes first, so that a
  // kill between two renames never pairs old metrics with new files.
  if (o.overwrite) ::unlink((dir / "metrics.json").c_str());
  trajectory_file.Commit();
  map_file.Commit();
  config_file.Commit();
  WriteTiming(dir / "timing.json", metrics);
  tum_rows.Commit();
  if (png_file) png_file->Commit();
  if (video) {
    if (std::rename(video_temporary.c_str(), o.video_path.c_str()) != 0) {
      throw OutputError(o.video_path + ": cannot rename " + video_temporary.string() +
                        " to it: " + std::strerror(errno));
    }
    video_cleanup.path.clear();
  }
  metrics_file.Commit();
  if (!o.quiet) std::printf("%s\n", SummaryLine(metrics).c_str());
  return 0;
}

}  // namespace irslam::app
