// wall_snap_estimator: a user-written estimator in irslam's loop — dead reckoning whose
// heading snaps to the walls of a rectilinear room ("Manhattan world": every wall runs along
// x or y) whenever the two IR beams fall on one straight wall — run with the same physics,
// metrics and picture as the built-in estimators (app::RunPlugins::estimator).
//   build/examples/wall_snap_estimator out.png
//
// The model: odometry as in SPEC §5.1 (slam/motion_model.h). On a scan with both readings
// valid, the two hit points p₁, p₂ (robot frame) give the wall's direction α = atan2(p₂ − p₁);
// in the world it is θ + α, and a Manhattan wall lies at a multiple of 90°, so
//   z = θ + δ,  δ = wrap(round((θ + α)/(π/2))·π/2 − (θ + α))
// is a measurement of the heading with σ_z ≈ √2·σ_r / |p₂ − p₁| (σ_r: slam/range_noise.h), used
// as a scalar Kalman update with H = [0 0 1] when δ²/(P_θθ + σ_z²) passes χ²₁(0.99) = 6.63
// (at a corner the beams see two walls and α is off by ~45°: gated out).
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "apps/run_loop.h"
#include "apps/run_metrics.h"
#include "apps/scene_builder.h"
#include "core/angle.h"
#include "render/png.h"
#include "render/renderer.h"
#include "slam/estimator.h"
#include "slam/estimator_def.h"
#include "slam/motion_model.h"
#include "slam/range_noise.h"
#include "worlds/true_map.h"
#include "worlds/world_loader.h"

namespace {

using namespace irslam;

class WallSnapEstimator : public slam::Estimator {
 public:
  explicit WallSnapEstimator(const slam::EstimatorDef& def)
      : def_(def), x_(def.start.x, def.start.y, def.start.theta_rad), P_(def.start_covariance) {}

  std::string_view name() const override { return "wall-snap"; }

  void Predict(std::int32_t ticks_left, std::int32_t ticks_right) override {
    const Eigen::Matrix3d F = slam::MotionJacobianPose(x_, ticks_left, ticks_right, def_.robot);
    const Eigen::Matrix<double, 3, 2> G = slam::MotionJacobianCounts(x_, ticks_left, ticks_right, def_.robot);
    x_ = slam::PropagatePose(x_, ticks_left, ticks_right, def_.robot);
    P_ = F * P_ * F.transpose() + G * slam::OdometryCovariance(ticks_left, ticks_right, def_.odometry) * G.transpose();
  }

  void Update(const std::vector<RangeReading>& scan, const std::vector<slam::OracleLabel>*) override {
    if (scan.size() < 2 || !scan[0].valid() || !scan[1].valid()) return;
    Vec2 p[2];
    double sigma_r = 0.0;
    for (int i = 0; i < 2; ++i) {
      const slam::SensorModel& s = def_.robot.sensors[static_cast<std::size_t>(i)];
      p[i] = s.robot_from_sensor * Vec2{scan[i].range_m, 0.0};  // hit point, robot frame
      sigma_r = std::max(sigma_r, slam::RangeSigma(s, scan[i].range_m));
    }
    const Vec2 d = p[1] - p[0];
    const double length = std::hypot(d.x, d.y);
    if (length < 0.05) return;
    const double wall = x_(2) + std::atan2(d.y, d.x);
    const double delta = WrapAngle(std::round(wall / (kPi / 2)) * (kPi / 2) - wall);
    const double R = 2.0 * sigma_r * sigma_r / (length * length);
    const double S = P_(2, 2) + R;
    if (delta * delta / S > 6.63) return;  // 6.63 = χ²₁(0.99)
    const Eigen::Vector3d K = P_.col(2) / S;
    x_ += K * delta;
    x_(2) = WrapAngle(x_(2));
    P_ -= K * P_.row(2);
    P_ = 0.5 * (P_ + P_.transpose());
    ++snaps_;
  }

  Pose2 pose() const override { return {x_(0), x_(1), x_(2)}; }
  Eigen::Matrix3d pose_covariance() const override { return P_; }
  std::vector<slam::MapFeature> map() const override { return {}; }
  slam::EstimatorCounters counters() const override {
    slam::EstimatorCounters c;
    c.beams_used = 2 * snaps_;
    return c;
  }

 private:
  slam::EstimatorDef def_;
  Eigen::Vector3d x_;
  Eigen::Matrix3d P_;
  int snaps_{0};
};

}  // namespace

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "wall_snap_estimator.png";

  // Setup: a rectilinear room, the loop with the user's estimator plugged in.
  const worlds::World world = worlds::LoadWorld(std::string(IRSLAM_SOURCE_DIR) + "/worlds/l_room.json");
  app::RunConfig config;
  config.duration_s = 300.0;
  app::RunPlugins plugins;
  plugins.estimator = [](const slam::EstimatorDef& def) { return std::make_unique<WallSnapEstimator>(def); };

  // Loop: physics, sensing, the user's estimator; then the same metrics as for the built-in ones.
  const app::RunResult result = app::Run(world, config, {}, {}, plugins);
  const app::RunMetrics m = app::ComputeMetrics(world, worlds::ComputeTrueMap(world), config, result);

  // Output.
  std::printf("%s: ATE %.3f m, final heading error %.2f deg, ANEES %.2f | dead reckoning ATE %.3f m, "
              "final heading error %.2f deg\n",
              m.estimator.c_str(), m.slam->ate_rmse_m, RadToDeg(m.slam->final_heading_error_rad),
              m.slam->mean_nees_pose, m.odometry.ate_rmse_m, RadToDeg(m.odometry.final_heading_error_rad));
  render::Renderer renderer;
  render::WritePng(renderer.Render(app::SceneBuilder(world, /*with_estimate=*/true, /*scenario=*/false).BuildFinal(result)), out);
  std::printf("wrote %s\n", out.c_str());
  return 0;
}
