// The IR range noise the estimator assumes (SPEC §4, §5.2), written once: σ = σ_rel · d.
//
//   σ(d) = σ_rel · max(d, d_min)
//
// d is the predicted range of an update and the reading of an initialisation. The floor at
// the sensor's minimum range keeps σ away from zero for a reading the noise pushed below it
// (the real sensor is not more precise there). A hit point's error along a line's normal n
// is the range error projected on it: σ_n = σ(d) · |n·u(β)| (floored at 1 mm so that the
// weight of a grazing beam stays finite).
#pragma once

#include <algorithm>
#include <cmath>

#include "core/vec2.h"
#include "slam/robot_model.h"

namespace irslam::slam {

inline double RangeSigma(const SensorModel& sensor, double range_m) {
  return sensor.noise_rel * std::max(range_m, sensor.min_range_m);
}

inline double RangeVariance(const SensorModel& sensor, double range_m) {
  const double sigma = RangeSigma(sensor, range_m);
  return sigma * sigma;
}

inline double NormalSigma(const SensorModel& sensor, double range_m, double beam_rad,
                          Vec2 normal) {
  const double floor_m = 1e-3;
  return std::max(floor_m,
                  RangeSigma(sensor, range_m) * std::abs(Dot(normal, UnitVector(beam_rad))));
}

}  // namespace irslam::slam
