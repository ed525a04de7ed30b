// What the robot's own sensors report in one odometry interval: exactly what a real
// robot has (encoder counts, IR ranges, bumper) and nothing from ground truth.
#pragma once

#include <cstdint>
#include <vector>

namespace irslam {

// One infrared range finder reading.
struct RangeReading {
  enum class Status {
    kValid,     // range_m holds the measured distance
    kNoReturn,  // nothing within max range
    kInvalid,   // closer than min range: the real sensor's output is ambiguous there
  };
  Status status{Status::kNoReturn};
  double range_m{0.0};  // measured distance along the beam (valid only)

  bool valid() const { return status == Status::kValid; }
};

// One odometry interval. The engine emits one per encoder period; `ranges` is filled
// only on frames where an IR scan completed (sensor rate), one entry per sensor in the
// order of the robot definition, and is empty otherwise.
struct SensorFrame {
  double time_s{0.0};            // end of the interval
  std::int32_t ticks_left{0};    // encoder counts during the interval (signed)
  std::int32_t ticks_right{0};
  bool bumper{false};            // front-half contact at the end of the interval
  std::vector<RangeReading> ranges;

  bool has_scan() const { return !ranges.empty(); }
};

}  // namespace irslam
