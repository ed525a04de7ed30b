#include "engine/make_controller.h"

#include <cmath>
#include <stdexcept>

#include "engine/bounce_controller.h"
#include "engine/scripted_controller.h"
#include "engine/vacuum_controller.h"
#include "engine/wall_follower.h"

namespace irslam::engine {
namespace {

void CheckPositive(double value, const char* what, const char* unit) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string("controller: ") + what + ": expected a positive " + unit);
  }
}

}  // namespace

std::unique_ptr<Controller> MakeController(const ControllerDef& def,
                                           const worlds::RobotDef& robot, std::uint64_t seed) {
  CheckPositive(def.speed_m_s, "speed_m_s", "speed in m/s");
  if (def.kind == "vacuum") {
    CheckPositive(def.vacuum.edge_distance_m, "vacuum.edge_distance_m", "distance in metres");
    return std::make_unique<VacuumController>(def, robot, seed);
  }
  if (def.kind == "wall-follow") {
    CheckPositive(def.follow_distance_m, "follow_distance_m", "distance in metres");
    return std::make_unique<WallFollower>(def, robot, seed);
  }
  if (def.kind == "bounce") return std::make_unique<BounceController>(def, robot, seed);
  if (def.kind == "script") return std::make_unique<ScriptedController>(def, robot);
  throw std::invalid_argument(
      "controller: kind: expected vacuum, wall-follow, bounce or script, got \"" + def.kind + "\"");
}

}  // namespace irslam::engine
