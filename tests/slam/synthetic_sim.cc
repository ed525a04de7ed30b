#include "tests/slam/synthetic_sim.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/angle.h"
#include "slam/dead_reckoning.h"
#include "slam/motion_model.h"
#include "slam/oracle_ekf.h"

namespace irslam::slam::testing {

SyntheticRoom RectangleRoom(double width_m, double height_m) {
  return {{{0.0, 0.0}, {width_m, 0.0}, {width_m, height_m}, {0.0, height_m}}};
}

SyntheticRoom LRoom() {
  return {{{0.0, 0.0}, {4.0, 0.0}, {4.0, 1.8}, {2.5, 1.8}, {2.5, 3.0}, {0.0, 3.0}}};
}

namespace {

double EdgeDirection(const SyntheticRoom& room, int i) {
  const Vec2 d = room.edge_end(i) - room.edge_start(i);
  return std::atan2(d.y, d.x);
}

// Turn from edge i−1 into edge i: > 0 left (concave as seen from free space).
double TurnInto(const SyntheticRoom& room, int i) {
  const int n = room.edges();
  return WrapAngle(EdgeDirection(room, i) - EdgeDirection(room, (i + n - 1) % n));
}

}  // namespace

OracleTopology TopologyOf(const SyntheticRoom& room) {
  OracleTopology t;
  const int n = room.edges();
  for (int i = 0; i < n; ++i) {
    const int next = (i + 1) % n;
    const double turn = TurnInto(room, next);
    t.corners.push_back({i, next, turn > 0.0, std::abs(std::abs(turn) - 0.5 * kPi) < 1e-6});
  }
  return t;
}

TrueMapRef TrueMapOf(const SyntheticRoom& room) {
  TrueMapRef map;
  const int n = room.edges();
  for (int i = 0; i < n; ++i) {
    TrueMapRef::Wall w;
    w.a = room.edge_start(i);
    w.b = room.edge_end(i);
    w.phi_rad = EdgeDirection(room, i);
    w.r_m = -std::sin(w.phi_rad) * w.a.x + std::cos(w.phi_rad) * w.a.y;
    w.seen = true;
    map.walls.push_back(w);
    const int next = (i + 1) % n;
    TrueMapRef::Corner c;
    c.p = room.edge_end(i);
    c.concave = TurnInto(room, next) > 0.0;
    c.right_angle = true;
    // concave: A = outgoing (φ_c = its direction); convex: B = outgoing (φ_c = dir − π/2).
    c.phi_c_rad = c.concave ? EdgeDirection(room, next) : WrapAngle(EdgeDirection(room, next) - 0.5 * kPi);
    c.seen = true;
    c.wall_in = i;
    c.wall_out = next;
    map.corners.push_back(c);
  }
  return map;
}

SyntheticSim::SyntheticSim(SyntheticRoom room, SyntheticDef def)
    : room_(std::move(room)),
      def_(std::move(def)),
      odometry_random_(def_.seed, "synthetic odometry"),
      sensor_random_(def_.seed, "synthetic sensors") {
  if (def_.robot.sensors.empty()) def_.robot.sensors = DefaultIrSensors();
  const double phi = EdgeDirection(room_, 0);
  const Vec2 n{-std::sin(phi), std::cos(phi)};
  const Vec2 p = room_.edge_start(0) + 0.3 * UnitVector(phi) + def_.wall_distance_m * n;
  start_ = {p.x, p.y, phi};
  truth_ = {p.x, p.y, phi};
  frames_per_scan_ = static_cast<int>(std::lround(def_.encoder_rate_hz / def_.sensor_rate_hz));
}

SyntheticFrame SyntheticSim::Step() {
  const double dt = 1.0 / def_.encoder_rate_hz;
  const int n_edges = room_.edges();
  const double phi = EdgeDirection(room_, edge_);
  const Vec2 n{-std::sin(phi), std::cos(phi)};
  const Vec2 p{truth_(0), truth_(1)};
  const double heading_error = WrapAngle(truth_(2) - phi);
  double v = def_.speed_m_s, omega = 0.0;

  // Corner logic on the truth: concave — turn left on the spot when the next wall is at the
  // follow distance; convex — drive until the corner is wall_distance behind, then turn right.
  const int next = (edge_ + 1) % n_edges;
  const double next_phi = EdgeDirection(room_, next);
  const Vec2 next_n{-std::sin(next_phi), std::cos(next_phi)};
  const double turn = TurnInto(room_, next);
  const double along_to_corner = Dot(UnitVector(phi), room_.edge_end(edge_) - p);
  if (!turning_) {
    const bool concave_due =
        turn > 0.0 && Dot(next_n, p - room_.edge_start(next)) <= def_.wall_distance_m;
    const bool convex_due = turn < 0.0 && along_to_corner <= -def_.wall_distance_m;
    if (concave_due || convex_due) {
      turning_ = true;
      edge_ = next;
    }
  }
  if (turning_) {
    const double err = WrapAngle(truth_(2) - EdgeDirection(room_, edge_));
    v = 0.0;
    omega = std::clamp(-3.0 * err, -0.8, 0.8);
    if (std::abs(err) < 0.02) turning_ = false;
  } else {
    const double lateral_error = Dot(n, p - room_.edge_start(edge_)) - def_.wall_distance_m;
    omega = std::clamp(-2.0 * lateral_error - 2.0 * heading_error, -0.8, 0.8);
  }

  const double half_base = 0.5 * def_.robot.wheel_base_m;
  const double k = def_.robot.metres_per_count();
  const double want_left = (v - omega * half_base) * dt / k;
  const double want_right = (v + omega * half_base) * dt / k;
  // Integer counts without drift: count the whole counts of the accumulated travel.
  const double left_before = std::floor(count_acc_left_), right_before = std::floor(count_acc_right_);
  count_acc_left_ += want_left;
  count_acc_right_ += want_right;
  SyntheticFrame frame;
  frame.ticks_left = static_cast<std::int32_t>(std::floor(count_acc_left_) - left_before);
  frame.ticks_right = static_cast<std::int32_t>(std::floor(count_acc_right_) - right_before);
  // The true wheel rotation differs from the counts by the modelled odometric error.
  const Eigen::Matrix2d Q =
      OdometryCovariance(frame.ticks_left, frame.ticks_right, def_.true_odometry);
  const double true_left = frame.ticks_left + std::sqrt(Q(0, 0)) * odometry_random_.Gaussian();
  const double true_right = frame.ticks_right + std::sqrt(Q(1, 1)) * odometry_random_.Gaussian();
  truth_ = PropagatePose(truth_, true_left, true_right, def_.robot);

  ++frame_;
  frame.time_s = frame_ * dt;
  frame.truth = {truth_(0), truth_(1), truth_(2)};
  if (frame_ % frames_per_scan_ == 0) Sense(frame);
  return frame;
}

void SyntheticSim::Sense(SyntheticFrame& frame) {
  const Pose2 world_from_robot = frame.truth;
  for (const SensorModel& s : def_.robot.sensors) {
    const Vec2 o = world_from_robot * Vec2{s.robot_from_sensor.x, s.robot_from_sensor.y};
    const Vec2 u = UnitVector(world_from_robot.theta_rad + s.robot_from_sensor.theta_rad);
    double best = std::numeric_limits<double>::infinity();
    int best_edge = -1;
    for (int i = 0; i < room_.edges(); ++i) {
      const Vec2 a = room_.edge_start(i), d = room_.edge_end(i) - a;
      const double denom = Cross(u, d);
      if (std::abs(denom) < 1e-12) continue;
      const double t = Cross(a - o, d) / denom;       // along the beam
      const double along = Cross(a - o, u) / denom;   // along the edge, in [0, 1]
      if (t > 0.0 && along >= 0.0 && along <= 1.0 && t < best) {
        best = t;
        best_edge = i;
      }
    }
    RangeReading reading;
    OracleLabel label;
    if (best_edge >= 0 && best <= s.max_range_m) {
      const double z = best + s.noise_rel * best * sensor_random_.Gaussian();
      if (z < s.min_range_m) {
        reading.status = RangeReading::Status::kInvalid;
      } else if (z <= s.max_range_m) {
        reading.status = RangeReading::Status::kValid;
        reading.range_m = z;
        label.true_wall = best_edge;
      }
    }
    frame.scan.push_back(reading);
    frame.labels.push_back(label);
  }
}

}  // namespace irslam::slam::testing

