// Fuzzes the world loader and validator (worlds/world_loader.h): any bytes either load as a
// world or are refused with a WorldError; and a world that loads is fit for everything
// downstream — its true map, the lint, its JSON round trip and a few steps of Box2D physics
// with ray-cast sensors — without an exception, an assertion or a sanitizer report.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "engine/simulation.h"
#include "worlds/authoring/world_lint.h"
#include "worlds/true_map.h"
#include "worlds/world_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace irslam;
  const std::string text(reinterpret_cast<const char*>(data), size);
  worlds::World world;
  try {
    world = worlds::ParseWorld(text, "fuzz.json");
  } catch (const worlds::WorldError&) {
    return 0;  // refused with a message: the loader did its job
  }
  // From here on nothing may throw: the loader said the world is valid.
  const worlds::TrueMap map = worlds::ComputeTrueMap(world);
  worlds::LintWorld(world, map);
  const std::string json = worlds::WorldToJson(world);
  if (worlds::WorldToJson(worlds::ParseWorld(json, "fuzz-round-trip.json")) != json) {
    std::abort();  // the writer and the reader disagree
  }
  engine::SimulationDef def;
  def.physics_rate_hz = 2.0 * world.robot.encoder_rate_hz;  // a whole ratio by construction
  engine::Simulation sim(world, def);
  const engine::WheelCommand command{world.robot.max_speed_m_s, 0.5 * world.robot.max_speed_m_s};
  for (int k = 0; k < 40; ++k) sim.Step(command);
  return 0;
}
