// Simulates one driven wheel: its motor speed controller, its own spin, its friction with
// the floor and its encoder (SPEC §4).
//
// The wheel exchanges a ground force with the body at its contact point. Per physics step
// dt the model solves, implicitly (so it is stable at 200 Hz however stiff the contact),
//
//   J (ω' − ω)/dt = τ_m − F_long·r                     wheel spin, J = wheel inertia
//   τ_m = sat_τmax(Kp (ω_ref − ω') + τ_I)               PI speed controller, torque-limited
//   m_long (v' − v)/dt = F_long                         body response at the contact point
//   F_long: the force that makes the slip ω'·r − v' zero this step (grip), saturated at μ·N
//   F_lat  = −m_lat·v_lat/dt, the force that stops lateral sliding this step, saturated too
//
// with (F_long, F_lat) kept inside the friction circle |F| ≤ μ·N. This is the infinitely
// stiff limit of a linear slip law, clamped to what brings slip to zero (a finite stiffness
// at dt = 5 ms oscillates). ω_ref = v_ref / r_nominal follows the commanded surface speed
// through a ramp of at most `max_surface_accel_m_s2`, as a motor driver's setpoint ramp
// does: above μ·g (wet floor) the wheel spins, below it (dry floor) it grips. The driver
// works in wheel rotation, so a wheel whose true radius differs from the nominal one rolls
// at (r/r_nominal)·v_ref: the classic systematic odometry error.
//
// The encoder counts the wheel's own rotation: C counts per revolution, with a fractional
// accumulator so no count is ever lost.
#pragma once

#include <cstdint>

namespace irslam::engine {

struct WheelDef {
  double radius_m{0.036};                // r: the radius the wheel really rolls on
  double nominal_radius_m{0.036};        // r the speed controller assumes (≠ r: odometry bias)
  double inertia_kg_m2{4.0e-5};          // J: wheel + gearbox reflected inertia
  double torque_limit_n_m{0.6};          // motor torque limit at the wheel shaft
  double kp_n_m_s_rad{0.1};              // speed controller P gain (τ per rad/s of error)
  double ki_n_m_rad{1.0};                // speed controller I gain (τ per rad of error)
  double max_surface_accel_m_s2{3.0};    // setpoint ramp of the motor driver
  double encoder_counts_per_rev{508.8};  // C
};

// What the floor and the body look like to the wheel during one step.
struct WheelContact {
  double v_long_m_s{0.0};   // contact-point velocity along the wheel's rolling direction
  double v_lat_m_s{0.0};    // contact-point velocity along the wheel's axle
  double normal_n{0.0};     // N: the wheel's share of the weight
  double friction{0.8};     // μ of the floor under the wheel
  double mass_long_kg{1.5}; // effective body mass seen by a longitudinal force here
  double mass_lat_kg{1.5};  // effective body mass seen by a lateral force here
};

// Ground force on the body, in the wheel frame (x rolling direction, y axle).
struct WheelForce {
  double long_n{0.0};
  double lat_n{0.0};
  bool slipping{false};  // the friction circle was saturated
};

class Wheel {
 public:
  explicit Wheel(const WheelDef& def);

  // Advances the wheel by dt_s with the commanded surface speed held and returns the ground
  // force to apply to the body at the contact point for this step.
  WheelForce Step(double command_m_s, const WheelContact& contact, double dt_s);

  // Stops the wheel and clears the controller state (encoder counts are kept).
  void Stop();

  // Encoder counts since the previous call (signed, integer, nothing lost).
  std::int32_t TakeTicks();

  double spin_rad_s() const { return spin_rad_s_; }
  double angle_rad() const { return angle_rad_; }       // total rotation since start
  double surface_speed_m_s() const { return spin_rad_s_ * def_.radius_m; }
  double reference_m_s() const { return reference_m_s_; }
  const WheelDef& def() const { return def_; }

 private:
  WheelDef def_;
  double spin_rad_s_{0.0};      // ω
  double angle_rad_{0.0};       // ∫ω dt
  double reference_m_s_{0.0};   // ramped setpoint (surface speed)
  double integral_n_m_{0.0};    // τ_I
  std::int64_t counts_reported_{0};
};

}  // namespace irslam::engine
