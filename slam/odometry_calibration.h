// Calibrates the odometric noise model σ_u = a_u·|u| + b_u (SPEC §5.1) from a logged run:
// true poses (from the simulator) next to the encoder counts the robot reported.
//
// Per interval i the true wheel counts follow from the true motion by inverting the model:
//   Δθ = wrap(θ_{i+1} − θ_i),  a = θ_i + Δθ/2,  Δs = (x_{i+1} − x_i) cos a + (y_{i+1} − y_i) sin a
//   ũ_L = (Δs − Δθ b/2)/k,  ũ_R = (Δs + Δθ b/2)/k,  k = 2πr/C;   e_i = ũ − u_i  (per wheel).
// Errors are summed over windows of W intervals (quantisation of the counts telescopes in a
// sum, so it does not masquerade as accumulating noise when W ≫ 1); under the model
//   E_w = Σ_{i∈w} e_i ~ N(0, V_w),  V_w = Σ_{i∈w} (a_u |u_i| + b_u)²,
// and (a_u, b_u) maximise Σ_w −½(E_w²/V_w + ln V_w) over both wheels (log grid, then refine).
#pragma once

#include <cstdint>
#include <span>

#include "core/pose2.h"
#include "slam/robot_model.h"

namespace irslam::slam {

struct OdometryCalibration {
  OdometryNoise noise;
  int windows{0};               // window sums used (both wheels counted)
  double mean_error_counts{0};  // mean window error: a systematic drift the model ignores
};

// true_poses has one more entry than the tick lists (the pose before the first interval).
// Throws std::invalid_argument for mismatched sizes, window < 1 or fewer than 4 windows.
OdometryCalibration CalibrateOdometryNoise(std::span<const Pose2> true_poses,
                                           std::span<const std::int32_t> ticks_left,
                                           std::span<const std::int32_t> ticks_right,
                                           const RobotModel& robot, int window_intervals = 100);

}  // namespace irslam::slam
