#include "engine/wall_follower.h"

#include <algorithm>
#include <cmath>

#include "core/angle.h"

namespace irslam::engine {
namespace {

constexpr double kCornerTurnRate_rad_s = 1.2;  // turning left after a bump
constexpr double kBackUpSpeed_m_s = 0.1;
constexpr double kEscapeSeek_m = 1.0;          // straight ahead after an escape, beams ignored
// A place where traps were found (odometry) is remembered this long; once two traps lie
// within kDetourRadius_m of each other the place recurs, and following a wall to within
// kDetourRadius_m of it, the follower leaves the wall by a random left turn between
// kDetourTurnMin_rad and kDetourTurnMax_rad (a fixed angle repeats one detour circuit, lap
// after lap, that never reaches the rest of the room) and seeks the next
// wall from kDetourSeek_m further on, instead of being caught there lap after lap.
constexpr double kTrapMemory_s = 600.0;
constexpr double kDetourRadius_m = 0.8;
constexpr double kDetourTurnMin_rad = 0.6;
constexpr double kDetourTurnMax_rad = 2.4;
constexpr double kDetourSeek_m = 1.5;

TrapDetectorDef FollowerTraps() {
  TrapDetectorDef def;
  def.cluster_bumps = 5;
  def.cluster_window_s = 45.0;
  def.cluster_radius_m = 1.0;
  def.circuit_max_m = 6.0;
  return def;
}

}  // namespace

WallFollower::WallFollower(const ControllerDef& def, const worlds::RobotDef& robot,
                           std::uint64_t seed)
    : def_(def),
      robot_(robot.sensors.empty() ? [&] {
        worlds::RobotDef r = robot;
        r.sensors = worlds::DefaultSensors(r.radius_m);
        return r;
      }() : robot),
      odometry_(robot_),
      random_(seed, "controller"),
      law_(robot_, FindRightSideBeams(robot_, "wall-follow"), def.follow_distance_m, def.speed_m_s),
      traps_(FollowerTraps()) {}

WallFollower::Mode WallFollower::mode() const {
  if (mode_ == Mode::kFollow && law_.state() == WallFollowLaw::State::kArcRight) return Mode::kArcRight;
  return mode_;
}

void WallFollower::StartBackUp(double distance_m, double turn_rad) {
  mode_ = Mode::kBackUp;
  mode_start_distance_m_ = odometry_.distance_m();
  mode_start_heading_rad_ = odometry_.heading_unwrapped_rad();
  turn_target_rad_ = turn_rad;
  turn_distance_m_ = distance_m;
}

WheelCommand WallFollower::Command(const SensorFrame& latest) {
  using Status = RangeReading::Status;
  odometry_.Add(latest.ticks_left, latest.ticks_right);
  const double t = latest.time_s;
  if (latest.has_scan()) scan_ = latest.ranges;

  const bool bump_onset = latest.bumper && !was_bumped_;
  was_bumped_ = latest.bumper;
  if (bump_onset) {
    seek_after_turn_ = false;
    StartBackUp(0.05, random_.Uniform(0.4, 0.9));
  }
  traps_.Observe(t, odometry_, bump_onset);
  if (traps_.trap() != TrapDetector::Trap::kNone) {
    ++recoveries_;
    last_trap_ = traps_.trap();
    traps_.Clear();
    trap_places_.push_back({t, odometry_.pose().translation()});
    seek_after_turn_ = true;
    seek_blind_m_ = kEscapeSeek_m;
    StartBackUp(0.12, random_.Uniform(0.5 * kPi, kPi));
  }
  while (!trap_places_.empty() && t - trap_places_.front().time_s > kTrapMemory_s) trap_places_.pop_front();
  if (mode_ == Mode::kFollow && odometry_.distance_m() - mode_start_distance_m_ > 0.3) {
    const Vec2 p = odometry_.pose().translation();
    const bool near_trap = std::any_of(trap_places_.begin(), trap_places_.end(), [&](const TrapPlace& q) {
      if (Distance(q.position, p) >= kDetourRadius_m) return false;
      return std::count_if(trap_places_.begin(), trap_places_.end(), [&](const TrapPlace& o) {
               return Distance(o.position, q.position) < kDetourRadius_m;
             }) >= 2;
    });
    if (near_trap) {
      ++detours_;
      seek_after_turn_ = true;
      seek_blind_m_ = kDetourSeek_m;
      StartBackUp(0.0, random_.Uniform(kDetourTurnMin_rad, kDetourTurnMax_rad));
    }
  }

  const auto sees_wall = [&] {
    for (const RangeReading& r : scan_) {
      if (r.status != Status::kNoReturn) return true;
    }
    return false;
  };
  double v = 0.0, omega = 0.0;
  const double travelled = odometry_.distance_m() - mode_start_distance_m_;
  const double turned = odometry_.heading_unwrapped_rad() - mode_start_heading_rad_;
  switch (mode_) {
    case Mode::kBackUp:
      v = -kBackUpSpeed_m_s;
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
        if (seek_after_turn_) seek_blind_until_m_ = odometry_.distance_m() + seek_blind_m_;
        law_.Reset(omega);
      }
      break;
    case Mode::kSeek:
      v = def_.speed_m_s;
      if (odometry_.distance_m() >= seek_blind_until_m_ && sees_wall()) {
        mode_ = Mode::kFollow;
        law_.Reset(omega);
        traps_.ClearPath();
      }
      break;
    case Mode::kFollow:
    case Mode::kArcRight: {
      const WallFollowLaw::Twist twist = law_.Step(scan_, odometry_.heading_unwrapped_rad());
      if (law_.state() == WallFollowLaw::State::kLost) mode_ = Mode::kSeek;
      return WheelsFromTwist(twist.v_m_s, twist.omega_rad_s, robot_);
    }
  }
  return WheelsFromTwist(v, omega, robot_);
}

}  // namespace irslam::engine
