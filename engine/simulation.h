// Runs the robot in a world: Box2D rigid-body physics, slipping wheels, encoders, IR
// sensors and bumper, stepped one encoder interval at a time (SPEC §4).
//
// Box2D runs with zero gravity (top-down) at a fixed step. Walls and obstacles are static
// bodies built from the World (convex pieces, circles); the robot is one dynamic circle
// body driven only by its two wheels' ground forces (engine/wheel.h) and a small caster
// rolling resistance. Box2D types stay inside simulation.cc (pimpl).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "core/pose2.h"
#include "core/sensor_frame.h"
#include "core/vec2.h"
#include "engine/wheel_command.h"
#include "worlds/true_map.h"
#include "worlds/world.h"

namespace irslam::engine {

struct SimulationDef {
  double physics_rate_hz{200.0};      // Box2D step rate; a multiple of the encoder rate
  std::uint64_t seed{1};              // run seed: every random stream derives from it
  std::optional<Pose2> start;         // robot start pose; unset ⇒ World::start
  // True wheel radius = r·(1 + error), per wheel; the motor drivers and the odometry
  // assume r. A systematic odometry error (UMBmark's E_d); 0 by default: slip is the
  // error source of SPEC §4.
  double wheel_radius_error_left{0.0};
  double wheel_radius_error_right{0.0};
  double caster_rolling_coefficient{0.01};  // caster rolling resistance, F = c·N_caster
  double wall_friction{0.3};          // Box2D friction between the body and solid geometry
  int velocity_iterations{8};
  int position_iterations{3};
};

// Ground truth of one beam (evaluation and oracle only; never given to the estimator).
struct BeamTruth {
  bool hit{false};           // a ray of the fan hit something within max range
  double true_range_m{0.0};  // noise-free reading (nearest fan ray)
  Vec2 point;                // world hit point
  int true_wall{-1};         // index into TrueMap::walls, −1 if not a true-map wall
  int obstacle{-1};          // index into World::obstacles, −1 if none
  bool clutter{false};       // hit a circle obstacle (not modelled by the map)
};

struct TruthFrame {
  double time_s{0.0};
  Pose2 pose;  // true world_from_robot
  Vec2 velocity_m_s;
  double omega_rad_s{0.0};
  double wheel_angle_left_rad{0.0}, wheel_angle_right_rad{0.0};
  bool in_contact{false};        // touching solid geometry
  bool wheel_slipping{false};    // a wheel's friction circle saturated during the interval
  std::vector<BeamTruth> beams;  // filled on scan frames, same order as SensorFrame::ranges
};

class Simulation {
 public:
  // Throws std::invalid_argument when the rates do not divide (physics rate / encoder rate
  // and encoder rate / sensor rate must be whole numbers) or the robot is not physical,
  // and worlds::WorldError when the world has no closed free space around the start.
  Simulation(const worlds::World& world, const SimulationDef& def);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Advances one encoder interval (physics_rate / encoder_rate steps, 200/100 = 2 by
  // default) with the command held, and returns what the robot's sensors report.
  SensorFrame Step(const WheelCommand& command);

  // Places the robot at rest at `world_from_robot`, wheels stopped (time, counters and
  // random streams continue).
  void Reset(const Pose2& world_from_robot);

  const TruthFrame& truth() const;
  const worlds::TrueMap& true_map() const;
  const worlds::World& world() const;  // with the robot's sensors filled in
  std::int64_t physics_steps() const;
  std::int64_t frames() const;          // encoder intervals stepped
  double time_s() const;
  double distance_m() const;  // true path length
  int bumps() const;          // rising edges of the bumper

  // μ of the floor at a world point (patches override the default; the last patch wins).
  double FrictionAt(Vec2 p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace irslam::engine
