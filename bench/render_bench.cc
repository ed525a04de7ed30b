// Frames per second of the renderer at 1280×720 for a full-overlay scene (issue 4: target
// ≥ 100 rendered frames/s on the 2-core machine), render only and render + PNG encode.
//
//   render_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// Each iteration draws the next of 60 frames of the demo scene (robot, beams, paths and
// estimates move; the world stays), as a video would. "NoReuse" redraws the world in every
// frame (the first frame of a run, or a moving camera). process_cpu_ms_per_frame counts
// the CPU time of all threads. llvmpipe uses LP_NUM_THREADS
// rasteriser threads (default: one per core); wall-clock time is measured.
#include <benchmark/benchmark.h>

#include <ctime>
#include <vector>

#include "render/demo_scene.h"
#include "render/draw_list.h"
#include "render/layout.h"
#include "render/png.h"
#include "render/renderer.h"
#include "render/scene_painter.h"

namespace irslam::render {
namespace {

// CPU time of the whole process (all llvmpipe threads), ms: what a frame costs when the
// cores are shared with other work.
double ProcessCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

const std::vector<Scene>& Frames() {
  static const std::vector<Scene> frames = [] {
    std::vector<Scene> f;
    for (int k = 0; k < 60; ++k) f.push_back(MakeDemoScene(0.2 + 0.8 * k / 59.0));
    return f;
  }();
  return frames;
}

void RenderFrames(benchmark::State& state, bool reuse_background, bool encode_png) {
  RendererOptions options;
  options.reuse_background = reuse_background;
  Renderer renderer(options);
  Image image;
  std::size_t k = 0, png_bytes = 0;
  renderer.Render(Frames()[0], &image);  // first frame: shader compilation, background
  const double cpu0 = ProcessCpuMs();
  for (auto _ : state) {
    renderer.Render(Frames()[k++ % Frames().size()], &image);
    if (encode_png) png_bytes += EncodePng(image).size();
    benchmark::DoNotOptimize(image.rgb.data());
  }
  state.SetItemsProcessed(state.iterations());  // items/s = frames/s
  state.counters["process_cpu_ms_per_frame"] = (ProcessCpuMs() - cpu0) / state.iterations();
  if (encode_png) state.counters["png_kB"] = png_bytes / 1000.0 / state.iterations();
}

void BM_Render1280x720FullOverlay(benchmark::State& state) { RenderFrames(state, true, false); }
void BM_Render1280x720FullOverlayNoReuse(benchmark::State& state) { RenderFrames(state, false, false); }
void BM_RenderAndPng1280x720FullOverlay(benchmark::State& state) { RenderFrames(state, true, true); }

// The CPU side alone: turning a Scene into vertices.
void BM_PaintScene(benchmark::State& state) {
  const Layout layout = ComputeLayout(Frames()[0], 1280, 720);
  DrawList background, foreground;
  std::size_t k = 0;
  for (auto _ : state) {
    PaintScene(Frames()[k++ % Frames().size()], layout, &background, &foreground);
    benchmark::DoNotOptimize(foreground.vertices().data());
  }
  state.counters["vertices"] = static_cast<double>(background.vertices().size() + foreground.vertices().size());
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK(BM_Render1280x720FullOverlay)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Render1280x720FullOverlayNoReuse)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderAndPng1280x720FullOverlay)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PaintScene)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace irslam::render

BENCHMARK_MAIN();
