// The world subcommands: validate, render (preview), import-r2v, generate.
#include <cstdio>
#include <fstream>
#include <iostream>

#include "apps/commands.h"
#include "apps/output_guard.h"
#include "render/png.h"
#include "render/renderer.h"
#include "render/world_preview.h"
#include "worlds/authoring/r2v_import.h"
#include "worlds/true_map.h"
#include "worlds/authoring/world_generator.h"
#include "worlds/authoring/world_lint.h"
#include "worlds/world_loader.h"

namespace irslam::app {
namespace {

// Checked and renamed when complete (OutputFile): a failed write is exit 1, the file named.
void WriteText(const std::string& path, const std::string& text) { WriteOutputFile(path, text); }

}  // namespace

int ValidateCommand(const ValidateOptions& options) {
  int failures = 0;
  for (const std::string& path : options.paths) {
    try {
      const worlds::World world = worlds::LoadWorld(path);
      const worlds::TrueMap map = worlds::ComputeTrueMap(world);
      const std::vector<worlds::LintWarning> warnings = worlds::LintWorld(world, map);
      for (const worlds::LintWarning& w : warnings) {
        std::fprintf(stderr, "%s: warning: %s\n", path.c_str(), w.message.c_str());
      }
      if (options.warnings_as_errors && !warnings.empty()) {
        std::fprintf(stderr, "%s: %zu geometry warning(s) (--strict)\n", path.c_str(), warnings.size());
        ++failures;
        continue;
      }
      std::printf("%s: ok (%s: %zu walls, %zu corners in the true map, %zu warning(s))\n",
                  path.c_str(), world.name.c_str(), map.walls.size(), map.corners.size(),
                  warnings.size());
    } catch (const worlds::WorldError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      ++failures;
    }
  }
  return failures == 0 ? 0 : 2;
}

int RenderCommand(const RenderOptions& options) {
  CheckWritableFile(options.out_path, options.overwrite);
  const worlds::World world = worlds::LoadWorld(options.world_path);
  render::RendererOptions ro;
  ro.width_px = options.width;
  ro.height_px = options.height;
  render::Renderer renderer(ro);
  const std::vector<unsigned char> png =
      render::EncodePng(renderer.Render(render::MakeWorldPreview(world)));
  WriteOutputFile(options.out_path, {reinterpret_cast<const char*>(png.data()), png.size()});
  return 0;
}

int ImportR2vCommand(const ImportOptions& options) {
  if (!options.out_path.empty()) CheckWritableFile(options.out_path, options.overwrite);
  worlds::R2vImportOptions import;
  import.px_per_m = options.px_per_m;
  import.snap_px = options.snap_px;
  import.wall_thickness_m = options.thickness_m;
  import.keep_fixtures = options.keep_fixtures;
  worlds::R2vImportReport report;
  const worlds::World world = worlds::ImportR2v(options.plan_path, import, &report);
  const std::string json = worlds::WorldToJson(world);
  if (options.out_path.empty()) {
    std::cout << json << std::flush;
    if (!std::cout) throw OutputError("standard output: write failed");
  } else {
    WriteText(options.out_path, json);
  }
  std::fprintf(stderr,
               "%s: %d wall lines -> %d walls (%d pieces), %d doors cut, %d exterior openings "
               "kept closed, %d rooms, %d balconies, start in %s (clearance %.2f m)\n",
               options.plan_path.c_str(), report.wall_lines, report.walls_merged,
               report.walls_written, report.doors_cut, report.doors_exterior, report.rooms,
               report.balconies, report.start_room.empty() ? "an unlabelled room" : report.start_room.c_str(),
               report.start_clearance_m);
  return 0;
}

int GenerateCommand(const GenerateOptions& options) {
  CheckWritableFile(options.out_path, options.overwrite);
  const worlds::World world = worlds::GenerateApartment(options.rooms, options.seed);
  WriteText(options.out_path, worlds::WorldToJson(world));
  const worlds::TrueMap map = worlds::ComputeTrueMap(world);
  std::fprintf(stderr, "%s: %d rooms, %zu true walls, %zu corners\n", options.out_path.c_str(),
               options.rooms, map.walls.size(), map.corners.size());
  return 0;
}

}  // namespace irslam::app
