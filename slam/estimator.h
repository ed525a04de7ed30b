// The estimator interface the application loop drives: predict from encoder counts, update
// from an IR scan, and report pose, covariance and map. Implemented by dead reckoning and by
// the EKF / FEJ-EKF with oracle association (and later by scenario association).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/pose2.h"
#include "core/sensor_frame.h"
#include "slam/delayed_wall_init.h"
#include "slam/range_prediction.h"
#include "slam/robot_model.h"
#include "slam/scenario_options.h"

namespace irslam::slam {

struct MapFeature {  // one estimated feature, for output and evaluation
  enum class Type { kWall, kConcaveCorner, kConvexCorner } type{Type::kWall};
  int id{-1};                                                // stable id
  Eigen::Vector3d params{Eigen::Vector3d::Zero()};           // wall: (r_w, φ_w, 0); corner: (x_c, y_c, φ_c)
  Eigen::Matrix3d covariance{Eigen::Matrix3d::Zero()};       // wall: top-left 2×2 used
  // observed extent: wall: [s_min, s_max] along u(φ_w) from the foot point n(φ)·r;
  // corner: how far each segment was seen from c (a_max along A, b_max along B)
  double extent_min{0}, extent_max{0};
};

struct OracleLabel {  // ground-truth hit label per beam (oracle only)
  int true_wall{-1};  // index of the true boundary edge hit; −1: clutter, circle, nothing
};

// Adjacency of the true map, given ONLY to the oracle association (no geometry values):
// corner k joins the edge `wall_in` to the edge `wall_out` (free space on the left).
struct OracleTopology {
  struct Corner {
    int wall_in{-1}, wall_out{-1};
    bool concave{false}, right_angle{false};
  };
  std::vector<Corner> corners;
};

// What an estimator did with the beams it was given (for reports; all counts since start).
struct EstimatorCounters {
  int beams_used{0};            // updated the filter
  int beams_gated_out{0};       // rejected by the χ² gate
  int beams_invalid{0};         // geometrically invalid prediction (grazing, wrong side)
  int beams_unlabelled{0};      // oracle label −1 (clutter) — ignored
  int beams_for_init{0};        // collected for delayed initialisation
  int walls_initialised{0};
  int corners_initialised{0};
  double nis_sum{0.0};          // Σ ν²/S of the used beams (time-averaged NIS = nis_sum / beams_used)
};

class Estimator {
 public:
  virtual ~Estimator() = default;
  virtual std::string_view name() const = 0;  // "none", "ekf", "fej"
  virtual void Predict(std::int32_t ticks_left, std::int32_t ticks_right) = 0;
  virtual void Update(const std::vector<RangeReading>& scan,
                      const std::vector<OracleLabel>* oracle) = 0;  // oracle null in scenario mode
  virtual Pose2 pose() const = 0;
  virtual Eigen::Matrix3d pose_covariance() const = 0;
  virtual std::vector<MapFeature> map() const = 0;
  virtual EstimatorCounters counters() const { return {}; }
  // Live association hypotheses (1 for a single filter, more in scenario mode).
  virtual int hypotheses() const { return 1; }
};

struct EstimatorDef {
  std::string jacobians = "fej";  // "standard" | "fej"
  RobotModel robot;
  OdometryNoise odometry;
  Pose2 start;
  Eigen::Matrix3d start_covariance{Eigen::Matrix3d::Zero()};  // the start pose is known
  double oracle_gate_chi2{10.83};  // 10.83 = χ²₁(0.999): per-beam gate of oracle updates
  double max_incidence_rad{kDefaultMaxIncidenceRad};
  WallInitOptions wall_init;
  bool oracle_corners{true};       // initialise right-angle corners from a mapped wall
  ScenarioOptions scenario;        // --association scenario (SPEC §5.5)
};

// Dead reckoning from the same ticks, with its propagated covariance (name "none").
std::unique_ptr<Estimator> MakeDeadReckoning(const EstimatorDef& def);
// EKF ("ekf", standard Jacobians) or FEJ-EKF ("fej") with ground-truth association.
// Throws std::invalid_argument for a bad def (unknown jacobians, no sensors).
std::unique_ptr<Estimator> MakeOracleEkf(const EstimatorDef& def, OracleTopology topology);

}  // namespace irslam::slam
