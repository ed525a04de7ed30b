#include "engine/wheel.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "core/angle.h"

namespace irslam::engine {

Wheel::Wheel(const WheelDef& def) : def_(def) {
  assert(def_.radius_m > 0.0 && def_.nominal_radius_m > 0.0 && def_.inertia_kg_m2 > 0.0);
}

void Wheel::Stop() {
  spin_rad_s_ = 0.0;
  reference_m_s_ = 0.0;
  integral_n_m_ = 0.0;
}

WheelForce Wheel::Step(double command_m_s, const WheelContact& contact, double dt_s) {
  const double r = def_.radius_m;
  const double tau_max = def_.torque_limit_n_m;
  const double kp = def_.kp_n_m_s_rad;

  // Setpoint ramp.
  const double max_change = def_.max_surface_accel_m_s2 * dt_s;
  reference_m_s_ += std::clamp(command_m_s - reference_m_s_, -max_change, max_change);
  const double omega_ref = reference_m_s_ / def_.nominal_radius_m;

  const double a = dt_s / def_.inertia_kg_m2;     // Δω per N·m
  const double c = dt_s / contact.mass_long_kg;   // Δv per N
  const double omega = spin_rad_s_;
  const double v = contact.v_long_m_s;

  // Wheel spin after the step for a given ground force F, with the PI controller's P term
  // implicit: ω'(1 + a·Kp) = ω + a(Kp·ω_ref + τ_I − r·F), or ω' = ω + a(±τ_max − r·F)
  // when the torque saturates. Returns ω' and the motor torque.
  auto spin_after = [&](double force_n, double* torque_n_m) {
    double w = (omega + a * (kp * omega_ref + integral_n_m_ - r * force_n)) / (1.0 + a * kp);
    double tau = kp * (omega_ref - w) + integral_n_m_;
    if (std::abs(tau) > tau_max) {
      tau = std::copysign(tau_max, tau);
      w = omega + a * (tau - r * force_n);
    }
    *torque_n_m = tau;
    return w;
  };

  // Grip: the force that makes r·ω' = v + c·F.
  double force_long = (r * (omega + a * (kp * omega_ref + integral_n_m_)) - v * (1.0 + a * kp)) /
                      (a * r * r + c * (1.0 + a * kp));
  {
    const double tau = kp * (omega_ref - (v + c * force_long) / r) + integral_n_m_;
    if (std::abs(tau) > tau_max) {
      const double tau_sat = std::copysign(tau_max, tau);
      force_long = (r * omega + a * r * tau_sat - v) / (a * r * r + c);
    }
  }
  double force_lat = -contact.v_lat_m_s * contact.mass_lat_kg / dt_s;

  // Friction circle |F| ≤ μ·N.
  WheelForce out;
  const double limit = std::max(0.0, contact.friction * contact.normal_n);
  const double demand = std::hypot(force_long, force_lat);
  if (demand > limit) {
    const double scale = demand > 0.0 ? limit / demand : 0.0;
    force_long *= scale;
    force_lat *= scale;
    out.slipping = true;
  }
  out.long_n = force_long;
  out.lat_n = force_lat;

  double tau = 0.0;
  const double omega_new = spin_after(force_long, &tau);
  // Integral with anti-windup: frozen while the motor saturates.
  if (std::abs(tau) < tau_max) {
    integral_n_m_ = std::clamp(integral_n_m_ + def_.ki_n_m_rad * (omega_ref - omega_new) * dt_s,
                               -tau_max, tau_max);
  }
  spin_rad_s_ = omega_new;
  angle_rad_ += omega_new * dt_s;
  return out;
}

std::int32_t Wheel::TakeTicks() {
  const auto total = static_cast<std::int64_t>(
      std::floor(angle_rad_ * def_.encoder_counts_per_rev / (2.0 * kPi)));
  const auto ticks = static_cast<std::int32_t>(total - counts_reported_);
  counts_reported_ = total;
  return ticks;
}

}  // namespace irslam::engine
