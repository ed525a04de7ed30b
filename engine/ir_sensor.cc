#include "engine/ir_sensor.h"

#include <algorithm>

namespace irslam::engine {

IrSensor::IrSensor(const worlds::IrSensorDef& def) : def_(def) {}

IrTruth IrSensor::Trace(const Pose2& world_from_robot, const RayCaster& caster) const {
  const Pose2 world_from_sensor = world_from_robot * def_.robot_from_sensor;
  const Vec2 origin = world_from_sensor.translation();
  const int rays = std::max(1, def_.fan_rays);
  IrTruth best;
  for (int k = 0; k < rays; ++k) {
    const double offset_rad =
        rays == 1 ? 0.0 : def_.fan_aperture_rad * (static_cast<double>(k) / (rays - 1) - 0.5);
    const Vec2 direction = UnitVector(world_from_sensor.theta_rad + offset_rad);
    const std::optional<RayHit> hit = caster.CastRay(origin, origin + def_.max_range_m * direction);
    if (!hit) continue;
    const double range_m = hit->fraction * def_.max_range_m;
    if (!best.hit || range_m < best.range_m) {
      best = {true, range_m, hit->point, hit->obstacle, hit->circle};
    }
  }
  return best;
}

RangeReading IrSensor::Read(const IrTruth& truth, RandomStream& noise,
                            RandomStream& dropout) const {
  const double epsilon = noise.Gaussian();
  const bool lost = dropout.Uniform() < def_.dropout;
  RangeReading reading;
  if (!truth.hit || truth.range_m > def_.max_range_m || lost) {
    reading.status = RangeReading::Status::kNoReturn;
  } else if (truth.range_m < def_.min_range_m) {
    reading.status = RangeReading::Status::kInvalid;
  } else {
    reading.status = RangeReading::Status::kValid;
    reading.range_m = std::max(0.0, truth.range_m * (1.0 + def_.noise_rel * epsilon));
  }
  return reading;
}

}  // namespace irslam::engine
