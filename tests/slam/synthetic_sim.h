// A pure-Eigen synthetic robot for the slam tests (no Box2D): a differential-drive robot
// following the walls of a polygonal room with free space on the wall's left, encoder counts
// whose error matches the filter's odometry noise model, and IR ranges by exact ray–segment
// intersection with σ = noise_rel · d. Truth is driven by a controller that sees the truth.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/random.h"
#include "core/sensor_frame.h"
#include "slam/estimator.h"
#include "slam/map_evaluation.h"
#include "slam/oracle_ekf.h"
#include "slam/trajectory_evaluation.h"
#include "slam/robot_model.h"

namespace irslam::slam::testing {

struct SyntheticRoom {
  std::vector<Vec2> vertices;  // counter-clockwise: free space on the left of each edge
  Vec2 edge_start(int i) const { return vertices[i]; }
  Vec2 edge_end(int i) const { return vertices[(i + 1) % vertices.size()]; }
  int edges() const { return static_cast<int>(vertices.size()); }
};

// The rectangle [0, w] × [0, h].
SyntheticRoom RectangleRoom(double width_m, double height_m);
// An L-shaped room: [0, 4] × [0, 3] minus [2.5, 4] × [1.8, 3] (five concave, one convex corner).
SyntheticRoom LRoom();

OracleTopology TopologyOf(const SyntheticRoom& room);
TrueMapRef TrueMapOf(const SyntheticRoom& room);

struct SyntheticDef {
  RobotModel robot;               // default IR sensors filled in by the constructor if empty
  OdometryNoise true_odometry;    // the simulated encoder error
  double encoder_rate_hz{100.0};
  double sensor_rate_hz{20.0};
  double speed_m_s{0.2};
  double wall_distance_m{0.35};   // robot centre to the followed wall
  std::uint64_t seed{1};
};

struct SyntheticFrame {
  double time_s{0.0};
  Pose2 truth;
  std::int32_t ticks_left{0}, ticks_right{0};
  std::vector<RangeReading> scan;   // empty when no scan this frame
  std::vector<OracleLabel> labels;
};

class SyntheticSim {
 public:
  // Starts on edge 0, wall_distance_m from it, 0.3 m past its start, heading along it.
  SyntheticSim(SyntheticRoom room, SyntheticDef def);

  SyntheticFrame Step();
  const RobotModel& robot() const { return def_.robot; }
  Pose2 start() const { return start_; }

 private:
  void Sense(SyntheticFrame& frame);

  SyntheticRoom room_;
  SyntheticDef def_;
  Pose2 start_;
  Eigen::Vector3d truth_;
  RandomStream odometry_random_;
  RandomStream sensor_random_;
  int edge_{0};
  bool turning_{false};
  double count_acc_left_{0.0}, count_acc_right_{0.0};
  std::int64_t frame_{0};
  int frames_per_scan_{5};
};

}  // namespace irslam::slam::testing

namespace irslam::slam::testing {

// One run of an estimator (and dead reckoning) on the synthetic robot.
struct SyntheticRun {
  std::vector<TrajectorySample> slam;
  std::vector<TrajectorySample> dead_reckoning;
  std::vector<MapFeature> map;
  EstimatorCounters counters;
  int max_state_size{0};
};

// jacobians: "standard" | "fej" | "oc". The estimator's odometry noise model is `model_odometry`.
SyntheticRun RunOracle(const SyntheticRoom& room, const SyntheticDef& sim_def,
                       const std::string& jacobians, const OdometryNoise& model_odometry,
                       double duration_s, bool corners = true);

}  // namespace irslam::slam::testing
