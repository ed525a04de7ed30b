// Strict JSON loading and validation of world files (SPEC §7) into worlds::World.
#pragma once

#include <string>

#include "worlds/world.h"
#include "worlds/world_error.h"

namespace irslam::worlds {

// Parses and validates a world file. Throws WorldError naming the file, the JSON path
// (and line/column where the parser gives it) and what was expected.
World LoadWorld(const std::string& path);

// Same, from text; `source_name` stands for the file name in messages.
World ParseWorld(const std::string& json_text, const std::string& source_name);

// Serialises a world back to JSON text (pretty, stable key order) that ParseWorld accepts.
std::string WorldToJson(const World& world);

}  // namespace irslam::worlds
