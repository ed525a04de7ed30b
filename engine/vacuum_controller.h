// Drives like a robot vacuum: edge cleaning along walls alternated with open-floor
// patterns, and an escape when a trap or a loop is detected (the default controller of
// `irslam run`).
//
// Sensors: only what the robot has — the IR beams (the right-side pair by default, any
// layout with a side and a front-right beam), the bumper and its own encoder odometry
// (TickOdometry). It never sees ground truth or the SLAM estimate.
//
// The design follows the behaviour mix of the classic bump-and-turn vacuums (iRobot's
// multi-mode coverage: spot spiral, wall/obstacle following and bounce, with escape
// behaviours; Jones & Mass, US 6,809,490), arbitrated as one state machine:
//
//   spiral ──bump──▶ bounce runs ──N runs, or no new floor nor frontier──▶ edge pass ──▶ …
//      ▲                  │  ▲  ▲                                            │
//      └── open floor ────┘  │  └────────── turn left into the room ◀────────┘
//                            └── seek: no new floor → over driven floor to the nearest
//                                frontier, run across it (one run of the fill)
//   escape (any time a trap is detected): retrace the own path out, turn, bounce on.
//
// - Edge pass (edge cleaning): right-hand wall following with WallFollowLaw at a close
//   set distance (VacuumDef::edge_distance_m, 0.12 m: the body 12 cm from the wall). A pass
//   lasts 3–10 m of wall, or 12–25 m when the robot's own memory says the room it is in
//   gives no new floor (then the pass carries it along the walls, through doorways, into
//   the next room), and ends early when it closes a circuit (an island of furniture or a
//   small room driven round once). It ends by turning left into the room by 45°–135°.
//   Edge passes are also what SLAM wants: the right-side beams on walls a good part of the
//   time, and a wall again within a minute or two of open floor.
// - Bounce runs: straight at cruise speed until the bumper or a close front-right reading,
//   back up 4 cm, turn in place; 4–8 runs per fill. The turn is chosen among candidate
//   headings by how much unswept floor the robot's own memory (SweptFloorMemory, in
//   odometry: the floor its body swept, and the obstacles its beams and bumper met) shows
//   ahead before the first known obstacle, plus a random part, so the robot prefers new
//   floor, does not turn into a wall it has seen, and still mixes.
// - Spiral: an outward spiral (radius growing 0.30 m per turn, slightly less than the body's
//   0.34 m so the rings overlap) at the start and after a long straight run on unswept
//   floor: open floor is cleaned without overlap. It ends at a bump, at a close reading, or
//   at 1.2 m radius.
// - Frontier seeking: when the memory shows less than 0.1 m² of new floor over 20 s of
//   bouncing, the robot plans the way to the nearest frontier (SweptFloorMemory::
//   PathToFrontier: over cells its centre drove before, so free up to the odometry's drift,
//   to floor nobody swept nor sensed anything on) and pursues it, planning again every
//   1.5 m (drift, new floor, new obstacles). A bump or a close reading on the way backs off
//   and plans again round what was met; the third, or running out of time, gives the goal
//   up (not sought again for 10 minutes) and bounces on. At the goal it turns to the
//   unswept floor and runs straight across it; when the run stops finding new floor it
//   seeks the next frontier, a bump ends it as any bounce run. Each seek counts as one run of
//   the fill, so edge passes still follow every few.
// - No new floor and no frontier within 30 m of driven floor: the fill ends at the next
//   contact and a long edge pass follows.
// - Escape: TrapDetector (bump cluster, turning in place, no progress), or the memory
//   showing the robot going nowhere (under 0.15 m² of new floor in 40 s, every position
//   within 0.9 m), or a long pass driving round a circuit stops the current behaviour. The
//   robot reverses along its own recorded path (the way it came in: free by construction,
//   accurate in odometry over a few metres, and no turning round in a slot or a pocket),
//   then drives on along it forwards until it is 1.5 m (2.5 m when it was going nowhere)
//   from where it was caught, turns by a random angle and bounces on. For five minutes
//   bounce turns do not head at the place and edge passes turn away near it; an obstacle
//   met on an edge pass with the wall still on the right (a leg on the blind front-left)
//   ends the pass and keeps later passes away from it.
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include "core/random.h"
#include "engine/controller.h"
#include "engine/swept_floor_memory.h"
#include "engine/tick_odometry.h"
#include "engine/trap_detector.h"
#include "engine/wall_follow_law.h"

namespace irslam::engine {

class VacuumController : public Controller {
 public:
  // Throws std::invalid_argument when the robot has no side and front-right beam.
  VacuumController(const ControllerDef& def, const worlds::RobotDef& robot, std::uint64_t seed);
  WheelCommand Command(const SensorFrame& latest) override;