namespace irslam::slam::testing {

SyntheticRun RunOracle(const SyntheticRoom& room, const SyntheticDef& sim_def,
                       const std::string& jacobians, const OdometryNoise& model_odometry,
                       double duration_s, bool corners) {
  SyntheticSim sim(room, sim_def);
  EstimatorDef def;
  def.jacobians = ParseJacobianMode(jacobians);
  def.robot = sim.robot();
  def.odometry = model_odometry;
  def.start = sim.start();
  def.oracle_corners = corners;
  OracleEkf estimator(def, TopologyOf(room));
  std::unique_ptr<Estimator> dr = MakeDeadReckoning(def);
  SyntheticRun run;
  const auto frames = static_cast<std::int64_t>(std::llround(duration_s * sim_def.encoder_rate_hz));
  for (std::int64_t k = 0; k < frames; ++k) {
    const SyntheticFrame f = sim.Step();
    estimator.Predict(f.ticks_left, f.ticks_right);
    dr->Predict(f.ticks_left, f.ticks_right);
    if (!f.scan.empty()) estimator.Update(f.scan, &f.labels);
    run.slam.push_back({f.time_s, f.truth, estimator.pose(), estimator.pose_covariance()});
    run.dead_reckoning.push_back({f.time_s, f.truth, dr->pose(), dr->pose_covariance()});
    run.max_state_size = std::max(run.max_state_size, estimator.filter().state_size());
  }
  run.map = estimator.map();
  run.counters = estimator.counters();
  return run;
}

}  // namespace irslam::slam::testing
