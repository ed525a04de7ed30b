#include "worlds/world.h"

#include "core/angle.h"

namespace irslam::worlds {

std::vector<IrSensorDef> DefaultSensors(double robot_radius_m) {
  IrSensorDef right;
  right.robot_from_sensor = {0.0, -robot_radius_m, DegToRad(-90.0)};
  IrSensorDef front_right;
  const double a = DegToRad(-45.0);
  front_right.robot_from_sensor = {robot_radius_m * std::cos(a), robot_radius_m * std::sin(a), a};
  return {right, front_right};
}

}  // namespace irslam::worlds
