#include "slam/odometry_calibration.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/angle.h"

namespace irslam::slam {

namespace {

struct Window {
  double error{0.0};  // E_w
  double s1{0.0};     // Σ|u|
  double s2{0.0};     // Σu²
  double n{0.0};      // W
};

double NegativeLogLikelihood(const std::vector<Window>& windows, double a, double b) {
  double nll = 0.0;
  for (const Window& w : windows) {
    const double v = a * a * w.s2 + 2.0 * a * b * w.s1 + b * b * w.n;
    nll += w.error * w.error / v + std::log(v);
  }
  return 0.5 * nll;
}

}  // namespace

OdometryCalibration CalibrateOdometryNoise(std::span<const Pose2> true_poses,
                                           std::span<const std::int32_t> ticks_left,
                                           std::span<const std::int32_t> ticks_right,
                                           const RobotModel& robot, int window_intervals) {
  const std::size_t n = ticks_left.size();
  if (ticks_right.size() != n || true_poses.size() != n + 1) {
    throw std::invalid_argument(
        "CalibrateOdometryNoise: expected one more true pose than tick pairs, got " +
        std::to_string(true_poses.size()) + " poses, " + std::to_string(n) + " and " +
        std::to_string(ticks_right.size()) + " ticks");
  }
  if (window_intervals < 1) {
    throw std::invalid_argument("CalibrateOdometryNoise: window must be ≥ 1 interval");
  }
  const double k = robot.metres_per_count();
  const double half_base = 0.5 * robot.wheel_base_m;
  std::vector<Window> windows;
  Window left, right;
  double error_sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Pose2& p0 = true_poses[i];
    const Pose2& p1 = true_poses[i + 1];
    const double dtheta = WrapAngle(p1.theta_rad - p0.theta_rad);
    const double a = p0.theta_rad + 0.5 * dtheta;
    const double ds = (p1.x - p0.x) * std::cos(a) + (p1.y - p0.y) * std::sin(a);
    const double true_left = (ds - dtheta * half_base) / k;
    const double true_right = (ds + dtheta * half_base) / k;
    const auto add = [](Window& w, double truth, std::int32_t ticks) {
      w.error += truth - ticks;
      w.s1 += std::abs(ticks);
      w.s2 += static_cast<double>(ticks) * ticks;
      w.n += 1.0;
    };
    add(left, true_left, ticks_left[i]);
    add(right, true_right, ticks_right[i]);
    if (static_cast<int>(left.n) == window_intervals) {
      windows.push_back(left);
      windows.push_back(right);
      error_sum += left.error + right.error;
      left = right = Window{};
    }
  }
  if (windows.size() < 8) {
    throw std::invalid_argument("CalibrateOdometryNoise: needs at least 4 windows of " +
                                std::to_string(window_intervals) + " intervals, got " +
                                std::to_string(windows.size() / 2));
  }
  // Log grid over a ∈ [1e-5, 1], b ∈ [1e-4, 10] counts, then halve the step around the best.
  double best_a = 0.01, best_b = 0.01;
  double best = std::numeric_limits<double>::infinity();
  for (double la = -5.0; la <= 0.0; la += 0.25) {
    for (double lb = -4.0; lb <= 1.0; lb += 0.25) {
      const double v = NegativeLogLikelihood(windows, std::pow(10.0, la), std::pow(10.0, lb));
      if (v < best) {
        best = v;
        best_a = la;
        best_b = lb;
      }
    }
  }
  for (double step = 0.125; step > 1e-4; step *= 0.5) {
    bool moved = true;
    while (moved) {
      moved = false;
      for (auto [da, db] : {std::pair{step, 0.0}, {-step, 0.0}, {0.0, step}, {0.0, -step}}) {
        const double v = NegativeLogLikelihood(windows, std::pow(10.0, best_a + da),
                                               std::pow(10.0, best_b + db));
        if (v < best) {
          best = v;
          best_a += da;
          best_b += db;
          moved = true;
        }
      }
    }
  }
  OdometryCalibration out;
  out.noise = {std::pow(10.0, best_a), std::pow(10.0, best_b)};
  out.windows = static_cast<int>(windows.size());
  out.mean_error_counts = error_sum / windows.size();
  return out;
}

}  // namespace irslam::slam
