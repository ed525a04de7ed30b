#include "apps/odometry_calibration.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/angle.h"
#include "slam/motion_model.h"

namespace irslam::app {

OdometryIntervals::OdometryIntervals(const worlds::RobotDef& robot, bool skip_contact,
                                     double wheel_base_scale)
    : robot_(robot),
      counts_per_m_(robot.encoder_counts_per_rev / (2.0 * kPi * robot.wheel_radius_m)),
      skip_contact_(skip_contact) {
  robot_.wheel_base_m *= wheel_base_scale;
}

void OdometryIntervals::Add(const StepRecord& s) {
  if (!started_ || (skip_contact_ && s.bumper)) {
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
  pressed_.push_back(s.bumper ? 1 : 0);
}

std::vector<ContactEpisodeError> OdometryIntervals::ContactEpisodes() const {
  std::vector<ContactEpisodeError> out;
  bool open = false;
  for (std::size_t i = 0; i < u_.size(); ++i) {
    if (!pressed_[i]) {
      open = false;
      continue;
    }
    if (!open) out.emplace_back();
    open = true;
    ContactEpisodeError& ep = out.back();
    for (int w = 0; w < 2; ++w) {
      ep.error_counts[w] += e_[i][w];
      ep.sum_abs_u[w] += std::abs(u_[i][w]);
      ep.sum_u[w] += u_[i][w];
    }
    ++ep.intervals;
  }
  return out;
}

ContactSlipFit FitContactSlip(const std::vector<ContactEpisodeError>& episodes, double min_counts) {
  ContactSlipFit fit;
  double sum_ratio2 = 0.0;
  for (const ContactEpisodeError& ep : episodes) {
    if (ep.sum_abs_u[0] < min_counts || ep.sum_abs_u[1] < min_counts) continue;
    for (int w = 0; w < 2; ++w) {
      const double ratio = ep.error_counts[w] / ep.sum_abs_u[w];
      sum_ratio2 += ratio * ratio;
    }
    ++fit.episodes;
  }
  if (fit.episodes == 0) return fit;
  fit.sigma_rel = std::sqrt(sum_ratio2 / (2.0 * fit.episodes));
  if (fit.sigma_rel <= 0.0) return fit;
  double zc = 0.0, cc = 0.0;
  for (const ContactEpisodeError& ep : episodes) {
    if (ep.sum_abs_u[0] < min_counts || ep.sum_abs_u[1] < min_counts) continue;
    const double zl = ep.error_counts[0] / (fit.sigma_rel * ep.sum_abs_u[0]);
    const double zr = ep.error_counts[1] / (fit.sigma_rel * ep.sum_abs_u[1]);
    const double c = ep.sum_u[0] * ep.sum_u[1] / (ep.sum_abs_u[0] * ep.sum_abs_u[1]);
    zc += zl * zr * c;
    cc += c * c;
  }
  if (cc > 0.0) fit.correlation = std::clamp(zc / cc, -1.0, 1.0);
  return fit;
}

std::vector<CalibrationWindowError> OdometryWindowErrors(const worlds::RobotDef& robot,
                                                         const RunResult& run, double window_s,
                                                         bool remove_wheel_bias) {
  OdometryIntervals intervals(robot);
  for (const StepRecord& s : run.steps) intervals.Add(s);
  return intervals.WindowErrors(window_s, remove_wheel_bias);
}

void AddInterval(CalibrationWindowError& left, CalibrationWindowError& right, double u_left,
                 double u_right, double e_left, double e_right) {
  const double turn = slam::TurningCounts(u_left, u_right);
  const double sign = slam::WheelRotationSign(u_left, u_right);
  const double ul = std::abs(u_left), ur = std::abs(u_right);
  for (int w = 0; w < 2; ++w) {
    CalibrationWindowError& x = w == 0 ? left : right;
    const double u = w == 0 ? ul : ur;
    x.error_counts += w == 0 ? e_left : e_right;
    x.sum_abs_u += u;
    x.sum_u += w == 0 ? u_left : u_right;
    x.sum_u2 += u * u;
    x.sum_turn += turn;
    x.sum_turn2 += turn * turn;
    x.sum_abs_u_turn += u * turn;
    x.pair_uu += sign * ul * ur;
    x.pair_ut += sign * turn * (ul + ur);
    x.pair_u += sign * (ul + ur);
    x.pair_t2 += sign * turn * turn;
    x.pair_t += sign * turn;
    x.pair_n += sign;
    ++x.intervals;
  }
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
    AddInterval(window[0], window[1], u[i][0], u[i][1], e[i][0], e[i][1]);
    if (window[0].intervals == per_window) {
      out.push_back(window[0]);
      out.push_back(window[1]);
      window[0] = window[1] = {};
    }
  }
  return out;
}

double FitWheelBaseScale(const std::vector<CalibrationWindowError>& windows, double min_turn_counts) {
  std::vector<std::pair<double, double>> ratios;  // (E / D, D²)
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < windows.size(); i += 2) {
    const double d = windows[i + 1].sum_u - windows[i].sum_u;
    if (!(std::abs(d) >= min_turn_counts)) continue;
    ratios.emplace_back((windows[i + 1].error_counts - windows[i].error_counts) / d, d * d);
    total += d * d;
  }
  if (ratios.empty()) return 1.0;
  std::sort(ratios.begin(), ratios.end());
  double cumulative = 0.0;
  for (const auto& [ratio, weight] : ratios) {
    cumulative += weight;
    if (cumulative >= 0.5 * total) return 1.0 / (1.0 - ratio);
  }
  return 1.0 / (1.0 - ratios.back().first);
}

