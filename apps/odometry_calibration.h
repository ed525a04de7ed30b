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
  double sum_u{0.0};           // Σ u_i, signed (FitWheelBaseScale)
  double sum_u2{0.0};          // Σ u_i²
  int intervals{0};
  // The turning part of each interval, t_i = |u_R − u_L| / 2 (a pivot in place: t = |u|),
  // for the per-turn term c_u of σ_u = a_u|u| + c_u t + b_u.
  double sum_turn{0.0};        // Σ t_i
  double sum_turn2{0.0};       // Σ t_i²
  double sum_abs_u_turn{0.0};  // Σ |u_i| t_i
  // The pair's cross terms (the same in its left and right entries), s_i = sgn(u_L u_R):
  // E[e_L e_R] = ρ Σ s_i σ_L σ_R (slam/motion_model.h: the wheels' errors correlate along
  // each wheel's own direction of rotation, so a pivot's correlation is −ρ).
  double pair_uu{0.0};         // Σ s |u_L||u_R|
  double pair_ut{0.0};         // Σ s t (|u_L| + |u_R|)
  double pair_u{0.0};          // Σ s (|u_L| + |u_R|)
  double pair_t2{0.0};         // Σ s t²
  double pair_t{0.0};          // Σ s t
  double pair_n{0.0};          // Σ s
};

// Adds one encoder interval (measured counts u, errors e = u − u_true, per wheel) to a
// (left, right) pair of windows: the sums WindowVariance and WindowCrossVariance need, with
// t and s as the motion model defines them (slam::TurningCounts, slam::WheelRotationSign).
void AddInterval(CalibrationWindowError& left, CalibrationWindowError& right, double u_left,
                 double u_right, double e_left, double e_right);

// One contact episode (consecutive intervals with the bumper pressed): per wheel the summed
// count error E, U = Σ |u| and S = Σ u — what the contact slip model describes
// (slam/contact_slip.h): E ~ N(0, σ_s² [[U_L², ρ S_L S_R], [ρ S_L S_R, U_R²]]).
struct ContactEpisodeError {
  std::array<double, 2> error_counts{}, sum_abs_u{}, sum_u{};
  int intervals{0};
};

// Each encoder interval's measured counts u and error e = u − u_true per wheel, gathered one
// step at a time (a run that streams its steps keeps 32 bytes of each instead of the step).
// With `skip_contact` the intervals with the bumper pressed are left out: for a filter that
// models contact slip (OdometryNoise::contact_slip_sigma_rel) those are its business, not the
// white noise's.
class OdometryIntervals {
 public:
  // The true counts u_true are recovered with the wheel base robot.wheel_base_m·wheel_base_scale
  // (1: the nominal one; FitWheelBaseScale measures the effective one).
  explicit OdometryIntervals(const worlds::RobotDef& robot, bool skip_contact = false,
                             double wheel_base_scale = 1.0);
  void Add(const StepRecord& s);
  // The per-wheel window errors, as OdometryWindowErrors below.
  std::vector<CalibrationWindowError> WindowErrors(double window_s, bool remove_wheel_bias) const;
  // The run's contact episodes (none with skip_contact: they are not kept).
  std::vector<ContactEpisodeError> ContactEpisodes() const;

 private:
  worlds::RobotDef robot_;
  double counts_per_m_;
  bool skip_contact_{false};
  bool started_{false};
  Pose2 previous_;
  std::vector<std::array<double, 2>> u_, e_;
  std::vector<char> pressed_;  // per interval: the bumper was pressed
};

struct ContactSlipFit {
  double sigma_rel{0.0};    // σ_s
  double correlation{0.0};  // ρ
  int episodes{0};          // used (both wheels over min_counts)
};

// σ_s² = the mean of E²/U² over both wheels of the episodes (the model's maximum likelihood,
// the white noise left out), ρ by least squares through the origin of z_L z_R = ρ c with
// z = E / (σ_s U) and c = S_L S_R / (U_L U_R) (E[z_L z_R] = ρ c under the model; c = −1 for a
// pivot). Episodes with U < min_counts on a wheel are left out: there the count quantisation
// and the white noise are a large part of E.
ContactSlipFit FitContactSlip(const std::vector<ContactEpisodeError>& episodes, double min_counts = 20.0);

// The per-wheel window errors of one run. With `remove_wheel_bias` each wheel's constant
// radius error, fitted over the run, is taken out first: the white part that remains is what
// a filter estimating the radius errors (OdometryNoise::wheel_scale_sigma_rel) must model.
std::vector<CalibrationWindowError> OdometryWindowErrors(const worlds::RobotDef& robot,
                                                         const RunResult& run, double window_s,
                                                         bool remove_wheel_bias = false);

// The effective wheel base over the one the windows' true counts were recovered with: a robot
// whose body turns by s·Δθ_counted (the caster's rolling resistance holds the turn back,
// s < 1) has the effective wheel base b/s. Each (left, right) pair with D = Σu_R − Σu_L and
// E = e_R − e_L gives E / D = 1 − s + noise (its count quantisation, a few counts over D); the
// fit is their median weighted by D² (least squares' weights, but a wet floor's few sliding
// windows cannot pull it), over the pairs turning by at least `min_turn_counts`. With the
// radius errors in the windows each run's (ε_L + ε_R)/2 is in s too, and a controller that
// turns mostly one way also mixes in (ε_L − ε_R): calibrate with ideal wheels
// (--wheel-tolerance 0). Returns 1/s; 1 without turning windows.
double FitWheelBaseScale(const std::vector<CalibrationWindowError>& windows,
                         double min_turn_counts = 200.0);

// The model's variance of a window's summed error under σ_u = a|u| + c t + b:
//   Σ (a|u_i| + c t_i + b)² = a² Σu² + c² Σt² + n b² + 2ac Σ|u|t + 2ab Σ|u| + 2bc Σt.
inline double WindowVariance(const CalibrationWindowError& w, double a, double b, double c = 0.0) {
  return a * a * w.sum_u2 + c * c * w.sum_turn2 + w.intervals * b * b + 2.0 * a * c * w.sum_abs_u_turn +
         2.0 * a * b * w.sum_abs_u + 2.0 * b * c * w.sum_turn;
}
// Σ s_i σ_L σ_R over a pair's window: the window errors' covariance is ρ times this.
inline double WindowCrossVariance(const CalibrationWindowError& w, double a, double b, double c = 0.0) {
  return a * a * w.pair_uu + a * c * w.pair_ut + a * b * w.pair_u + c * c * w.pair_t2 +
         2.0 * b * c * w.pair_t + b * b * w.pair_n;
}

struct OdometryCalibration {
  slam::OdometryNoise noise;
  int windows{0};
  double mean_log_likelihood{0.0};
  // Normalised error e_W²/v_W averaged over windows at the fitted noise: 1 for a model that
  // describes the error's spread.
  double mean_normalised_error{0.0};
};

// `windows` as OdometryWindowErrors gives them: (left, right) pairs. Fits a_u, b_u (and,
// with `fit_turn`, the per-turn c_u) by maximum likelihood on the marginals, then the
// wheels' correlation ρ from the pairs.
OdometryCalibration FitOdometryNoise(const std::vector<CalibrationWindowError>& windows,
                                     bool fit_turn = false);

}  // namespace irslam::app
