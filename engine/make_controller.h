// Builds the controller a ControllerDef names.
#pragma once

#include <cstdint>
#include <memory>

#include "engine/controller.h"
#include "worlds/world.h"

namespace irslam::engine {

// The controller kinds MakeController knows, in the order the program lists them.
inline constexpr const char* kControllerKinds[] = {"vacuum", "wall-follow", "bounce", "script"};

// Throws std::invalid_argument for an unknown kind, a non-positive speed or distance, or a
// sensor layout the controller cannot drive with (wall following needs a side and a
// front-right beam). `seed` seeds the controller's own "controller" stream.
std::unique_ptr<Controller> MakeController(const ControllerDef& def,
                                           const worlds::RobotDef& robot, std::uint64_t seed);

}  // namespace irslam::engine
