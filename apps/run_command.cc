// `irslam run`: one headless run with metrics, trajectory, map and pictures.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/commands.h"
#include "apps/output_guard.h"
#include "apps/progress_bar.h"
#include "apps/run_metrics.h"
#include "apps/run_outputs.h"
#include "apps/scene_builder.h"
#include "apps/tum_trajectory.h"
#include "render/frame_clock.h"
#include "render/png.h"
#include "render/render_error.h"
#include "render/renderer.h"
#include "render/video_writer.h"
#include "core/angle.h"
#include "worlds/true_map.h"
#include "worlds/world_loader.h"

namespace irslam::app {
namespace {

// Reads a script: a JSON list of segments, each one of {"drive_m": d}, {"turn_deg": a},
// {"wait_s": t}.
std::vector<engine::ScriptSegment> LoadScript(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw UsageError(path + ": cannot open script file");
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw UsageError(path + ": not valid JSON: " + e.what());
  }
  if (!j.is_array() || j.empty()) {
    throw UsageError(path + ": expected a non-empty list of segments like {\"drive_m\": 1.0}");
  }
  std::vector<engine::ScriptSegment> script;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const nlohmann::json& s = j[i];
    const std::string where = path + ": /" + std::to_string(i);
    if (!s.is_object() || s.size() != 1) {
      throw UsageError(where + ": expected one of {\"drive_m\": d}, {\"turn_deg\": a}, {\"wait_s\": t}");
    }
    const auto& [key, value] = *s.items().begin();
    if (!value.is_number() || !std::isfinite(value.get<double>())) {
      throw UsageError(where + "/" + key + ": expected a finite number");
    }
    const double v = value.get<double>();
    engine::ScriptSegment seg;
    if (key == "drive_m") {
      seg.kind = engine::ScriptSegment::Kind::kDrive;
      seg.distance_m = v;
    } else if (key == "turn_deg") {
      seg.kind = engine::ScriptSegment::Kind::kTurn;
      seg.angle_rad = DegToRad(v);
    } else if (key == "wait_s") {
      if (v < 0) throw UsageError(where + "/wait_s: expected a non-negative duration");
      seg.kind = engine::ScriptSegment::Kind::kWait;
      seg.duration_s = v;
    } else {
      throw UsageError(where + ": unknown segment \"" + key + "\"; expected drive_m, turn_deg or wait_s");
    }
    script.push_back(seg);
  }
  return script;
}

}  // namespace

RunConfig MakeRunConfig(const RunOptions& o) {
  RunConfig config;
  config.seed = o.seed;
  config.duration_s = o.duration_s;
  config.physics_rate_hz = o.physics_rate_hz;
  config.controller.kind = o.controller;
  config.controller.follow_distance_m = o.follow_distance_m;
  config.controller.speed_m_s = o.speed_m_s;
  if (o.controller == "script") {
    if (o.script_path.empty()) throw UsageError("--controller script needs --script FILE");
    config.controller.script = LoadScript(o.script_path);
  } else if (!o.script_path.empty()) {
    throw UsageError("--script is only used with --controller script");
  }
  try {
    config.estimator = ParseEstimatorKind(o.estimator);
    config.association = ParseAssociationKind(o.association);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--") + e.what());
  }
  config.wheel_radius_tolerance_rel = o.wheel_tolerance;
  config.model_spot = o.model_spot;
  config.estimate_wheels = o.estimate_wheels;
  if (o.odometry_noise.size() == 2) config.odometry_noise = {o.odometry_noise[0], o.odometry_noise[1]};
  return config;
}

int RunCommand(const RunOptions& o) {
  const worlds::World world = worlds::LoadWorld(o.world_path);
  const worlds::TrueMap true_map = worlds::ComputeTrueMap(world);
  const RunConfig config = MakeRunConfig(o);

  // Every output is checked before the run starts, so a bad path or a missing ffmpeg costs
  // nothing.
  std::vector<std::string> outputs = kRunOutputs;
  outputs.insert(outputs.end(), kTumOutputs.begin(), kTumOutputs.end());
  PrepareOutputDir(o.out_dir, outputs, o.overwrite);
  if (!o.png_path.empty()) CheckWritableFile(o.png_path, o.overwrite);
  if (!o.frames_dir.empty()) PrepareOutputDir(o.frames_dir, {"frame_000000.png"}, o.overwrite);
  std::unique_ptr<render::VideoWriter> video;
  if (!o.video_path.empty()) {
    CheckWritableFile(o.video_path, o.overwrite);
    try {
      const render::VideoFormat format = render::VideoWriter::FormatForPath(o.video_path);
      render::VideoWriter::CheckFfmpeg("ffmpeg", format);
    } catch (const render::RenderError& e) {
      throw UsageError(std::string("--video ") + o.video_path + ": " + e.what());
    }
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
  if (!o.video_path.empty()) {
    render::VideoOptions vo;
    vo.path = o.video_path;
    vo.width_px = o.width;
    vo.height_px = o.height;
    vo.fps = o.fps;
    video = std::make_unique<render::VideoWriter>(vo);
  }

  StepObserver observer;
  render::FrameClock clock(o.fps, o.speedup);
  render::Image image;
  std::int64_t frame_index = 0;
  if (!o.frames_dir.empty() || video) {
    observer = [&](const StepView& view) {
      if (!clock.Due(view.sim.time_s())) return;
      renderer->Render(scenes->Build(view, o.speedup), &image);
      if (!o.frames_dir.empty()) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%06lld.png", static_cast<long long>(frame_index));
        render::WritePng(image, (std::filesystem::path(o.frames_dir) / name).string());
      }
      if (video) video->AddFrame(image);
      ++frame_index;
      while (clock.Due(view.sim.time_s())) clock.Advance();
    };
  }

  ProgressBar bar(world.name, !o.quiet && ProgressBar::StderrIsTerminal());
  const RunResult result = Run(world, config, observer, [&bar](double f) { bar.Update(f); });
  bar.Finish();
  if (video) video->Close();
  if (!o.png_path.empty()) {
    render::WritePng(renderer->Render(scenes->BuildFinal(result)), o.png_path);
  }

  const RunMetrics metrics = ComputeMetrics(world, true_map, config, result);
  const std::filesystem::path dir(o.out_dir);
  WriteMetrics(dir / "metrics.json", metrics);
  WriteTiming(dir / "timing.json", metrics);
  WriteTrajectoryCsv(dir / "trajectory.csv", result, world.robot.sensors.size());
  WriteMapJson(dir / "map.json", result, config);
  WriteTumTrajectories(dir, result);
  if (!o.quiet) std::printf("%s\n", SummaryLine(metrics).c_str());
  return 0;
}

}  // namespace irslam::app
