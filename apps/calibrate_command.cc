// `irslam calibrate-odometry`: re-derives the estimator's odometry noise from simulation.
#include <cstdio>

#include "apps/commands.h"
#include "apps/odometry_calibration.h"
#include "worlds/world_loader.h"

namespace irslam::app {

int CalibrateOdometryCommand(const CalibrateOptions& o) {
  std::vector<CalibrationWindowError> windows;
  std::vector<ContactEpisodeError> episodes;
  for (const std::string& path : o.world_paths) {
    const worlds::World world = worlds::LoadWorld(path);
    for (const std::string& controller : o.controllers) {
      std::uint64_t seed = o.seed;
      for (double speed : o.speeds) {
        for (int i = 0; i < o.runs; ++i) {
          RunConfig config;
          config.seed = seed++;
          config.duration_s = o.duration_s;
          config.controller.kind = controller;
          config.controller.speed_m_s = speed;
          config.wheel_radius_tolerance_rel = o.wheel_tolerance;
          CheckRunnable(world, config);
          // Streamed: each step's 32 bytes of counts and errors, never the steps themselves.
          OdometryIntervals intervals(world.robot, o.skip_contact, o.wheel_base_scale);
          Run(world, config, [&](const StepView& view) { intervals.Add(view.step); }, {}, {},
              StepStorage::kStream);
          const auto w = intervals.WindowErrors(o.window_s, o.remove_wheel_bias);
          windows.insert(windows.end(), w.begin(), w.end());
          const auto c = intervals.ContactEpisodes();
          episodes.insert(episodes.end(), c.begin(), c.end());
        }
      }
    }
  }
  const OdometryCalibration cal = FitOdometryNoise(windows, o.fit_turn);
  // Relative to the world's wheel base, whatever wheel base the true counts were recovered with.
  const double wheel_base_scale = o.wheel_base_scale * FitWheelBaseScale(windows);
  std::printf("{\n  \"a_u\": %.4f,\n  \"b_u\": %.4f,\n  \"c_u\": %.4f,\n  \"correlation\": %.3f,\n  \"windows\": %d,\n  \"window_s\": %.3f,\n"
              "  \"mean_log_likelihood\": %.4f,\n  \"mean_normalised_error\": %.4f",
              cal.noise.a_u, cal.noise.b_u, cal.noise.c_u, cal.noise.correlation, cal.windows, o.window_s, cal.mean_log_likelihood,
              cal.mean_normalised_error);
  std::printf(",\n  \"wheel_base_scale\": %.5f", wheel_base_scale);
  if (!o.skip_contact) {
    // The contact slip model's σ_s and ρ (slam/contact_slip.h) from the bump episodes.
    const ContactSlipFit slip = FitContactSlip(episodes);
    std::printf(",\n  \"contact_episodes\": %zu,\n  \"contact_episodes_used\": %d,\n"
                "  \"contact_slip_sigma_rel\": %.3f,\n  \"contact_slip_correlation\": %.3f",
                episodes.size(), slip.episodes, slip.sigma_rel, slip.correlation);
  }
  std::printf("\n}\n");
  return 0;
}

}  // namespace irslam::app
