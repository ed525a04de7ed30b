#include "engine/wall_follow_law.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/angle.h"

namespace irslam::engine {
namespace {

constexpr double kDistanceGain_rad_s_m = 5.0;  // k_d
constexpr double kAngleGain_1_s = 2.0;         // k_α: with k_d, ζ ≈ 1 at 0.2 m/s
constexpr double kMaxTurnRate_rad_s = 1.5;
constexpr double kCornerTurnRate_rad_s = 1.2;  // turning left at a concave corner
constexpr double kConcaveAngle_rad = 0.5;      // wall bends this far left ahead ⇒ corner
// A front-right reading below 0.22 m at the default 0.25 m set point (about half of the
// 0.424 m it reads along a straight wall there) is something close ahead; other set points
// scale it with the straight-wall reading.
constexpr double kFrontTooCloseAtDefault_m = 0.22;
constexpr double kDefaultSetDistance_m = 0.25;
constexpr double kCommandSmoothing_s = 0.1;    // low-pass on ω against IR noise

int NearestBeam(const worlds::RobotDef& robot, double psi_rad, int exclude) {
  int best = -1;
  for (int i = 0; i < static_cast<int>(robot.sensors.size()); ++i) {
    if (i == exclude) continue;
    const double off = std::abs(WrapAngle(robot.sensors[i].robot_from_sensor.theta_rad - psi_rad));
    if (best < 0 || off < std::abs(WrapAngle(robot.sensors[best].robot_from_sensor.theta_rad - psi_rad))) {
      best = i;
    }
  }
  return best;
}

}  // namespace

RightSideBeams FindRightSideBeams(const worlds::RobotDef& robot, const char* controller) {
  const int side = NearestBeam(robot, DegToRad(-90.0), -1);
  const int front = NearestBeam(robot, DegToRad(-45.0), side);
  auto off_deg = [&](int i, double psi_deg) {
    return RadToDeg(std::abs(WrapAngle(robot.sensors[i].robot_from_sensor.theta_rad - DegToRad(psi_deg))));
  };
  if (side < 0 || front < 0 || off_deg(side, -90.0) > 30.0 || off_deg(front, -45.0) > 25.0) {
    throw std::invalid_argument(
        std::string(controller) +
        " controller: robot.sensors: expected a beam looking right (heading within 30° of -90°) and "
        "one looking front-right (within 25° of -45°) for wall following on the right");
  }
  return {side, front};
}

WallFollowLaw::WallFollowLaw(const worlds::RobotDef& robot, RightSideBeams beams,
                             double set_distance_m, double speed_m_s)
    : robot_(robot), beams_(beams), set_m_(set_distance_m), speed_m_s_(speed_m_s) {
  // Along a straight wall at centre distance D = d_set + R on the right (y = −D in the robot
  // frame) the front-right beam from mount (m_x, m_y) along ψ < 0 reads (−D − m_y) / sin ψ.
  const Pose2& mount = robot_.sensors[beams_.front].robot_from_sensor;
  const double s = std::min(std::sin(mount.theta_rad), -0.1);  // ψ within 25° of −45°
  auto straight_wall_reading = [&](double set_m) { return (-(set_m + robot_.radius_m) - mount.y) / s; };
  front_too_close_m_ = kFrontTooCloseAtDefault_m *
                       (straight_wall_reading(set_m_) / straight_wall_reading(kDefaultSetDistance_m));
}

void WallFollowLaw::Reset(double omega_rad_s) {
  state_ = State::kTrack;
  omega_filtered_ = omega_rad_s;
}

WallFollowLaw::Twist WallFollowLaw::Step(const std::vector<RangeReading>& ranges,
                                         double heading_unwrapped_rad) {
  using Status = RangeReading::Status;
  const RangeReading side = ranges.size() > static_cast<std::size_t>(beams_.side) ? ranges[beams_.side] : RangeReading{};
  const RangeReading front = ranges.size() > static_cast<std::size_t>(beams_.front) ? ranges[beams_.front] : RangeReading{};
  const Status s = side.status, f = front.status;
  const double speed = speed_m_s_;
  double v = speed, omega = 0.0;

  auto hit_point = [&](int sensor, double range_m) {
    const Pose2& mount = robot_.sensors[sensor].robot_from_sensor;
    return mount.translation() + range_m * UnitVector(mount.theta_rad);
  };

  if (s == Status::kInvalid || f == Status::kInvalid ||
      (f == Status::kValid && front.range_m < front_too_close_m_)) {
    // Something right at the sensors or close ahead: turn left on the spot.
    state_ = State::kCorner;
    v = 0.1 * speed;
    omega = kCornerTurnRate_rad_s;
  } else if (s == Status::kValid && f == Status::kValid) {
    const Vec2 p1 = hit_point(beams_.side, side.range_m);
    const Vec2 p2 = hit_point(beams_.front, front.range_m);
    const Vec2 d = p2 - p1;
    const double alpha = std::atan2(d.y, d.x);
    const double dist_m = std::abs(Cross(d / std::max(Norm(d), 1e-6), -p1));
    if (alpha > kConcaveAngle_rad) {  // concave corner ahead
      state_ = State::kCorner;
      v = 0.3 * speed;
      omega = kCornerTurnRate_rad_s;
    } else {
      state_ = State::kTrack;
      omega = -kDistanceGain_rad_s_m * (dist_m - (set_m_ + robot_.radius_m)) + kAngleGain_1_s * alpha;
      if (std::abs(alpha) > 0.3) v = 0.6 * speed;
    }
  } else if (s == Status::kValid) {
    // Front beam sees nothing: the wall ends ahead or turns away. Hold the side distance.
    state_ = State::kTrack;
    omega = std::clamp(-kDistanceGain_rad_s_m * (side.range_m - set_m_), -0.8, 0.8);
    v = 0.8 * speed;
  } else if (f == Status::kValid) {
    // Only the front-right beam: a wall ahead-right, or the next face after a convex corner.
    if (state_ == State::kArcRight) {
      v = 0.6 * speed;
      omega = -v / (set_m_ + robot_.radius_m);
    } else {
      state_ = State::kTrack;
      omega = -0.3;
    }
  } else {
    // Both beams lost: a convex corner (or a doorway) — arc right around it.
    if (state_ != State::kArcRight && state_ != State::kLost) {
      state_ = State::kArcRight;
      arc_start_heading_rad_ = heading_unwrapped_rad;
    }
    v = 0.6 * speed;
    omega = -v / (set_m_ + robot_.radius_m);
    if (arc_start_heading_rad_ - heading_unwrapped_rad > 2.0 * kPi) state_ = State::kLost;
  }
  omega = std::clamp(omega, -kMaxTurnRate_rad_s, kMaxTurnRate_rad_s);
  const double dt = 1.0 / robot_.encoder_rate_hz;
  omega_filtered_ += (omega - omega_filtered_) * std::min(1.0, dt / kCommandSmoothing_s);
  return {v, omega_filtered_};
}

}  // namespace irslam::engine
