// Strict JSON loading and validation of world files (SPEC §7) into worlds::World.
#pragma once

#include <string>

#include "worlds/world.h"
#include "worlds/world_error.h"

// The JSON keys (metres, seconds, kilograms; degrees only under *_deg; R = required):
//
//   name (R) string · description string
//   walls (R) [ { points (R) [[x, y], …] (≥ 2, ≥ 3 and simple when closed), closed false,
//                 thickness 0.10 (> 0) } ]
//   obstacles [ { polygon [[x, y], …] (simple, ≥ 3) } | { circle { center [x, y], radius > 0 } } ]
//   floor { friction 0.8 (in [0, 2]),
//           patches [ { name, polygon (R, simple), friction (R, in [0, 2]) } ] }
//   start (R) { x (R), y (R), heading_deg 0 }
//   robot { radius, mass, wheel_base (≤ 2·radius), wheel_radius, encoder_counts_per_rev,
//           max_speed, cruise_speed (≤ max_speed), motor_torque_limit, wheel_inertia,
//           caster_weight_fraction (in [0, 1)), sensor_rate_hz, encoder_rate_hz — all > 0 and
//           defaulting to RobotDef's values —,
//           sensors [ { x (R), y (R), heading_deg (R) (robot frame, mount within the body),
//                       min_range 0.1, max_range 0.8 (> min_range), noise_rel 0.1 (in [0, 1]),
//                       dropout 0 (in [0, 1]), fan_rays 5 (integer in [1, 64]),
//                       fan_aperture_deg 4 (in [0, 90]) } ] }  — absent or [] ⇒ DefaultSensors
//
// Geometry rules checked after the keys (ValidateWorldGeometry): the start lies in free
// space, the robot body clears every wall and obstacle, and the free space is closed.
//
// Messages read "FILE: /json/pointer: expected …, got … (line L, column C)", the location
// being where the offending value starts; JSON syntax errors and numbers that overflow a
// double read "FILE:LINE:COLUMN: …"; a repeated key "FILE: /pointer: expected each key once …".

namespace irslam::worlds {

// Parses and validates a world file. Throws WorldError naming the file, the JSON path
// (and line/column where the parser gives it) and what was expected; a file that cannot be
// read is "FILE: cannot open the world file".
World LoadWorld(const std::string& path);

// Same, from text; `source_name` stands for the file name in messages.
World ParseWorld(const std::string& json_text, const std::string& source_name);

// Serialises a world back to JSON text (pretty, stable key order) that ParseWorld accepts.
std::string WorldToJson(const World& world);

}  // namespace irslam::worlds
