// Simulates one infrared range finder by ray casting a small fan of rays into the world.
//
// Model (SPEC §4): the sensor at o = world_from_robot · s looks along β = θ + ψ; its spot
// is a fan of `fan_rays` rays spread evenly over `fan_aperture_rad` around β. The true
// distance d is the nearest hit of the fan within max range. The reading is
//
//   z = d + σ_rel·d·ε,  ε ~ N(0, 1)        (σ = 10 % of the distance by default)
//
// no return when nothing is hit within max range (decided on d, before noise), invalid
// when d < min range, and lost (no return) with probability `dropout`.
#pragma once

#include <optional>

#include "core/pose2.h"
#include "core/random.h"
#include "core/sensor_frame.h"
#include "core/vec2.h"
#include "worlds/world.h"

namespace irslam::engine {

// The closest thing a ray hits.
struct RayHit {
  double fraction{1.0};  // along the ray, in [0, 1]
  Vec2 point;            // world hit point
  int obstacle{-1};      // index into World::obstacles, −1 for a wall
  bool circle{false};    // the obstacle is a circle (clutter)
};

// Nearest hit of the segment from → to, ignoring the robot itself.
class RayCaster {
 public:
  virtual ~RayCaster() = default;
  virtual std::optional<RayHit> CastRay(Vec2 from, Vec2 to) const = 0;
};

// The noise-free result of one sensor's fan.
struct IrTruth {
  bool hit{false};
  double range_m{0.0};  // d: nearest fan ray
  Vec2 point;
  int obstacle{-1};
  bool circle{false};
};

class IrSensor {
 public:
  explicit IrSensor(const worlds::IrSensorDef& def);

  // Casts the fan (noise-free).
  IrTruth Trace(const Pose2& world_from_robot, const RayCaster& caster) const;

  // Turns a traced truth into a reading: noise from `noise`, dropout from `dropout`.
  // Every call draws exactly one Gaussian and one uniform, so the streams stay aligned
  // whatever the readings are.
  RangeReading Read(const IrTruth& truth, RandomStream& noise, RandomStream& dropout) const;

  const worlds::IrSensorDef& def() const { return def_; }

 private:
  worlds::IrSensorDef def_;
};

}  // namespace irslam::engine
