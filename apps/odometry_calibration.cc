#include "apps/odometry_calibration.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/angle.h"

namespace irslam::app {

OdometryIntervals::OdometryIntervals(const worlds::RobotDef& robot)
    : robot_(robot), counts_per_m_(robot.encoder_counts_per_rev / (2.0 * kPi * robot.wheel_radius_m)) {}

void OdometryIntervals::Add(const StepRecord& s) {
  if (!started_) {
    started_ = true;
    previous_ = s.truth;
    return;
  }
  const double dtheta = WrapAngle(s.truth.theta_rad - previous_.theta_rad);
  const double mid = previous_.theta_rad + 0.5 * dtheta;
  const double ds = (s.truth.x - previous_.x) * std::cos(mid) + (s.truth.y - previous_.y) * std::sin(mid);
  previous_ = s.truth;
  const double true_left = (ds - 0.5 * robot_.wheel_base_m * dtheta) * counts_per_m_;
  const double true_right = (ds + 0.5 * robot_.wheel_base_m * dtheta) * counts_per_m_;
  u_.push_back({static_cast<double>(s.ticks_left), static_cast<double>(s.ticks_right)});
  e_.push_back({s.ticks_left - true_left, s.ticks_right - true_right});
}

std::vector<CalibrationWindowError> OdometryWindowErrors(const worlds::RobotDef& robot,
                                                         const RunResult& run, double window_s,
                                                         bool remove_wheel_bias) {
  OdometryIntervals intervals(robot);
  for (const StepRecord& s : run.steps) intervals.Add(s);
  return intervals.WindowErrors(window_s, remove_wheel_bias);
}

std::vector<CalibrationWindowError> OdometryIntervals::WindowErrors(double window_s,
                                                                    bool remove_wheel_bias) const {
  const int per_window = std::max(1, static_cast<int>(std::lround(window_s * robot_.encoder_rate_hz)));
  const std::vector<std::array<double, 2>>& u = u_;
  std::vector<std::array<double, 2>> e = e_;
  if (remove_wheel_bias) {
    // A wheel of radius r·(1 + ε) counts u = u_true / (1 + ε) ≈ u_true·(1 − ε): e ≈ −ε u.
    // ε per wheel is the median over the run's windows of −Σe / Σu (robust to the windows
    // where the wheels slip on a wet floor or spin against a wall), and taking ε·u out
    // leaves the white part of the error.
    for (int w = 0; w < 2; ++w) {
      std::vector<double> ratios;
      double se = 0.0, su = 0.0;
      int n = 0;
      for (std::size_t i = 0; i < u.size(); ++i) {
        se += e[i][w];
        su += u[i][w];
        if (++n == per_window) {
          if (std::abs(su) > 0.5 * per_window) ratios.push_back(-se / su);
          se = su = 0.0;
          n = 0;
        }
      }
      if (ratios.empty()) continue;
      std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
      const double epsilon = ratios[ratios.size() / 2];
      for (std::size_t i = 0; i < u.size(); ++i) e[i][w] += epsilon * u[i][w];
    }
  }
  std::vector<CalibrationWindowError> out;
  CalibrationWindowError window[2];
  for (std::size_t i = 0; i < u.size(); ++i) {
    for (int w = 0; w < 2; ++w) {
      window[w].error_counts += e[i][w];
      window[w].sum_abs_u += std::abs(u[i][w]);
      window[w].sum_u2 += u[i][w] * u[i][w];
      ++window[w].intervals;
    }
    if (window[0].intervals == per_window) {
      out.push_back(window[0]);
      out.push_back(window[1]);
      window[0] = window[1] = {};
    }
  }
  return out;
}

namespace {

// Mean log-likelihood of the window errors under σ_u = a|u| + b, and the mean e²/v.
std::pair<double, double> Score(const std::vector<CalibrationWindowError>& windows, double a,
                                double b) {
  double ll = 0.0, normalised = 0.0;
  for (const CalibrationWindowError& w : windows) {
    const double v = WindowVariance(w, a, b);
    if (v <= 0.0) return {-std::numeric_limits<double>::infinity(), 0.0};
    const double e2 = w.error_counts * w.error_counts;
    ll += -0.5 * (std::log(2.0 * kPi * v) + e2 / v);
    normalised += e2 / v;
  }
  const double n = static_cast<double>(windows.size());
  return {ll / n, normalised / n};
}

}  // namespace

OdometryCalibration FitOdometryNoise(const std::vector<CalibrationWindowError>& windows) {
  OdometryCalibration best;
  best.windows = static_cast<int>(windows.size());
  best.mean_log_likelihood = -std::numeric_limits<double>::infinity();
  if (windows.empty()) return best;
  // Coarse grid on a log scale, then two rounds of local refinement.
  double a_lo = 1e-4, a_hi = 0.5, b_lo = 1e-3, b_hi = 2.0;
  for (int round = 0; round < 3; ++round) {
    constexpr int kSteps = 60;
    double best_a = best.noise.a_u, best_b = best.noise.b_u;
    for (int i = 0; i <= kSteps; ++i) {
      const double a = a_lo * std::pow(a_hi / a_lo, static_cast<double>(i) / kSteps);
      for (int j = 0; j <= kSteps; ++j) {
        const double b = b_lo * std::pow(b_hi / b_lo, static_cast<double>(j) / kSteps);
        const auto [ll, normalised] = Score(windows, a, b);
        if (ll > best.mean_log_likelihood) {
          best.mean_log_likelihood = ll;
          best.mean_normalised_error = normalised;
          best_a = a;
          best_b = b;
        }
      }
    }
    best.noise = {best_a, best_b};
    const double a_step = std::pow(a_hi / a_lo, 2.0 / kSteps);
    const double b_step = std::pow(b_hi / b_lo, 2.0 / kSteps);
    a_lo = best_a / a_step;
    a_hi = best_a * a_step;
    b_lo = best_b / b_step;
    b_hi = best_b * b_step;
  }
  // The wheels' correlation: the mean product of their normalised window errors (the
  // windows come in (left, right) pairs of one stretch of driving).
  double product = 0.0;
  int pairs = 0;
  const double a = best.noise.a_u, b = best.noise.b_u;
  for (std::size_t i = 0; i + 1 < windows.size(); i += 2) {
    const CalibrationWindowError& l = windows[i];
    const CalibrationWindowError& r = windows[i + 1];
    product += l.error_counts * r.error_counts /
               std::sqrt(WindowVariance(l, a, b) * WindowVariance(r, a, b));
    ++pairs;
  }
  if (pairs > 0) best.noise.correlation = std::clamp(product / pairs, -0.99, 0.99);
  return best;
}

}  // namespace irslam::app
