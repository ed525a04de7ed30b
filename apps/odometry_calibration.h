// Calibrates the estimator's odometry noise σ_u = a_u·|u| + b_u (SPEC §5.1) from the
// simulator's real encoder error, slip included.
//
// For every encoder interval the counts a perfect, non-slipping wheel of the nominal radius
// would have produced are recovered from the TRUE motion by inverting the motion model:
//   Δs, Δθ from consecutive true poses (Δs along θ + Δθ/2),
//   Θ_{L,R} = Δs ∓ b·Δθ/2,   u_true = Θ · C / (2π r).
// The error e = u_measured − u_true summed over windows of `window_s` is what the filter's
// model must explain; under the model its variance is v_W = Σ_{i∈W} (a_u·|u_i| + b_u)².
// (a_u, b_u) maximise Σ_W ln N(e_W; 0, v_W) over both wheels of every window. Windows, not
// single intervals: count quantisation is bounded (it telescopes) and must not be read as a
// random walk, and a wheel-radius error is a bias whose effect grows with travel, so the
// window fixes the travel (default 5 s ≈ 1 m, the usual unit of odometry error specs) over
// which the white-noise model is made to match it. Driving at several speeds separates
// a_u from b_u (at one speed |u| is constant and only a_u·|u| + b_u is identifiable).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "apps/run_loop.h"
#include "slam/robot_model.h"

namespace irslam::app {

struct CalibrationWindowError {
  double error_counts{0.0};    // Σ (u_measured − u_true) over the window, one wheel
  double sum_abs_u{0.0};       // Σ |u_i|
  double sum_u2{0.0};          // Σ u_i²
  int intervals{0};
};

// Each encoder interval's measured counts u and error e = u − u_true per wheel, gathered one
// step at a time (a run that streams its steps keeps 32 bytes of each instead of the step).
class OdometryIntervals {
 public:
  explicit OdometryIntervals(const worlds::RobotDef& robot);
  void Add(const StepRecord& s);
  // The per-wheel window errors, as OdometryWindowErrors below.
  std::vector<CalibrationWindowError> WindowErrors(double window_s, bool remove_wheel_bias) const;

 private:
  worlds::RobotDef robot_;
  double counts_per_m_;
  bool started_{false};
  Pose2 previous_;
  std::vector<std::array<double, 2>> u_, e_;
};

// The per-wheel window errors of one run. With `remove_wheel_bias` each wheel's constant
// radius error, fitted over the run, is taken out first: the white part that remains is what
// a filter estimating the radius errors (OdometryNoise::wheel_scale_sigma_rel) must model.
std::vector<CalibrationWindowError> OdometryWindowErrors(const worlds::RobotDef& robot,
                                                         const RunResult& run, double window_s,
                                                         bool remove_wheel_bias = false);

// The model's variance of a window's summed error under σ_u = a|u| + b:
//   Σ (a|u_i| + b)² = a² Σu_i² + 2ab Σ|u_i| + n b².
inline double WindowVariance(const CalibrationWindowError& w, double a, double b) {
  return a * a * w.sum_u2 + 2.0 * a * b * w.sum_abs_u + w.intervals * b * b;
}

struct OdometryCalibration {
  slam::OdometryNoise noise;
  int windows{0};
  double mean_log_likelihood{0.0};
  // Normalised error e_W²/v_W averaged over windows at the fitted noise: 1 for a model that
  // describes the error's spread.
  double mean_normalised_error{0.0};
};

// `windows` as OdometryWindowErrors gives them: (left, right) pairs. Fits a_u, b_u by
// maximum likelihood on the marginals, then the wheels' correlation ρ from the pairs.
OdometryCalibration FitOdometryNoise(const std::vector<CalibrationWindowError>& windows);

}  // namespace irslam::app
