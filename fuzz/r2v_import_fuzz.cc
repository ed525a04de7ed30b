// Fuzzes the R2V floor-plan importer (worlds/authoring/r2v_import.h): any plan text either
// imports or is refused with a WorldError, and every world it imports passes the loader's
// validation (what `irslam validate` checks) — the importer never writes a world that
// `validate` would reject. The first byte picks the options: one of the README's scales
// (20–200 px/m) and whether fixtures are kept.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "worlds/authoring/r2v_import.h"
#include "worlds/world_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace irslam;
  if (size < 1) return 0;
  static constexpr double kScales[] = {20.0, 30.0, 40.0, 50.0, 60.0, 80.0, 100.0, 200.0};
  worlds::R2vImportOptions options;
  options.px_per_m = kScales[data[0] & 7];
  options.keep_fixtures = (data[0] & 8) != 0;
  options.name = "fuzz";
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  worlds::World world;
  try {
    world = worlds::ImportR2vPlan(worlds::ParseR2vPlan(text, "fuzz.txt"), options);
  } catch (const worlds::WorldError&) {
    return 0;  // refused with a message
  }
  // What import-r2v writes must load and validate, unchanged.
  const std::string json = worlds::WorldToJson(world);
  if (worlds::WorldToJson(worlds::ParseWorld(json, "fuzz.json")) != json) std::abort();
  return 0;
}
