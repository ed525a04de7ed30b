#include "engine/wall_follower.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/angle.h"

namespace irslam::engine {
namespace {

constexpr double kDistanceGain_rad_s_m = 5.0;  // k_d
constexpr double kAngleGain_1_s = 2.0;         // k_α: with k_d, ζ ≈ 1 at 0.2 m/s
constexpr double kMaxTurnRate_rad_s = 1.5;
constexpr double kCornerTurnRate_rad_s = 1.2;  // turning left at a concave corner
constexpr double kConcaveAngle_rad = 0.5;      // wall bends this far left ahead ⇒ corner
constexpr double kFrontTooClose_m = 0.22;      // front-right reading ⇒ turn left now
constexpr double kCommandSmoothing_s = 0.1;    // low-pass on ω against IR noise
constexpr double kStuckWindow_s = 10.0;
constexpr double kStuckDisplacement_m = 0.08;
constexpr int kStuckBumps = 4;                 // bumps within kBumpWindow_s
constexpr double kBumpWindow_s = 15.0;

// Index of the sensor whose heading is nearest ψ.
int NearestSensor(const worlds::RobotDef& robot, double psi_rad) {
  int best = 0;
  for (int i = 1; i < static_cast<int>(robot.sensors.size()); ++i) {
    if (std::abs(WrapAngle(robot.sensors[i].robot_from_sensor.theta_rad - psi_rad)) <
        std::abs(WrapAngle(robot.sensors[best].robot_from_sensor.theta_rad - psi_rad))) {
      best = i;
    }
  }
  return best;
}

}  // namespace

WallFollower::WallFollower(const ControllerDef& def, const worlds::RobotDef& robot,
                           std::uint64_t seed)
    : def_(def), robot_(robot), odometry_(robot), random_(seed, "controller") {
  if (robot_.sensors.empty()) robot_.sensors = worlds::DefaultSensors(robot_.radius_m);
  if (robot_.sensors.size() < 2) {
    throw std::invalid_argument("wall-follow controller: needs two IR sensors (side, front-right)");
  }
  side_ = NearestSensor(robot_, DegToRad(-90.0));
  front_ = NearestSensor(robot_, DegToRad(-45.0));
  if (side_ == front_) {
    throw std::invalid_argument("wall-follow controller: side and front-right sensor coincide");
  }
}

void WallFollower::StartBackUp(double distance_m, double turn_rad) {
  mode_ = Mode::kBackUp;
  mode_start_distance_m_ = odometry_.distance_m();
  mode_start_heading_rad_ = odometry_.heading_unwrapped_rad();
  turn_target_rad_ = turn_rad;
  turn_distance_m_ = distance_m;
}

bool WallFollower::Stuck(double time_s) {
  if (history_.empty() || time_s - history_.back().time_s >= 0.5) {
    history_.push_back({time_s, odometry_.pose()});
  }
  while (!history_.empty() && time_s - history_.front().time_s > kStuckWindow_s) {
    history_.pop_front();
  }
  while (!bump_times_s_.empty() && time_s - bump_times_s_.front() > kBumpWindow_s) {
    bump_times_s_.pop_front();
  }
  if (time_s - last_recovery_s_ < kStuckWindow_s) return false;
  if (static_cast<int>(bump_times_s_.size()) >= kStuckBumps) return true;
  if (history_.empty() || time_s - history_.front().time_s < kStuckWindow_s - 0.5) return false;
  double spread_m = 0.0;
  for (const Sample& s : history_) {
    spread_m = std::max(spread_m, Distance(s.pose.translation(), odometry_.pose().translation()));
  }
  return spread_m < kStuckDisplacement_m;
}

WheelCommand WallFollower::Command(const SensorFrame& latest) {
  odometry_.Add(latest.ticks_left, latest.ticks_right);
  const double t = latest.time_s;
  if (latest.has_scan()) {
    side_reading_ = latest.ranges[side_];
    front_reading_ = latest.ranges[front_];
    if (side_reading_.status != RangeReading::Status::kNoReturn ||
        front_reading_.status != RangeReading::Status::kNoReturn) {
      last_wall_time_s_ = t;
    }
  }

  if (latest.bumper && !was_bumped_) {
    bump_times_s_.push_back(t);
    seek_after_turn_ = false;
    StartBackUp(0.05, random_.Uniform(0.4, 0.9));
  }
  was_bumped_ = latest.bumper;
  if (Stuck(t)) {
    ++recoveries_;
    last_recovery_s_ = t;
    history_.clear();
    bump_times_s_.clear();
    seek_after_turn_ = true;
    StartBackUp(0.12, random_.Uniform(0.5 * kPi, kPi));
  }

  double v = 0.0, omega = 0.0;
  const double travelled = odometry_.distance_m() - mode_start_distance_m_;
  const double turned = odometry_.heading_unwrapped_rad() - mode_start_heading_rad_;
  switch (mode_) {
    case Mode::kBackUp:
      v = -0.1;
      if (travelled >= turn_distance_m_) {
        mode_ = Mode::kTurnLeft;
        mode_start_heading_rad_ = odometry_.heading_unwrapped_rad();
        mode_start_time_s_ = t;
      }
      break;
    case Mode::kTurnLeft:
      omega = kCornerTurnRate_rad_s;
      if (turned >= turn_target_rad_ || t - mode_start_time_s_ > 6.0) {
        mode_ = seek_after_turn_ ? Mode::kSeek : Mode::kFollow;
        mode_start_distance_m_ = odometry_.distance_m();
      }
      break;
    case Mode::kSeek:
      v = def_.speed_m_s;
      if (side_reading_.status != RangeReading::Status::kNoReturn ||
          front_reading_.status != RangeReading::Status::kNoReturn) {
        mode_ = Mode::kFollow;
      }
      break;
    case Mode::kFollow:
    case Mode::kArcRight:
      return Follow();
  }
  omega_filtered_ = omega;
  return WheelsFromTwist(v, omega, robot_);
}

WheelCommand WallFollower::Follow() {
  using Status = RangeReading::Status;
  const Status s = side_reading_.status, f = front_reading_.status;
  const double set_m = def_.follow_distance_m;
  const double speed = def_.speed_m_s;
  double v = speed, omega = 0.0;

  auto hit_point = [&](int sensor, double range_m) {
    const Pose2& mount = robot_.sensors[sensor].robot_from_sensor;
    return mount.translation() + range_m * UnitVector(mount.theta_rad);
  };

  if (s == Status::kInvalid || f == Status::kInvalid ||
      (f == Status::kValid && front_reading_.range_m < kFrontTooClose_m)) {
    // Something right at the sensors or close ahead: turn left on the spot.
    mode_ = Mode::kFollow;
    v = 0.1 * speed;
    omega = kCornerTurnRate_rad_s;
  } else if (s == Status::kValid && f == Status::kValid) {
    mode_ = Mode::kFollow;
    const Vec2 p1 = hit_point(side_, side_reading_.range_m);
    const Vec2 p2 = hit_point(front_, front_reading_.range_m);
    const Vec2 d = p2 - p1;
    const double alpha = std::atan2(d.y, d.x);
    const double dist_m = std::abs(Cross(d / std::max(Norm(d), 1e-6), -p1));
    if (alpha > kConcaveAngle_rad) {  // concave corner ahead
      v = 0.3 * speed;
      omega = kCornerTurnRate_rad_s;
    } else {
      omega = -kDistanceGain_rad_s_m * (dist_m - (set_m + robot_.radius_m)) + kAngleGain_1_s * alpha;
      if (std::abs(alpha) > 0.3) v = 0.6 * speed;
    }
  } else if (s == Status::kValid) {
    // Front beam sees nothing: the wall ends ahead or turns away. Hold the side distance.
    mode_ = Mode::kFollow;
    omega = std::clamp(-kDistanceGain_rad_s_m * (side_reading_.range_m - set_m), -0.8, 0.8);
    v = 0.8 * speed;
  } else if (f == Status::kValid) {
    // Only the front-right beam: a wall ahead-right, or the next face after a convex corner.
    if (mode_ == Mode::kArcRight) {
      v = 0.6 * speed;
      omega = -v / (set_m + robot_.radius_m);
    } else {
      omega = -0.3;
    }
  } else {
    // Both beams lost: a convex corner (or a doorway) — arc right around it.
    if (mode_ != Mode::kArcRight) {
      mode_ = Mode::kArcRight;
      mode_start_heading_rad_ = odometry_.heading_unwrapped_rad();
    }
    v = 0.6 * speed;
    omega = -v / (set_m + robot_.radius_m);
    if (mode_start_heading_rad_ - odometry_.heading_unwrapped_rad() > 2.0 * kPi) {
      mode_ = Mode::kSeek;  // circled without finding anything: go looking straight
    }
  }
  omega = std::clamp(omega, -kMaxTurnRate_rad_s, kMaxTurnRate_rad_s);
  const double dt = 1.0 / robot_.encoder_rate_hz;
  omega_filtered_ += (omega - omega_filtered_) * std::min(1.0, dt / kCommandSmoothing_s);
  return WheelsFromTwist(v, omega_filtered_, robot_);
}

}  // namespace irslam::engine
