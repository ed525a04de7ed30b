// Frames per second of the video path on a real run (issue 14: a 10-minute run with --video
// at 30 fps and 20× speed-up in ≤ 8 s on the 2-core machine, ≥ 110 frames/s end to end).
//
//   video_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
//
// BM_RunFrames renders the last 60 frames of the 10-minute rectangle run with scenario
// association (long paths, a full map) again and again: the renderer alone, as a video
// sees it late in a run. BM_TenMinuteVideo is `irslam run worlds/rectangle.json --duration
// 600 --estimator fej --association scenario --video …` end to end: simulation, estimator,
// scenes, drawing, read-back and the ffmpeg encoder. Wall-clock time is measured; cpu_s
// counts every thread of the process and the ffmpeg child (what the run costs when the
// cores are shared with other work).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/run_loop.h"
#include "apps/scene_builder.h"
#include "render/frame_clock.h"
#include "render/renderer.h"
#include "worlds/world_loader.h"

namespace irslam::app {
namespace {

const std::string kRectangle = std::string(IRSLAM_SOURCE_DIR) + "/worlds/rectangle.json";

// CPU seconds of this process (all threads) and of its waited-for children.
double CpuSeconds() {
  double s = 0.0;
  for (int who : {RUSAGE_SELF, RUSAGE_CHILDREN}) {
    rusage u{};
    getrusage(who, &u);
    s += u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  }
  return s;
}

// The scenes of the video frames at or after `from_s` of the 10-minute rectangle run.
const std::vector<render::Scene>& LateFrames() {
  static const std::vector<render::Scene> scenes = [] {
    const worlds::World world = worlds::LoadWorld(kRectangle);
    RunConfig config;
    config.duration_s = 600.0;
    config.estimator = EstimatorKind::kFej;
    config.association = AssociationKind::kScenario;
    const SceneBuilder builder(world, true, true);
    render::FrameClock clock(30.0, 20.0);
    std::vector<render::Scene> out;
    Run(world, config, [&](const StepView& view) {
      if (!clock.Due(view.sim.time_s())) return;
      if (clock.next_frame() >= 841) out.push_back(builder.Build(view, 20.0));
      while (clock.Due(view.sim.time_s())) clock.Advance();
    });
    return out;
  }();
  return scenes;
}

void BM_RunFrames(benchmark::State& state) {
  const std::vector<render::Scene>& frames = LateFrames();
  render::Renderer renderer;
  renderer.Draw(frames[0]);  // first frame: shaders, background
  const render::RenderStats before = renderer.stats();
  const double cpu0 = CpuSeconds();
  std::size_t k = 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(renderer.Draw(frames[k++ % frames.size()]).rgb.data());
  }
  const render::RenderStats after = renderer.stats();
  const double n = static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations());  // items/s = frames/s
  state.counters["cpu_ms_per_frame"] = 1e3 * (CpuSeconds() - cpu0) / n;
  state.counters["tiles_resolved_pct"] =
      100.0 * static_cast<double>(after.tiles_resolved - before.tiles_resolved) / n / after.tiles_per_frame;
  state.counters["backgrounds_drawn_pct"] =
      100.0 * static_cast<double>(after.backgrounds_drawn - before.backgrounds_drawn) / n;
  state.counters["pixels_resolved_pct"] = 100.0 *
      static_cast<double>(after.pixels_resolved - before.pixels_resolved) / n / (1280.0 * 720.0);
}

void BM_TenMinuteVideo(benchmark::State& state) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "irslam_video_bench";
  RunOptions o;
  o.world_path = kRectangle;
  o.config.duration_s = 600.0;
  o.config.estimator = EstimatorKind::kFej;
  o.config.association = AssociationKind::kScenario;
  o.out_dir = (dir / "out").string();
  o.video_path = (dir / "run.mp4").string();
  o.overwrite = true;
  o.quiet = true;
  double cpu_s = 0.0;
  for (auto _ : state) {
    const double cpu0 = CpuSeconds();
    RunCommand(o);
    cpu_s += CpuSeconds() - cpu0;
  }
  const double frames = 600.0 * o.fps / o.speedup + 1.0;
  state.counters["frames_per_s"] =
      benchmark::Counter(frames * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["cpu_s"] = cpu_s / static_cast<double>(state.iterations());
  std::filesystem::remove_all(dir);
}

BENCHMARK(BM_RunFrames)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TenMinuteVideo)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace irslam::app

BENCHMARK_MAIN();
