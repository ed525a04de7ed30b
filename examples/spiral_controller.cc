// spiral_controller: a user-written controller in irslam's loop — a robot vacuum's "spot
// clean": an outward spiral that backs off and turns away when it bumps or sees a wall close
// ahead, then spirals again — run with the same physics, estimator, metrics and picture as
// the built-in controllers (app::RunPlugins::controller).
//   build/examples/spiral_controller out.png
//
// Like every controller it sees only the robot's own sensors (SensorFrame: ticks, IR, bumper).
// Spiral: constant speed v on a circle whose radius grows by `pitch_m` per turn,
//   r(φ) = r₀ + pitch·φ/(2π),  ω = v / r,  φ += ω·dt;
// wheel speeds v ∓ ω·b/2, scaled together to the motors' top speed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "apps/run_loop.h"
#include "apps/run_metrics.h"
#include "apps/scene_builder.h"
#include "core/angle.h"
#include "core/random.h"
#include "engine/controller.h"
#include "render/png.h"
#include "render/renderer.h"
#include "worlds/true_map.h"
#include "worlds/world_loader.h"

namespace {

using namespace irslam;

class SpiralController : public engine::Controller {
 public:
  SpiralController(const worlds::RobotDef& robot, std::uint64_t seed)
      : robot_(robot), turns_(seed, "spiral_controller") {}

  engine::WheelCommand Command(const SensorFrame& latest) override {
    const double dt = latest.time_s - last_time_s_;
    last_time_s_ = latest.time_s;
    if (latest.has_scan()) front_ = latest.ranges.size() > 1 ? latest.ranges[1] : RangeReading{};
    const bool blocked = latest.bumper || (front_.valid() && front_.range_m < 0.20);
    if (blocked && phase_ == Phase::kSpiral) {
      phase_ = Phase::kBack;
      phase_end_s_ = latest.time_s + 0.4;
    }
    switch (phase_) {
      case Phase::kBack:
        if (latest.time_s >= phase_end_s_) {
          phase_ = Phase::kTurn;  // away from the right-hand sensors: counter-clockwise
          phase_end_s_ = latest.time_s + turns_.Uniform(DegToRad(90.0), DegToRad(180.0)) / kTurnRate_rad_s;
        }
        return Twist(-0.1, 0.0);
      case Phase::kTurn:
        if (latest.time_s >= phase_end_s_) {
          phase_ = Phase::kSpiral;
          angle_rad_ = 0.0;
        }
        return Twist(0.0, kTurnRate_rad_s);
      case Phase::kSpiral:
      default: {
        const double r = kStartRadius_m + kPitch_m * angle_rad_ / (2.0 * kPi);
        const double v = robot_.cruise_speed_m_s;
        angle_rad_ += v / r * std::max(dt, 0.0);
        return Twist(v, v / r);
      }
    }
  }

 private:
  enum class Phase { kSpiral, kBack, kTurn };
  static constexpr double kStartRadius_m = 0.15;  // about the robot's own radius
  static constexpr double kPitch_m = 0.25;        // one brush width per turn
  static constexpr double kTurnRate_rad_s = 1.5;

  engine::WheelCommand Twist(double v, double omega) const {
    double left = v - 0.5 * omega * robot_.wheel_base_m, right = v + 0.5 * omega * robot_.wheel_base_m;
    const double scale = std::max({1.0, std::abs(left) / robot_.max_speed_m_s, std::abs(right) / robot_.max_speed_m_s});
    return {left / scale, right / scale};
  }

  worlds::RobotDef robot_;
  RandomStream turns_;  // the turn after a bump: this controller's own seeded stream
  Phase phase_{Phase::kSpiral};
  double phase_end_s_{0.0}, last_time_s_{0.0}, angle_rad_{0.0};
  RangeReading front_;
};

}  // namespace

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "spiral_controller.png";

  // Setup: the room, FEJ-EKF SLAM with scenario association, the user's controller plugged in.
  const worlds::World world = worlds::LoadWorld(std::string(IRSLAM_SOURCE_DIR) + "/worlds/rectangle.json");
  app::RunConfig config;
  config.duration_s = 300.0;
  config.estimator = app::EstimatorKind::kFej;
  config.association = app::AssociationKind::kScenario;
  app::RunPlugins plugins;
  plugins.controller = [](const worlds::RobotDef& robot, std::uint64_t seed) {
    return std::make_unique<SpiralController>(robot, seed);
  };

  // Loop and metrics, as for the built-in controllers.
  const app::RunResult result = app::Run(world, config, {}, {}, plugins);
  const app::RunMetrics m = app::ComputeMetrics(world, worlds::ComputeTrueMap(world), config, result);

  // Output.
  std::printf("spiral: %.1f m driven, %d bumps, boundary seen %.0f %% | fej/scenario ATE %.3f m, "
              "walls %d/%d found | dead reckoning ATE %.3f m\n",
              m.distance_m, m.bumps, 100.0 * m.boundary_seen_fraction, m.slam->ate_rmse_m,
              m.map.walls_found, m.map.walls_seen, m.odometry.ate_rmse_m);
  render::Renderer renderer;
  render::WritePng(renderer.Render(app::SceneBuilder(world, /*with_estimate=*/true, /*scenario=*/true).BuildFinal(result)), out);
  std::printf("wrote %s\n", out.c_str());
  return 0;
}
