// The estimator's odometry noise describes the simulator's real encoder error (issue 3):
// re-deriving it from a short seeded simulation lands near the constants the estimators use.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "apps/odometry_calibration.h"
#include "core/angle.h"
#include "slam/motion_model.h"
#include "core/random.h"
#include "worlds/world_loader.h"

namespace irslam::app {
namespace {

TEST(OdometryCalibrationTest, FitRecoversKnownNoiseFromSyntheticWindows) {
  // Windows whose errors are drawn from σ_u = 0.02·|u| + 0.1 per interval, each window at its
  // own speed (as the calibration drives at several): the fit must find those numbers back.
  RandomStream rng(3, "calibration");
  std::vector<CalibrationWindowError> windows;
  for (int w = 0; w < 4000; ++w) {
    CalibrationWindowError e;
    const double speed_counts = 1.0 + 9.0 * rng.Uniform();
    for (int i = 0; i < 100; ++i) {
      const double u = speed_counts;
      e.error_counts += rng.Gaussian(0.0, 0.02 * u + 0.1);
      e.sum_abs_u += u;
      e.sum_u2 += u * u;
      ++e.intervals;
    }
    windows.push_back(e);
  }
  const OdometryCalibration cal = FitOdometryNoise(windows);
  EXPECT_NEAR(cal.noise.a_u, 0.02, 0.004);
  EXPECT_NEAR(cal.noise.b_u, 0.1, 0.03);
  EXPECT_NEAR(cal.mean_normalised_error, 1.0, 0.05);
}

// Steps of a robot whose body turns by Δθ = (Θ_R − Θ_L)/b_true with b_true = 1.0007·b while
// its wheels report floors of their angles in counts: 60 s each of a left arc, a pivot, a
// right arc and a straight run, twice, at the encoder rate.
std::vector<StepRecord> WideTrackSteps(const worlds::RobotDef& robot, double true_base_m) {
  const double counts_per_m = robot.encoder_counts_per_rev / (2.0 * kPi * robot.wheel_radius_m);
  const double dt = 1.0 / robot.encoder_rate_hz;
  std::vector<StepRecord> steps;
  Pose2 pose{1.0, 2.0, 0.3};
  double angle_left = 0.0, angle_right = 0.0;  // wheel angles in counts
  long counted_left = 0, counted_right = 0;
  for (int i = 0; i <= 48000; ++i) {
    if (i > 0) {
      const int phase = ((i - 1) / 6000) % 4;  // arc left, pivot, arc right, straight
      const double v_left = phase == 0 ? 0.10 : phase == 1 ? -0.12 : phase == 2 ? 0.20 : 0.18;
      const double v_right = phase == 0 ? 0.20 : phase == 1 ? 0.12 : phase == 2 ? 0.10 : 0.18;
      const double ds = 0.5 * (v_left + v_right) * dt;
      const double dtheta = (v_right - v_left) * dt / true_base_m;
      pose.x += ds * std::cos(pose.theta_rad + 0.5 * dtheta);
      pose.y += ds * std::sin(pose.theta_rad + 0.5 * dtheta);
      pose.theta_rad += dtheta;
      angle_left += v_left * dt * counts_per_m;
      angle_right += v_right * dt * counts_per_m;
    }
    StepRecord s;
    s.time_s = i * dt;
    s.truth = pose;
    const long floor_left = static_cast<long>(std::floor(angle_left));
    const long floor_right = static_cast<long>(std::floor(angle_right));
    s.ticks_left = static_cast<std::int32_t>(floor_left - counted_left);
    s.ticks_right = static_cast<std::int32_t>(floor_right - counted_right);
    counted_left = floor_left;
    counted_right = floor_right;
    steps.push_back(s);
  }
  return steps;
}

TEST(OdometryCalibrationTest, WheelBaseFitFindsTheTrackTheBodyTurnsWith) {
  // The body turns as if its wheels were 1.0007 b apart: recovered with the nominal b the fit
  // must print 1.0007 (only the windows' count quantisation, a few counts against thousands,
  // is between them); recovered with that wheel base it must find nothing left (1) and the
  // windows' turning error must be gone.
  const worlds::RobotDef robot;
  const double scale = 1.0007;
  const std::vector<StepRecord> steps = WideTrackSteps(robot, scale * robot.wheel_base_m);
  auto windows = [&](double assumed) {
    OdometryIntervals intervals(robot, false, assumed);
    for (const StepRecord& s : steps) intervals.Add(s);
    return intervals.WindowErrors(60.0, false);  // one motion per window
  };
  const auto nominal = windows(1.0);
  const auto matched = windows(scale);
  ASSERT_EQ(nominal.size(), 16u);
  // Each wheel's window error holds its quantisation, less than a count, so a pair's
  // E = e_R − e_L is off by less than 2 and its ratio E / D by less than 2 / |D|: the fit, one
  // of the turning pairs' ratios, is off by less than the largest of those.
  double bound = 0.0;
  for (std::size_t i = 0; i + 1 < nominal.size(); i += 2) {
    const double d = nominal[i + 1].sum_u - nominal[i].sum_u;
    if (std::abs(d) >= 200.0) bound = std::max(bound, 2.0 / std::abs(d));
  }
  ASSERT_LT(bound, 2e-4);  // the fit can tell 1.0007 from 1
  EXPECT_NEAR(FitWheelBaseScale(nominal), scale, bound);
  EXPECT_NEAR(FitWheelBaseScale(matched), 1.0, bound);
  double worst_nominal = 0.0, worst_matched = 0.0;
  for (std::size_t i = 0; i < nominal.size(); ++i) {
    worst_nominal = std::max(worst_nominal, std::abs(nominal[i].error_counts));
    worst_matched = std::max(worst_matched, std::abs(matched[i].error_counts));
  }
  // A pivot window turns each wheel by ~16 000 counts: 0.07 % of that is ~11 counts of error
  // per wheel from the track alone; what is left is the quantisation (< 1).
  EXPECT_GT(worst_nominal, worst_matched);
  EXPECT_LT(worst_matched, 1.0 + 1e-6);
}

TEST(OdometryCalibrationTest, WheelBaseFitIsTheTurningPairsWeightedMedian) {
  // Four (left, right) pairs, D = Σu_R − Σu_L and E = e_R − e_L:
  //   D = 1000, E = 0.5 (ratio 5e-4, weight 1e6); D = −2000, E = −1.2 (6e-4, 4e6);
  //   D = 1500, E = 15 (0.01, a sliding window, 2.25e6); D = 100, E = 5 (turns too little: out).
  // Sorted by ratio the weights are 1e6, 4e6, 2.25e6 of 7.25e6: half is reached at 6e-4, so
  // s = 1 − 6e-4 and the fit returns 1 / s (least squares over the three: 1 − s = 0.0035).
  std::vector<CalibrationWindowError> w(8);
  auto pair = [&](int i, double d, double e) {
    w[2 * i].sum_u = 40.0;
    w[2 * i + 1].sum_u = 40.0 + d;
    w[2 * i].error_counts = -0.25 * e;
    w[2 * i + 1].error_counts = 0.75 * e;
  };
  pair(0, 1000.0, 0.5);
  pair(1, -2000.0, -1.2);
  pair(2, 1500.0, 15.0);
  pair(3, 100.0, 5.0);
  EXPECT_NEAR(FitWheelBaseScale(w), 1.0 / (1.0 - 6e-4), 1e-12);
  EXPECT_EQ(FitWheelBaseScale({}), 1.0);
}

// Dead reckoning's heading error per radian turned, from the truth: the slope through the
// origin of each 5 s window's change of (θ_dr − θ_true) against its turn, over the windows
// without contact (a bump turns the body by what no wheel base describes).
double HeadingErrorPerRadianTurned(const RunResult& run) {
  double et = 0.0, tt = 0.0;
  const std::size_t per_window = 500;
  for (std::size_t start = 1; start + per_window < run.steps.size(); start += per_window) {
    double error = 0.0, turn = 0.0;
    bool contact = false;
    for (std::size_t i = start; i < start + per_window; ++i) {
      const StepRecord& a = run.steps[i - 1];
      const StepRecord& b = run.steps[i];
      const double dr = WrapAngle(b.dead_reckoning.theta_rad - a.dead_reckoning.theta_rad);
      error += dr - WrapAngle(b.truth.theta_rad - a.truth.theta_rad);
      turn += dr;
      contact = contact || b.bumper;
    }
    if (contact) continue;
    et += error * turn;
    tt += turn * turn;
  }
  return tt > 0.0 ? et / tt : 0.0;
}

TEST(OdometryCalibrationTest, CalibratedWheelBaseTakesTheTurningBiasOutOfDeadReckoning) {
  // Ideal wheels, so that only the wheel base can turn dead reckoning's heading in
  // proportion to the turn: with SPEC's b the counts turn the body about 0.06 % more than the
  // truth does; the calibrated wheel base (fitted on other seeds, README "The effective wheel
  // base") must take that out — on average over worlds (one of them not in the calibration)
  // and both controllers, and at least halve it in each, where the world's own effective
  // wheel base differs by up to ±0.02 % (1.0005–1.0010).
  double nominal_mean = 0.0, calibrated_mean = 0.0;
  int cases = 0;
  for (const char* name : {"l_room.json", "two_rooms.json", "apartments/r2v_07285a69_1k.json"}) {
    const worlds::World world = worlds::LoadWorld(std::string(IRSLAM_SOURCE_DIR) + "/worlds/" + name);
    for (const char* controller : {"vacuum", "wall-follow"}) {
      double nominal = 0.0, calibrated = 0.0;
      for (std::uint64_t seed = 200; seed < 203; ++seed) {
        RunConfig config;
        config.seed = seed;
        config.duration_s = 120.0;
        config.controller.kind = controller;
        config.wheel_radius_tolerance_rel = 0.0;
        config.wheel_base_scale = 1.0;
        nominal += HeadingErrorPerRadianTurned(app::Run(world, config)) / 3.0;
        config.wheel_base_scale = kCalibratedWheelBaseScale;
        calibrated += HeadingErrorPerRadianTurned(app::Run(world, config)) / 3.0;
      }
      SCOPED_TRACE(std::string(name) + ", " + controller);
      EXPECT_GT(nominal, 3.5e-4);
      EXPECT_LT(std::abs(calibrated), 0.5 * nominal);
      nominal_mean += nominal;
      calibrated_mean += calibrated;
      ++cases;
    }
  }
  nominal_mean /= cases;
  calibrated_mean /= cases;
  EXPECT_GT(nominal_mean, 4e-4);
  EXPECT_LT(std::abs(calibrated_mean), 1e-4);
}

TEST(OdometryCalibrationTest, ShippedConstantsDescribeTheSimulatorsError) {
  // The same procedure as `irslam calibrate-odometry` on other seeds: the normalised window
  // error e²/v at the shipped constants must be near 1 (the χ²₁ mean), i.e. the constants
  // neither hide nor exaggerate the simulator's odometry error. The wheel-radius bias is
  // drawn once per run, so runs (not windows) are the independent samples: 60 runs × 2
  // wheels give a standard error of about √(2/120) ≈ 0.13 on the mean; the band is ±3 of it.
  std::vector<CalibrationWindowError> windows;
  for (const char* name : {"rectangle.json", "wet_patch.json", "furniture_room.json"}) {
    const worlds::World world = worlds::LoadWorld(std::string(IRSLAM_SOURCE_DIR) + "/worlds/" + name);
    for (std::uint64_t seed = 100; seed < 120; ++seed) {
      RunConfig config;
      config.seed = seed;
      config.duration_s = 60.0;
      config.controller.speed_m_s = 0.1 + 0.1 * static_cast<double>(seed % 3);  // 0.1, 0.2, 0.3 m/s
      const RunResult run = app::Run(world, config);
      const auto w = OdometryWindowErrors(world.robot, run, 5.0);
      windows.insert(windows.end(), w.begin(), w.end());
    }
  }
  const OdometryCalibration fit = FitOdometryNoise(windows);
  double normalised = 0.0;
  for (const CalibrationWindowError& w : windows) {
    normalised += w.error_counts * w.error_counts /
                  WindowVariance(w, kCalibratedOdometryNoise.a_u, kCalibratedOdometryNoise.b_u);
  }
  normalised /= static_cast<double>(windows.size());
  EXPECT_NEAR(normalised, 1.0, 0.4) << "refit: a_u = " << fit.noise.a_u << ", b_u = " << fit.noise.b_u;
}

TEST(OdometryCalibrationTest, RemovingTheWheelBiasLeavesTheIdealWheelsWhiteNoise) {
  // Wheels 1 % off (drawn per run) against ideal ones, same seeds and driving: with each
  // run's radius error taken out, the fitted white noise must be the ideal wheels' (the
  // independent answer); left in, it is many times larger.
  const worlds::World world =
      worlds::LoadWorld(std::string(IRSLAM_SOURCE_DIR) + "/worlds/rectangle.json");
  const auto fit = [&](double tolerance, bool remove) {
    std::vector<CalibrationWindowError> windows;
    for (std::uint64_t seed = 200; seed < 206; ++seed) {
      RunConfig config;
      config.seed = seed;
      config.duration_s = 120.0;
      config.controller.speed_m_s = 0.1 + 0.1 * static_cast<double>(seed % 3);
      config.wheel_radius_tolerance_rel = tolerance;
      const RunResult run = app::Run(world, config);
      const auto w = OdometryWindowErrors(world.robot, run, 5.0, remove);
      windows.insert(windows.end(), w.begin(), w.end());
    }
    const slam::OdometryNoise n = FitOdometryNoise(windows).noise;
    return n.a_u * 4.5 + n.b_u;  // σ_u of a cruise interval (≈ 4.5 counts at 0.2 m/s)
  };
  const double ideal = fit(0.0, true);
  EXPECT_NEAR(fit(0.01, true), ideal, 0.25 * ideal);
  EXPECT_GT(fit(0.01, false), 5.0 * ideal);
}

TEST(OdometryCalibrationTest, FitRecoversTheWheelsCorrelation) {
  // Window pairs drawn with σ_u = 0.02·|u| + 0.01 per interval and correlation 0.6 between
  // the wheels: the fit must find ρ within 3 standard errors, (1 − ρ²)/√n ≈ 0.016 for n = 2000.
  RandomStream rng(7, "calibration_test");
  const double a = 0.02, b = 0.01, rho = 0.6;
  std::vector<CalibrationWindowError> windows;
  for (int k = 0; k < 2000; ++k) {
    CalibrationWindowError w;
    w.intervals = 500;
    const double u = 2.0 + 6.0 * static_cast<double>(k % 4) / 3.0;  // 2 … 8 counts
    w.sum_abs_u = w.intervals * u;
    w.sum_u2 = w.intervals * u * u;
    // Both wheels forward (s = +1), not turning: Σ s σ_L σ_R = n (a u + b)².
    w.pair_uu = w.intervals * u * u;
    w.pair_u = w.intervals * 2.0 * u;
    w.pair_n = w.intervals;
    const double sigma = std::sqrt(static_cast<double>(w.intervals)) * (a * u + b);
    const double g1 = rng.Gaussian(), g2 = rng.Gaussian();
    CalibrationWindowError left = w, right = w;
    left.error_counts = sigma * g1;
    right.error_counts = sigma * (rho * g1 + std::sqrt(1.0 - rho * rho) * g2);
    windows.push_back(left);
    windows.push_back(right);
  }
  const OdometryCalibration fit = FitOdometryNoise(windows);
  EXPECT_NEAR(fit.noise.correlation, rho, 3.0 * 0.016);
  EXPECT_NEAR(fit.noise.a_u, a, 0.2 * a);
}

TEST(OdometryCalibrationTest, FitRecoversThePerTurnTermAndThePivotsCorrelation) {
  // Per-interval errors drawn from σ_u = a|u| + c t + b (t = |u_R − u_L|/2) with the wheels'
  // errors correlated by ρ along each wheel's rotation, over windows that drive straight,
  // curve or pivot in place (u_L = −u_R): the three-term fit and the signed correlation must
  // find a, c and ρ back, where a straight-only calibration could not see c at all.
  RandomStream rng(11, "calibration_turn_test");
  const double a = 0.02, b = 0.01, c = 0.06, rho = 0.5;
  std::vector<CalibrationWindowError> windows;
  for (int k = 0; k < 3000; ++k) {
    const double speed = 2.0 + 4.0 * rng.Uniform();
    double ul = speed, ur = speed;
    if (k % 3 == 1) ur = 0.5 * speed;           // a curve
    if (k % 3 == 2) ul = -speed;                // a pivot
    // Through the calibration's own window sums: one interval repeated, errors drawn.
    CalibrationWindowError left, right;
    for (int i = 0; i < 50; ++i) {
      const double t = 0.5 * std::abs(ur - ul);
      const double sl = a * std::abs(ul) + c * t + b, sr = a * std::abs(ur) + c * t + b;
      const double s = (ul * ur > 0) ? 1.0 : -1.0;
      const double g1 = rng.Gaussian(), g2 = rng.Gaussian();
      const double el = sl * g1;
      const double er = sr * (s * rho * g1 + std::sqrt(1.0 - rho * rho) * g2);
      AddInterval(left, right, ul, ur, el, er);
    }
    windows.push_back(left);
    windows.push_back(right);
  }
  const OdometryCalibration fit = FitOdometryNoise(windows, true);
  EXPECT_NEAR(fit.noise.a_u, a, 0.25 * a);
  EXPECT_NEAR(fit.noise.c_u, c, 0.25 * c);
  EXPECT_NEAR(fit.noise.correlation, rho, 0.06);
  EXPECT_NEAR(fit.mean_normalised_error, 1.0, 0.06);
}

// FitContactSlip by hand: three episodes of 20 counts per wheel whose errors are ±10 counts,
// so E/U = ±0.5 on every wheel and σ_s = 0.5, z = ±1. A push (S = (20, 20), c = 1) with both
// errors +10: z_L z_R c = 1; a pivot (S = (−20, 20), c = −1) with errors (−10, +10): 1; a push
// with errors (+10, −10): −1. ρ = Σ z_L z_R c / Σ c² = 1/3. A fourth episode of 5 counts
// (under min_counts) is left out whatever its error.
TEST(OdometryCalibrationTest, ContactSlipFitMatchesAHandComputation) {
  auto episode = [](double el, double er, double sl, double sr) {
    ContactEpisodeError e;
    e.error_counts = {el, er};
    e.sum_u = {sl, sr};
    e.sum_abs_u = {std::abs(sl), std::abs(sr)};
    e.intervals = 5;
    return e;
  };
  const std::vector<ContactEpisodeError> episodes = {
      episode(10, 10, 20, 20), episode(-10, 10, -20, 20), episode(10, -10, 20, 20),
      episode(50, 50, 5, 5)};
  const ContactSlipFit fit = FitContactSlip(episodes, 20.0);
  EXPECT_EQ(fit.episodes, 3);
  EXPECT_NEAR(fit.sigma_rel, 0.5, 1e-12);
  EXPECT_NEAR(fit.correlation, 1.0 / 3.0, 1e-12);
}

TEST(OdometryCalibrationTest, WindowVariancesAreTheMotionModelsCovarianceSummed) {
  // The calibration fits the filter's own model: a window's variance and cross variance, built
  // from its sums, must be Σ Q_LL, Σ Q_RR and Σ Q_LR / ρ of slam::OdometryCovariance over its
  // intervals — straight, backwards, curving, pivoting and with a wheel standing.
  slam::OdometryNoise noise;
  noise.a_u = 0.021;
  noise.b_u = 0.0066;
  noise.c_u = 0.15;
  noise.correlation = 0.53;
  const double intervals[][2] = {{3.0, 3.0}, {-2.0, -2.5}, {4.0, 1.0}, {-3.0, 3.0}, {0.0, 2.0}, {2.0, -0.5}};
  CalibrationWindowError left, right;
  double q_ll = 0.0, q_rr = 0.0, q_lr = 0.0;
  for (const auto& u : intervals) {
    AddInterval(left, right, u[0], u[1], 0.0, 0.0);
    const Eigen::Matrix2d Q = slam::OdometryCovariance(u[0], u[1], noise);
    q_ll += Q(0, 0);
    q_rr += Q(1, 1);
    q_lr += Q(0, 1);
  }
  EXPECT_NEAR(WindowVariance(left, noise.a_u, noise.b_u, noise.c_u), q_ll, 1e-12);
  EXPECT_NEAR(WindowVariance(right, noise.a_u, noise.b_u, noise.c_u), q_rr, 1e-12);
  EXPECT_NEAR(noise.correlation * WindowCrossVariance(left, noise.a_u, noise.b_u, noise.c_u), q_lr, 1e-12);
  EXPECT_NEAR(noise.correlation * WindowCrossVariance(right, noise.a_u, noise.b_u, noise.c_u), q_lr, 1e-12);
}

}  // namespace
}  // namespace irslam::app
