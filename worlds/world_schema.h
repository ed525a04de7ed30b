// Reads a parsed world document into worlds::World strictly: every key known, every value
// of its type and inside its physically meaningful range (world_limits.h).
//
// Private to the worlds module; world_loader.h is the public entry. Errors are
// WorldError(file, pointer, detail) — the loader adds the line and column of the value.
#pragma once

#include <string>

#include "worlds/json_source.h"
#include "worlds/world.h"

namespace irslam::worlds {

// The keys, geometry rules and ranges of world_loader.h. Throws WorldError.
World ReadWorldDocument(const Json& root, const std::string& source_name);

}  // namespace irslam::worlds
