// The EKF / FEJ-EKF SLAM estimator with oracle data association: each beam's ground-truth
// label names the true wall it hit, so estimator quality is measured apart from association.
//
// Association rules: a true wall id maps to one wall feature, or to a segment of a corner
// feature that absorbed it; an unmapped id collects hit points for delayed initialisation
// (SPEC §5.4); label −1 (clutter, circles) is ignored. With corners enabled, a beam on an
// unmapped wall that meets a mapped wall at a true right-angle vertex initialises a corner
// from the mapped wall and the hit point (SPEC §5.3); the wall then leaves the state and later
// hits on either wall update the corner's segment A / B. Every update is gated per beam at
// the χ² threshold of the def (default χ²₁(0.999) = 10.83) against the odd mislabelled beam.
#pragma once

#include <map>
#include <memory>
#include <vector>

#include "slam/ekf_slam.h"
#include "slam/contact_slip.h"
#include "slam/estimator.h"
#include "slam/estimator_def.h"

namespace irslam::slam {

// Adjacency of the true map, given ONLY to the oracle association (no geometry values):
// corner k joins the edge `wall_in` to the edge `wall_out` (free space on the left).
struct OracleTopology {
  struct Corner {
    int wall_in{-1}, wall_out{-1};
    bool concave{false}, right_angle{false};
  };
  std::vector<Corner> corners;
};

class OracleEkf final : public Estimator {
 public:
  // Throws std::invalid_argument for a robot without sensors.
  OracleEkf(const EstimatorDef& def, OracleTopology topology);

  std::string_view name() const override;
  void Predict(std::int32_t ticks_left, std::int32_t ticks_right) override;
  void SetBumper(bool pressed) override { bumper_ = pressed; }
  // Throws std::invalid_argument when oracle is null or sizes differ from the sensor count.
  void Update(const std::vector<RangeReading>& scan,
              const std::vector<OracleLabel>* oracle) override;
  Pose2 pose() const override { return filter_.pose(); }
  Eigen::Matrix3d pose_covariance() const override { return filter_.pose_covariance(); }
  std::vector<MapFeature> map() const override;
  EstimatorCounters counters() const override { return counters_; }

  const EkfSlam& filter() const { return filter_; }

 private:
  struct Association {
    int feature_id{-1};
    CornerSegment segment{CornerSegment::kA};
    bool is_wall{true};  // a stand-alone wall feature (not a corner segment)
  };

  bool TryInitCorner(int true_wall, int sensor, double range_m);
  void AddPendingSample(int true_wall, int sensor, double range_m, int& scan_clone_id);

  EstimatorDef def_;
  OracleTopology topology_;
  EkfSlam filter_;
  ContactSlip slip_;
  bool bumper_{false};
  RectilinearPrior rectilinear_;
  std::map<int, Association> associations_;  // true wall id → feature (segment)
  std::map<int, PendingWall> pending_;       // true wall id → delayed initialisation
  double odometer_m_{0.0};
  EstimatorCounters counters_;
};

// EKF ("ekf", standard Jacobians), FEJ-EKF ("fej") or OC-EKF ("oc") with ground-truth
// association.
// Throws std::invalid_argument for a robot without sensors.
std::unique_ptr<Estimator> MakeOracleEkf(const EstimatorDef& def, OracleTopology topology);

}  // namespace irslam::slam
