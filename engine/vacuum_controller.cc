#include "engine/vacuum_controller.h"

#include <algorithm>
#include <cmath>

#include "core/angle.h"

namespace irslam::engine {
namespace {

constexpr double kBackUpSpeed_m_s = 0.1;
constexpr double kTurnRate_rad_s = 1.6;  // in place: wheels at ±0.19 m/s
constexpr double kBounceBackUp_m = 0.04;
constexpr int kBouncesMin = 4, kBouncesMax = 8;
constexpr double kEdgeMin_m = 3.0, kEdgeMax_m = 10.0;          // a pass of edge cleaning
constexpr double kLongEdgeMin_m = 12.0, kLongEdgeMax_m = 25.0;  // … carrying it to other rooms
constexpr double kEdgeCircuitMax_m = 15.0;   // an edge pass that closes a circuit shorter than this ends
constexpr double kNoNewFloorWindow_s = 20.0;
constexpr double kNoNewFloor_m2 = 0.1;       // less new floor than this in the window: move on
constexpr double kLongPassCircuit_m = 2.5;   // a long pass ends only at a circuit this short (a leg)
constexpr double kFrontRightClose_m = 0.18;  // an obstacle ahead-right: bounce before bumping
constexpr double kForwardClose_m = 0.15;     // … for beams looking ahead (other layouts)
constexpr double kSideGraze_m = 0.08;        // side beam this close: steer away from the wall
constexpr double kSpiralStartRadius_m = 0.15;
constexpr double kSpiralPitch_m = 0.30;      // radius growth per turn (< 0.34 m body)
constexpr double kSpiralMaxRadius_m = 1.2;
constexpr double kSpiralAfterRun_m = 1.5;    // a straight run this long found open floor
constexpr double kSpiralProbability = 0.35;
constexpr double kSpiralRest_s = 60.0;
constexpr double kSpiralCloseReading_m = 0.3;
constexpr double kHeadingGain_1_s = 2.0;     // keeps a straight run straight
constexpr double kPathSpacing_m = 0.10;
constexpr double kPathKept_m = 100.0;       // minutes of driving: the way into a closet is in it
constexpr double kRetraceSpeed_m_s = 0.12;  // backwards
constexpr double kRetraceGain_1_s = 3.0;     // turn rate per radian of bearing error
constexpr double kRetraceReverse_m = 0.6;  // straight-line from the trap
constexpr double kRetraceFar_m = 1.5;        // escape ends this far (straight line) from the trap
constexpr double kEscapeRepeat_s = 60.0;
constexpr double kConfinedWindow_s = 40.0;
constexpr double kConfinedRadius_m = 0.9;
constexpr double kConfinedNewFloor_m2 = 0.15;
constexpr double kConfinedRetraceFar_m = 2.5;
constexpr double kMemorySpacing_m = 0.02;
// Frontier seeking (no new floor in the fill: drive over floor driven before to the nearest
// unswept floor the memory knows, and clean on from there).
constexpr double kSeekMaxCost_m = 30.0;      // the search's bound (cells beside obstacles cost 4×)
constexpr double kSeekLookahead_m = 0.30;    // pursue the first waypoint this far off
constexpr double kSeekReplan_m = 1.5;        // plan again after this much travel (drift, new floor)
constexpr double kSeekArrive_m = 0.12;
constexpr int kSeekContacts = 3;             // bumps or close readings on the way: give up the goal
constexpr double kSeekRetry_s = 20.0;        // no frontier found: do not search again sooner
constexpr double kSeekFailedFor_s = 600.0;   // a goal given up is not sought again for this long …
constexpr double kSeekFailedRadius_m = 0.5;  // … nor one this close to it
constexpr double kFrontierRunIdle_s = 2.0;   // a frontier run ends when this long found no new floor
constexpr double kFrontierRunIdle_m2 = 0.01;
// Places the robot was caught (escapes) or found its edge path blocked, in odometry: for
// this long, bounce turns do not head at them and edge passes do not start or go near them.
constexpr double kAvoidFor_s = 300.0;
constexpr double kAvoidRadius_m = 0.8;       // a bounce ray passing this close counts as heading there
constexpr double kAvoidEdgeRadius_m = 0.7;   // an edge pass does not start or go on this close
constexpr double kAvoidTrapEdge_m = 1.0;  // an edge pass turns away this close to a trap
constexpr double kWallOnRightTolerance_m = 0.08;  // side beam this near the set point: the wall is there

TrapDetectorDef VacuumTraps() {
  TrapDetectorDef def;
  def.cluster_bumps = 6;
  def.cluster_window_s = 45.0;
  def.cluster_radius_m = 0.8;
  def.circuit_max_m = kEdgeCircuitMax_m;
  return def;
}

worlds::RobotDef WithSensors(worlds::RobotDef robot) {
  if (robot.sensors.empty()) robot.sensors = worlds::DefaultSensors(robot.radius_m);
  return robot;
}

}  // namespace

VacuumController::VacuumController(const ControllerDef& def, const worlds::RobotDef& robot,
                                   std::uint64_t seed)
    : def_(def),
      robot_(WithSensors(robot)),
      beams_(FindRightSideBeams(robot_, "vacuum")),
      odometry_(robot_),
      random_(seed, "controller"),
      edge_law_(robot_, beams_, def.vacuum.edge_distance_m, def.speed_m_s),
      traps_(VacuumTraps()),
      memory_(robot_.radius_m) {
  for (int i = 0; i < static_cast<int>(robot_.sensors.size()); ++i) {
    if (i == beams_.side || i == beams_.front) continue;
    if (std::abs(robot_.sensors[i].robot_from_sensor.theta_rad) <= DegToRad(50.0)) forward_beams_.push_back(i);
  }
  StartSpiral();
}

void VacuumController::StartSpiral() {
  behaviour_ = Behaviour::kSpiral;
  spiral_turned_rad_ = 0.0;
  mode_start_heading_rad_ = odometry_.heading_unwrapped_rad();
  last_spiral_time_s_ = time_s_;
  ++counters_.spirals;
}

void VacuumController::StartStraight() {
  behaviour_ = Behaviour::kStraight;
  mode_start_distance_m_ = odometry_.distance_m();
  straight_heading_rad_ = odometry_.heading_unwrapped_rad();
}

void VacuumController::StartBackUpAndTurn(double back_m, double turn_rad, After after) {
  behaviour_ = Behaviour::kBackUp;
  mode_start_distance_m_ = odometry_.distance_m();
  mode_start_time_s_ = time_s_;
  back_distance_m_ = back_m;
  turn_rad_ = turn_rad;
  after_turn_ = after;
}

void VacuumController::StartEdge(bool long_pass) {
  behaviour_ = Behaviour::kEdge;
  edge_law_.Reset();
  traps_.ClearPath();
  mode_start_distance_m_ = odometry_.distance_m();
  edge_length_m_ = long_pass ? random_.Uniform(kLongEdgeMin_m, kLongEdgeMax_m)
                             : random_.Uniform(kEdgeMin_m, kEdgeMax_m);
  ++counters_.edge_passes;
  if (long_pass) ++counters_.long_edge_passes;
  long_pass_ = long_pass;
  fill_done_ = false;
}

void VacuumController::ResumeEdge() {
  behaviour_ = Behaviour::kEdge;
  edge_law_.Reset();
  mode_start_distance_m_ = odometry_.distance_m();
}

void VacuumController::StartFill() {
  bounces_left_ = static_cast<int>(std::floor(random_.Uniform(kBouncesMin, kBouncesMax + 1)));
  fill_start_s_ = time_s_;
  fill_done_ = false;
}

void VacuumController::EndEdge() {
  StartFill();
  StartBackUpAndTurn(0.0, random_.Uniform(0.25 * kPi, 0.75 * kPi), After::kStraight);
}

void VacuumController::StartEscape(double time_s, double far_m) {
  ++counters_.escapes;
  if (behaviour_ == Behaviour::kSeek) GiveUpSeekGoal();
  frontier_run_ = false;
  retrace_from_m_ = time_s - last_escape_s_ < kEscapeRepeat_s ? 2.0 * retrace_from_m_ : far_m;
  retrace_from_m_ = std::min(retrace_from_m_, 6.0);
  last_escape_s_ = time_s;
  trap_point_ = odometry_.pose().translation();
  Avoid(trap_point_, /*edge_blocked=*/false);
  // The way back: the recorded path from the newest point to the oldest, keeping only points
  // farther from the trap than every point kept before them (loops driven in the trap are
  // cut out), stored with the next waypoint at the back.
  retrace_.clear();
  double farthest = 0.0;
  for (auto it = path_.rbegin(); it != path_.rend(); ++it) {
    const double d = Distance(*it, trap_point_);
    if (d > farthest + 0.04) {
      retrace_.push_back(*it);
      farthest = d;
    }
  }
  std::reverse(retrace_.begin(), retrace_.end());
  traps_.Clear();
  retrace_bumps_ = 0;
  behaviour_ = Behaviour::kRetrace;
  mode_start_time_s_ = time_s;
  StartFill();
}

bool VacuumController::GoalExcluded(Vec2 goal) const {
  for (const Avoided& f : failed_goals_) {
    if (time_s_ - f.time_s <= kSeekFailedFor_s && Distance(f.position, goal) < kSeekFailedRadius_m) return true;
  }
  return NearTrap(goal, kAvoidTrapEdge_m);
}

bool VacuumController::StartSeek(bool replan) {
  if (!replan && time_s_ - seek_none_s_ < kSeekRetry_s) return false;
  const auto path = memory_.PathToFrontier(
      odometry_.pose().translation(), [this](Vec2 goal) { return GoalExcluded(goal); }, kSeekMaxCost_m);
  if (!path) {
    seek_none_s_ = time_s_;
    return false;
  }
  seek_ = *path;
  seek_next_ = 0;
  seek_planned_m_ = odometry_.distance_m();
  if (!replan) {
    ++counters_.seeks;
    seek_contacts_ = 0;
    seek_deadline_s_ = time_s_ + 30.0 + 3.0 * path->length_m / def_.speed_m_s;
    traps_.ClearPath();
  }
  behaviour_ = Behaviour::kSeek;
  frontier_run_ = false;
  return true;
}

void VacuumController::EndSeek(bool reached) {
  --bounces_left_;  // a seek is one run of the fill
  fill_start_s_ = time_s_;
  fill_done_ = false;
  if (reached) {
    ++counters_.seeks_reached;
    StartBackUpAndTurn(0.0, WrapAngle(seek_.heading_rad - odometry_.pose().theta_rad), After::kStraight);
    frontier_run_ = true;
    return;
  }
  GiveUpSeekGoal();
  StartBackUpAndTurn(kBounceBackUp_m, ChooseBounceTurn(), After::kStraight);
}

void VacuumController::GiveUpSeekGoal() {
  failed_goals_.push_back(
      {time_s_, seek_.goal + SweptFloorMemory::kFrontierReach_m * UnitVector(seek_.heading_rad), false});
  while (!failed_goals_.empty() && time_s_ - failed_goals_.front().time_s > kSeekFailedFor_s) failed_goals_.pop_front();
}

void VacuumController::Avoid(Vec2 place, bool edge_blocked) {
  avoid_.push_back({time_s_, place, edge_blocked});
  while (!avoid_.empty() && time_s_ - avoid_.front().time_s > kAvoidFor_s) avoid_.pop_front();
}

bool VacuumController::NearEdgeBlock(Vec2 p, double radius_m) const {
  for (const Avoided& a : avoid_) {
    if (a.edge_blocked && time_s_ - a.time_s <= kAvoidFor_s && Distance(a.position, p) < radius_m) return true;
  }
  return false;
}

bool VacuumController::NearTrap(Vec2 p, double radius_m) const {
  for (const Avoided& a : avoid_) {
    if (!a.edge_blocked && time_s_ - a.time_s <= kAvoidFor_s && Distance(a.position, p) < radius_m) return true;
  }
  return false;
}

bool VacuumController::HeadsAtAvoided(Vec2 from, double heading_rad) const {
  const Vec2 u = UnitVector(heading_rad);
  for (const Avoided& a : avoid_) {
    if (time_s_ - a.time_s > kAvoidFor_s) continue;
    // Distance from the place to the ray's stretch [0.3 m, 1.8 m] ahead.
    const double s = std::clamp(Dot(a.position - from, u), 0.3, 1.8);
    if (Distance(from + s * u, a.position) < kAvoidRadius_m) return true;
  }
  return false;
}

double VacuumController::ChooseBounceTurn() {
  // Candidates every 15° over ±[45°, 180°] (the bump was ahead); score = unswept share of
  // the 0.3–1.8 m ahead in the own memory plus a uniform draw, so new floor is preferred
  // but the choice stays random enough to mix.
  const Pose2& pose = odometry_.pose();
  double best_turn = 0.0, best_score = -1.0;
  for (int k = 3; k <= 12; ++k) {
    for (int sign : {-1, 1}) {
      if (k == 12 && sign < 0) continue;  // ±180° is one heading
      const double turn = sign * k * DegToRad(15.0);
      double score = memory_.UnsweptFractionAlong(pose.translation(), pose.theta_rad + turn, 0.3, 1.5) +
                     0.6 * random_.Uniform();
      if (HeadsAtAvoided(pose.translation(), pose.theta_rad + turn)) score -= 2.0;
      if (score > best_score) {
        best_score = score;
        best_turn = turn;
      }
    }
  }
  return best_turn;
}

void VacuumController::OnContactInFill() {
  frontier_run_ = false;
  ++counters_.bounces;
  --bounces_left_;
  if ((bounces_left_ <= 0 || fill_done_) && !NearEdgeBlock(odometry_.pose().translation(), kAvoidEdgeRadius_m)) {
    // Back off a little and let the edge law turn the wall onto the right side.
    StartBackUpAndTurn(kBounceBackUp_m, 0.0, After::kEdge);
    return;
  }
  StartBackUpAndTurn(kBounceBackUp_m, ChooseBounceTurn(), After::kStraight);
}

bool VacuumController::Confined(double time_s) {
  const Vec2 p = odometry_.pose().translation();
  if (recent_.empty() || time_s - recent_.back().time_s >= 0.5) recent_.push_back({time_s, p, false});
  while (!recent_.empty() && time_s - recent_.front().time_s > kConfinedWindow_s) recent_.pop_front();
  if (time_s - last_escape_s_ < kConfinedWindow_s || recent_.empty() ||
      time_s - recent_.front().time_s < kConfinedWindow_s - 0.5) {
    return false;
  }
  if (memory_.NewAreaSince(time_s, kConfinedWindow_s) >= kConfinedNewFloor_m2) return false;
  Vec2 mean{0.0, 0.0};
  for (const Avoided& s : recent_) mean += s.position;
  mean = mean / static_cast<double>(recent_.size());
  for (const Avoided& s : recent_) {
    if (Distance(s.position, mean) > kConfinedRadius_m) return false;
  }
  return true;
}

bool VacuumController::ObstacleAhead() const {
  using Status = RangeReading::Status;
  if (scan_.empty()) return false;
  const RangeReading& f = scan_[beams_.front];
  if (f.status == Status::kInvalid || (f.valid() && f.range_m < kFrontRightClose_m)) return true;
  for (int i : forward_beams_) {
    const RangeReading& r = scan_[i];
    if (r.status == Status::kInvalid || (r.valid() && r.range_m < kForwardClose_m)) return true;
  }
  return false;
}

WheelCommand VacuumController::Drive(double v_m_s, double omega_rad_s) {
  return WheelsFromTwist(v_m_s, omega_rad_s, robot_);
}

WheelCommand VacuumController::Command(const SensorFrame& latest) {
  odometry_.Add(latest.ticks_left, latest.ticks_right);
  const double t = latest.time_s;
  time_s_ = t;
  if (latest.has_scan()) {
    scan_ = latest.ranges;
    for (std::size_t i = 0; i < scan_.size() && i < robot_.sensors.size(); ++i) {
      if (!scan_[i].valid()) continue;
      const Pose2 odom_from_sensor = odometry_.pose() * robot_.sensors[i].robot_from_sensor;
      memory_.MarkObstacle(odom_from_sensor * Vec2{scan_[i].range_m, 0.0});
    }
  }
  const Vec2 position = odometry_.pose().translation();
  const double heading = odometry_.heading_unwrapped_rad();

  // Own memory and own path.
  if (Distance(position, last_swept_) >= kMemorySpacing_m) {
    memory_.Sweep(t, position);
    last_swept_ = position;
  }
  if (path_last_m_ < 0.0 || odometry_.distance_m() - path_last_m_ >= kPathSpacing_m) {
    path_.push_back(position);
    path_last_m_ = odometry_.distance_m();
    while (static_cast<double>(path_.size()) * kPathSpacing_m > kPathKept_m) path_.pop_front();
  }

  const bool bump_onset = latest.bumper && !was_bumped_;
  was_bumped_ = latest.bumper;
  // Driving forwards with the bumper still pressed (a back-up too short to free it, a wall
  // met at a grazing angle, a wedge) is a contact as much as a new bump: pushing on grinds
  // the body against the obstacle while the wheels report a run (generated apartment rooms 4
  // seed 100, run seed 1: 35 minutes wedged, the odometry 219 m off).
  const bool contact = def_.vacuum.react_to_held_bumper ? latest.bumper : bump_onset;
  if (bump_onset) {  // the contact is somewhere on the front half: remember its middle
    memory_.MarkObstacle(odometry_.pose() * Vec2{robot_.radius_m + 0.03, 0.0});
  }
  traps_.Observe(t, odometry_, bump_onset);
  const TrapDetector::Trap trap = traps_.trap();
  if (trap == TrapDetector::Trap::kShortCircuit) {
    // A pass carrying the robot on (long_pass_) goes round islands and out of closets; it
    // stops only when it is circling something as small as a leg.
    if (behaviour_ == Behaviour::kEdge) {
      ++counters_.circuits_closed;
      if (long_pass_ && traps_.circuit_length_m() >= kLongPassCircuit_m) {
        StartEscape(t, kConfinedRetraceFar_m);  // the walls here lead round, not out: go back out
      } else {
        EndEdge();
      }
    }
  } else if (trap != TrapDetector::Trap::kNone && behaviour_ != Behaviour::kRetrace) {
    StartEscape(t, kRetraceFar_m);
  } else if (behaviour_ != Behaviour::kRetrace && Confined(t)) {
    // Its own version of being caught: no new floor in the memory while every position of
    // the last 40 s lies within 0.9 m — a closet or a corner it keeps cleaning again.
    ++counters_.confined;
    StartEscape(t, kConfinedRetraceFar_m);
  }

  // The fill has stopped finding new floor: finish it at the next contact.
  if ((behaviour_ == Behaviour::kStraight || behaviour_ == Behaviour::kSpiral) && !fill_done_ &&
      t - fill_start_s_ > kNoNewFloorWindow_s &&
      memory_.NewAreaSince(t, kNoNewFloorWindow_s) < kNoNewFloor_m2) {
    // Drive to the nearest floor the memory shows unswept; when there is none within
    // reach, finish the fill at the next contact (a long edge pass follows).
    if (!StartSeek(false)) fill_done_ = true;
  }

  switch (behaviour_) {
    case Behaviour::kSpiral: {
      if (contact || ObstacleAhead()) {
        OnContactInFill();
        break;
      }
      const double radius = kSpiralStartRadius_m + kSpiralPitch_m * spiral_turned_rad_ / (2.0 * kPi);
      const bool near_something = !scan_.empty() && scan_[beams_.side].valid() &&
                                  scan_[beams_.side].range_m < kSpiralCloseReading_m;
      if (radius > kSpiralMaxRadius_m || near_something) {
        StartStraight();
        break;
      }
      const double v = def_.speed_m_s;
      spiral_turned_rad_ = heading - mode_start_heading_rad_;
      return Drive(v, v / radius);
    }
    case Behaviour::kStraight: {
      if (contact || ObstacleAhead()) {
        OnContactInFill();
        break;
      }
      const double run = odometry_.distance_m() - mode_start_distance_m_;
      if (frontier_run_ && run > 0.4 && memory_.NewAreaSince(t, kFrontierRunIdle_s) < kFrontierRunIdle_m2) {
        // The run from a frontier has crossed the unswept floor there: on to the next one.
        frontier_run_ = false;
        if (StartSeek(false)) break;
      }
      if (run > kSpiralAfterRun_m && t - last_spiral_time_s_ > kSpiralRest_s && !fill_done_ &&
          memory_.UnsweptFractionAlong(position, odometry_.pose().theta_rad + 0.5 * kPi, 0.2, 1.0) > 0.8 &&
          memory_.UnsweptFractionAlong(position, odometry_.pose().theta_rad, 0.2, 1.0) > 0.8) {
        if (random_.Uniform() < kSpiralProbability) {
          StartSpiral();
          break;
        }
        last_spiral_time_s_ = t;  // asked once per rest period
      }
      double omega = -kHeadingGain_1_s * (heading - straight_heading_rad_);
      if (!scan_.empty() && scan_[beams_.side].valid() && scan_[beams_.side].range_m < kSideGraze_m + 0.02) {
        straight_heading_rad_ += 0.002;  // drift the run's heading away from the grazed wall
      }
      if (bounces_left_ <= 0 && !scan_.empty() && scan_[beams_.side].valid() &&
          !NearEdgeBlock(position, kAvoidEdgeRadius_m)) {
        StartEdge(fill_done_);
        break;
      }
      return Drive(def_.speed_m_s, omega);
    }
    case Behaviour::kBackUp: {
      const double back = odometry_.distance_m() - mode_start_distance_m_;
      if (back >= back_distance_m_ || t - mode_start_time_s_ > 2.0) {
        behaviour_ = Behaviour::kTurn;
        mode_start_heading_rad_ = heading;
        mode_start_time_s_ = t;
        break;
      }
      return Drive(-kBackUpSpeed_m_s, 0.0);
    }
    case Behaviour::kTurn: {
      const double remaining = turn_rad_ - (heading - mode_start_heading_rad_);
      if (std::abs(remaining) < 0.03 || t - mode_start_time_s_ > 8.0) {
        if (after_turn_ == After::kEdge) {
          StartEdge(fill_done_);
        } else if (after_turn_ == After::kEdgeResume) {
          ResumeEdge();
        } else if (after_turn_ == After::kSeek) {
          if (!StartSeek(true)) EndSeek(false);
        } else {
          StartStraight();
        }
        break;
      }
      return Drive(0.0, std::copysign(kTurnRate_rad_s, remaining));
    }
    case Behaviour::kEdge: {
      const double along = odometry_.distance_m() - mode_start_distance_m_;
      if (contact) {
        const RangeReading side = scan_.empty() ? RangeReading{} : scan_[beams_.side];
        if (side.valid() && std::abs(side.range_m - def_.vacuum.edge_distance_m) < kWallOnRightTolerance_m) {
          // The wall is where it should be, so something stands in the edge path on the
          // blind front-left (a leg, a chair): leave the wall here, and keep later passes
          // away from the spot for a while.
          Avoid(position, /*edge_blocked=*/true);
          StartFill();
          StartBackUpAndTurn(0.08, random_.Uniform(0.5 * kPi, 0.8 * kPi), After::kStraight);
          break;
        }
        // A corner or a face the beams did not see: back up, turn left, carry on.
        StartBackUpAndTurn(0.05, random_.Uniform(0.4, 0.9), After::kEdgeResume);
        edge_length_m_ -= along;  // the pass continues where it was
        break;
      }
      if (along >= edge_length_m_ || edge_law_.state() == WallFollowLaw::State::kLost ||
          (along > 0.3 && (NearEdgeBlock(position, kAvoidEdgeRadius_m) ||
                           NearTrap(position, kAvoidTrapEdge_m)))) {
        EndEdge();
        break;
      }
      const WallFollowLaw::Twist twist = edge_law_.Step(scan_, heading);
      return Drive(twist.v_m_s, twist.omega_rad_s);
    }
    case Behaviour::kSeek: {
      // Over floor the centre drove before (free up to the odometry's drift) to the nearest
      // frontier; a bump or a close reading on the way backs off and plans again around
      // what was met (the memory now holds it), the third gives the goal up.
      if (contact || ObstacleAhead()) {
        if (++seek_contacts_ >= kSeekContacts) {
          EndSeek(false);
        } else {
          StartBackUpAndTurn(0.06, 0.0, After::kSeek);
        }
        break;
      }
      if (t > seek_deadline_s_) {
        EndSeek(false);
        break;
      }
      if (odometry_.distance_m() - seek_planned_m_ > kSeekReplan_m && !StartSeek(true)) {
        EndSeek(false);
        break;
      }
      const std::vector<Vec2>& way = seek_.waypoints;
      while (seek_next_ + 1 < way.size() && Distance(way[seek_next_], position) < kSeekLookahead_m) ++seek_next_;
      if (seek_next_ + 1 >= way.size() && Distance(way.back(), position) < kSeekArrive_m) {
        EndSeek(true);
        break;
      }
      const Vec2 to = way[seek_next_] - position;
      const double error = WrapAngle(std::atan2(to.y, to.x) - odometry_.pose().theta_rad);
      if (std::abs(error) > 0.8) return Drive(0.0, std::copysign(kTurnRate_rad_s, error));
      return Drive(def_.speed_m_s * std::cos(error), kRetraceGain_1_s * error);
    }
    case Behaviour::kRetrace: {
      // Backwards along the own path for the first stretch (no turning round in a pocket
      // or a slot), then forwards along it at cruise speed: the body retraces floor it has
      // just passed over. The bumper (front half) may touch a wall while the path bends;
      // three contacts end the escape.
      if (bump_onset) ++retrace_bumps_;
      const bool reverse = Distance(position, trap_point_) < kRetraceReverse_m;
      if (retrace_bumps_ >= 3 || t - mode_start_time_s_ > 60.0) {
        StartBackUpAndTurn(0.0, random_.Uniform(0.5 * kPi, 1.5 * kPi), After::kStraight);
        break;
      }
      // Drop waypoints already reached (and the ones near the trap).
      while (!retrace_.empty() && Distance(retrace_.back(), position) < 0.08) retrace_.pop_back();
      if (retrace_.empty() || Distance(position, trap_point_) >= retrace_from_m_) {
        StartBackUpAndTurn(0.0, random_.Uniform(0.5 * kPi, 1.5 * kPi) * (random_.Uniform() < 0.5 ? -1 : 1),
                           After::kStraight);
        break;
      }
      // Steer the rear (heading θ + π) or the front onto the next waypoint; θ̇ = ω turns
      // either the same way.
      const Vec2 to = retrace_.back() - position;
      const double facing = odometry_.pose().theta_rad + (reverse ? kPi : 0.0);
      const double error = WrapAngle(std::atan2(to.y, to.x) - facing);
      if (std::abs(error) > 0.8) return Drive(0.0, std::copysign(kTurnRate_rad_s, error));
      // Going forwards with the bumper pressed: back off until it frees, then go on.
      if (def_.vacuum.react_to_held_bumper && latest.bumper && !reverse) return Drive(-kBackUpSpeed_m_s, 0.0);
      const double speed = reverse ? -kRetraceSpeed_m_s : def_.speed_m_s;
      return Drive(speed * std::cos(error), kRetraceGain_1_s * error);
    }
  }
  // A behaviour changed this interval: hold still for it (the next call drives).
  return Drive(0.0, 0.0);
}

}  // namespace irslam::engine