  enum class Behaviour { kSpiral, kStraight, kBackUp, kTurn, kEdge, kRetrace, kSeek };
  Behaviour behaviour() const { return behaviour_; }

  // What the robot has done so far (for tests and logs).
  struct Counters {
    int edge_passes{0};
    int long_edge_passes{0};  // started because the memory found no new floor
    int circuits_closed{0};   // edge passes ended by driving round an island or a room
    int spirals{0};
    int bounces{0};
    int escapes{0};
    int confined{0};          // escapes started because the memory found it going nowhere
    int seeks{0};             // drives over swept floor to the nearest frontier
    int seeks_reached{0};     // … that got there
  };
  const Counters& counters() const { return counters_; }
  const SweptFloorMemory& memory() const { return memory_; }

 private:
  enum class After { kStraight, kEdge, kEdgeResume, kSeek };  // what follows a back-up and turn

  void StartSpiral();
  void StartStraight();
  void StartBackUpAndTurn(double back_m, double turn_rad, After after);
  void StartEdge(bool long_pass);
  void ResumeEdge();  // after a bump on an edge pass: the same pass goes on
  void EndEdge();
  void StartFill();   // a new series of bounce runs
  void StartEscape(double time_s, double far_m);
  bool Confined(double time_s);
  // Plans the way over driven floor to the nearest frontier and drives it (false: none
  // within reach, or none tried lately). `replan`: the same seek goes on from here.
  bool StartSeek(bool replan);
  void EndSeek(bool reached);
  // The current seek's goal is not sought again for a while (GoalExcluded).
  void GiveUpSeekGoal();
  bool GoalExcluded(Vec2 goal) const;
  void OnContactInFill();
  double ChooseBounceTurn();
  // Remembers a place to keep away from: where an escape began, or (edge_blocked) where an
  // obstacle stood in an edge pass's path.
  void Avoid(Vec2 place, bool edge_blocked);
  bool NearEdgeBlock(Vec2 p, double radius_m) const;
  bool NearTrap(Vec2 p, double radius_m) const;
  bool HeadsAtAvoided(Vec2 from, double heading_rad) const;
  bool ObstacleAhead() const;
  WheelCommand Drive(double v_m_s, double omega_rad_s);

  ControllerDef def_;
  worlds::RobotDef robot_;
  RightSideBeams beams_;
  TickOdometry odometry_;
  RandomStream random_;
  WallFollowLaw edge_law_;
  TrapDetector traps_;
  SweptFloorMemory memory_;
  std::vector<RangeReading> scan_;
  std::vector<int> forward_beams_;  // beams looking within 50° of straight ahead

  Behaviour behaviour_{Behaviour::kSpiral};
  After after_turn_{After::kStraight};
  double mode_start_distance_m_{0.0};
  double mode_start_heading_rad_{0.0};
  double mode_start_time_s_{0.0};
  double back_distance_m_{0.0};
  double turn_rad_{0.0};
  double straight_heading_rad_{0.0};
  double spiral_turned_rad_{0.0};
  double last_spiral_time_s_{-1e9};
  int bounces_left_{0};
  bool fill_done_{false};       // no new floor: the next contact starts a long edge pass
  double fill_start_s_{0.0};
  double edge_length_m_{0.0};
  bool long_pass_{false};
  double time_s_{0.0};
  bool was_bumped_{false};
  Vec2 last_swept_{1e9, 1e9};

  // The own path (odometry positions every 10 cm of travel, the last 100 m) and the
  // escape's way back along it.
  std::deque<Vec2> path_;
  double path_last_m_{-1.0};
  std::vector<Vec2> retrace_;  // waypoints, next one at the back
  int retrace_bumps_{0};
  Vec2 trap_point_{};
  double retrace_from_m_{1.5};
  double last_escape_s_{-1e9};
  struct Avoided {
    double time_s;
    Vec2 position;  // odometry frame
    bool edge_blocked;
  };
  std::deque<Avoided> avoid_;
  std::deque<Avoided> recent_;  // own positions every 0.5 s over the confinement window

  // Frontier seeking: the planned way (cell centres, odometry frame), the next waypoint.
  SweptFloorMemory::FrontierPath seek_;
  std::size_t seek_next_{0};
  int seek_contacts_{0};
  double seek_deadline_s_{0.0};
  double seek_planned_m_{0.0};     // odometry distance at the latest plan
  double seek_none_s_{-1e9};       // the latest search that found no frontier
  bool frontier_run_{false};       // a straight run from a reached frontier into its floor
  std::deque<Avoided> failed_goals_;

  Counters counters_;
};

}  // namespace irslam::engine
