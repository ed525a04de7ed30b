// Strict JSON loading and validation of world files (SPEC §7) into worlds::World.
#pragma once

#include <string>

#include "worlds/world.h"
#include "worlds/world_error.h"

// The JSON keys (metres, seconds, kilograms; degrees only under *_deg; R = required). Every
// number must be finite and inside the range given here (world_limits.h says why each):
//
//   name (R) string (≤ 200 bytes) · description string
//   walls (R) [ { points (R) [[x, y], …] (2 … 1000 points, |x|, |y| ≤ 1000, consecutive
//                 points ≥ 0.01 m apart; ≥ 3 and simple when closed), closed false,
//                 thickness 0.10 (in [0.01, 2]) } ]  (≤ 1000 walls)
//   obstacles [ { polygon [[x, y], …] (simple, 3 … 1000 points, edges ≥ 0.01 m) }
//             | { circle { center [x, y], radius (in [0.005, 100]) } } ]  (≤ 1000)
//   floor { friction 0.8 (in [0, 2]),
//           patches [ { name, polygon (R, simple), friction (R, in [0, 2]) } ] (≤ 100) }
//   start (R) { x (R), y (R), heading_deg 0 (in [−360, 360]) }
//   robot { radius 0.17 [0.02, 1], mass 3 [0.01, 100], wheel_base 0.235 [0.01, 2·radius],
//           wheel_radius 0.036 [0.005, 0.5], encoder_counts_per_rev 508.8 [1, 1e6],
//           max_speed 0.3 [0.01, 5], cruise_speed 0.2 [0.01, max_speed],
//           motor_torque_limit 0.6 [1e-4, 100], wheel_inertia 4e-5 [1e-8, 1],
//           caster_weight_fraction 0.2 [0, 0.9], encoder_rate_hz 100 [10, 1000] (it must
//           divide the run's physics rate, checked when a run starts), sensor_rate_hz 20
//           [1, 200] (dividing encoder_rate_hz a whole number of times),
//           sensors [ { x (R), y (R), heading_deg (R) (robot frame, mount within the body;
//                       heading in [−360, 360]), min_range 0.1, max_range 0.8 (both in
//                       [0.01, 10], max > min), noise_rel 0.1 (in [0, 1]),
//                       dropout 0 (in [0, 1]), fan_rays 5 (integer in [1, 64]),
//                       fan_aperture_deg 4 (in [0, 90]) } ] (≤ 16) }
//           — absent or [] sensors ⇒ DefaultSensors
//   At most 10 000 points in all walls, obstacles and patches together; at most 16 MiB of
//   text and 32 levels of nesting. A UTF-8 byte-order mark at the start is accepted.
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