namespace {

// Mean log-likelihood of the window errors under σ_u = a|u| + c t + b, and the mean e²/v.
std::pair<double, double> Score(const std::vector<CalibrationWindowError>& windows, double a,
                                double b, double c) {
  double ll = 0.0, normalised = 0.0;
  for (const CalibrationWindowError& w : windows) {
    const double v = WindowVariance(w, a, b, c);
    if (v <= 0.0) return {-std::numeric_limits<double>::infinity(), 0.0};
    const double e2 = w.error_counts * w.error_counts;
    ll += -0.5 * (std::log(2.0 * kPi * v) + e2 / v);
    normalised += e2 / v;
  }
  const double n = static_cast<double>(windows.size());
  return {ll / n, normalised / n};
}

}  // namespace

OdometryCalibration FitOdometryNoise(const std::vector<CalibrationWindowError>& windows,
                                     bool fit_turn) {
  OdometryCalibration best;
  best.windows = static_cast<int>(windows.size());
  best.mean_log_likelihood = -std::numeric_limits<double>::infinity();
  if (windows.empty()) return best;
  // Coarse grid on a log scale, then rounds of local refinement. With the per-turn term the
  // grid is three-dimensional (c_u's lowest grid value stands for "none"), coarser per axis
  // and refined more often.
  const int steps = fit_turn ? 24 : 60;
  const int rounds = fit_turn ? 5 : 3;
  double a_lo = 1e-4, a_hi = 0.5, b_lo = 1e-3, b_hi = 2.0, c_lo = 1e-4, c_hi = 0.5;
  double best_a = best.noise.a_u, best_b = best.noise.b_u, best_c = 0.0;
  for (int round = 0; round < rounds; ++round) {
    const int c_steps = fit_turn ? steps : 0;
    for (int i = 0; i <= steps; ++i) {
      const double a = a_lo * std::pow(a_hi / a_lo, static_cast<double>(i) / steps);
      for (int j = 0; j <= steps; ++j) {
        const double b = b_lo * std::pow(b_hi / b_lo, static_cast<double>(j) / steps);
        for (int k = 0; k <= c_steps; ++k) {
          const double c = fit_turn ? c_lo * std::pow(c_hi / c_lo, static_cast<double>(k) / steps) : 0.0;
          const auto [ll, normalised] = Score(windows, a, b, c);
          if (ll > best.mean_log_likelihood) {
            best.mean_log_likelihood = ll;
            best.mean_normalised_error = normalised;
            best_a = a;
            best_b = b;
            best_c = c;
          }
        }
      }
    }
    const double a_step = std::pow(a_hi / a_lo, 2.0 / steps);
    const double b_step = std::pow(b_hi / b_lo, 2.0 / steps);
    const double c_step = std::pow(c_hi / c_lo, 2.0 / steps);
    a_lo = best_a / a_step;
    a_hi = best_a * a_step;
    b_lo = best_b / b_step;
    b_hi = best_b * b_step;
    c_lo = best_c / c_step;
    c_hi = best_c * c_step;
  }
  best.noise.a_u = best_a;
  best.noise.b_u = best_b;
  best.noise.c_u = best_c;
  // The wheels' correlation ρ: E[e_L e_R] = ρ Σ s σ_L σ_R over a pair's window (s the sign of
  // u_L u_R), estimated as Σ e_L e_R / √(v_L v_R) over Σ C / √(v_L v_R) — for driving straight
  // (C = √(v_L v_R)) the mean product of the normalised window errors.
  double product = 0.0, expected = 0.0;
  const double a = best_a, b = best_b, c = best_c;
  for (std::size_t i = 0; i + 1 < windows.size(); i += 2) {
    const CalibrationWindowError& l = windows[i];
    const CalibrationWindowError& r = windows[i + 1];
    const double scale = std::sqrt(WindowVariance(l, a, b, c) * WindowVariance(r, a, b, c));
    product += l.error_counts * r.error_counts / scale;
    expected += WindowCrossVariance(l, a, b, c) / scale;
  }
  if (expected > 0.0) best.noise.correlation = std::clamp(product / expected, -0.99, 0.99);
  return best;
}

}  // namespace irslam::app
