// The parsed, immutable description of a world: geometry, floor, start pose, robot.
//
// These structs are the schema of SPEC §7: `worlds/world_loader.h` fills them strictly from
// JSON, every other module reads them. Units are SI; angles are radians here (JSON gives
// degrees only under `*_deg` keys).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/pose2.h"
#include "core/vec2.h"

namespace irslam::worlds {

// A wall: a polyline through the wall's centre line, thickened evenly on both sides.
struct WallDef {
  std::vector<Vec2> points;   // ≥ 2 (≥ 3 when closed), metres
  bool closed{false};         // joins the last point to the first
  double thickness_m{0.10};   // full thickness, split evenly on both sides
};

// A solid obstacle: a simple polygon (its corners are map corners) or a circle
// (clutter the map does not model, e.g. a table leg).
struct ObstacleDef {
  std::vector<Vec2> polygon;          // non-empty for a polygon obstacle
  std::optional<Vec2> circle_center;  // set for a circle obstacle
  double circle_radius_m{0.0};
  bool is_circle() const { return circle_center.has_value(); }
};

// A floor region whose friction coefficient overrides the default.
struct FloorPatch {
  std::string name;
  std::vector<Vec2> polygon;
  double friction{0.8};  // Coulomb μ, in [0, 2]
};

struct FloorDef {
  double friction{0.8};  // default μ (rubber on a dry hard floor ≈ 0.6–1.0)
  std::vector<FloorPatch> patches;
};

// One infrared range finder's mounting and model (SPEC §4).
struct IrSensorDef {
  Pose2 robot_from_sensor{};  // mount pose on the chassis (x forward, y left)
  double min_range_m{0.10};   // below this the real sensor's output is ambiguous
  double max_range_m{0.80};   // no return beyond this (Sharp GP2Y0A21 class)
  double noise_rel{0.10};     // σ = noise_rel · true distance
  double dropout{0.0};        // probability that a reading is lost (no return)
  int fan_rays{5};            // rays of the spot fan
  double fan_aperture_rad{0.0698131700797732};  // 4°: the spot's width
};

// The robot (SPEC §4 defaults: a typical consumer vacuum cleaner).
struct RobotDef {
  double radius_m{0.17};
  double mass_kg{3.0};
  double wheel_base_m{0.235};        // b: distance between the wheel contact points
  double wheel_radius_m{0.036};      // r
  double encoder_counts_per_rev{508.8};  // C
  double max_speed_m_s{0.3};
  double cruise_speed_m_s{0.2};
  double motor_torque_limit_n_m{0.6};   // per wheel, at the wheel shaft
  double wheel_inertia_kg_m2{4.0e-5};   // wheel + gearbox reflected inertia
  double caster_weight_fraction{0.2};   // share of the weight carried by the caster(s)
  double sensor_rate_hz{20.0};
  double encoder_rate_hz{100.0};
  std::vector<IrSensorDef> sensors;  // empty in JSON ⇒ the default pair (filled by the loader)
};

struct World {
  std::string name;
  std::string description;
  std::vector<WallDef> walls;
  std::vector<ObstacleDef> obstacles;
  FloorDef floor;
  Pose2 start;
  RobotDef robot;
  std::string source_path;  // file it was loaded from ("" when built in code)
};

// The default sensor pair: right-looking (ψ = −90°) and front-right (ψ = −45°), on the rim.
std::vector<IrSensorDef> DefaultSensors(double robot_radius_m);

}  // namespace irslam::worlds
