// The estimator interface the application loop drives: predict from encoder counts, update
// from an IR scan, and report pose, covariance and map. Implemented by dead reckoning
// (dead_reckoning.h), the EKF / FEJ-EKF with oracle association (oracle_ekf.h) and with
// scenario association (scenario/scenario_estimator.h); a user's estimator implements it
// too and runs in the same loop, metrics and pictures.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/pose2.h"
#include "core/sensor_frame.h"
#include "slam/beam_decision.h"
#include "slam/map_feature.h"

namespace irslam::slam {

// Ground-truth hit label of one beam. Given to oracle association only: an estimator that
// must not see ground truth receives a null label list.
struct OracleLabel {
  int true_wall{-1};  // index of the true boundary edge hit; −1: clutter, circle, nothing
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
  // Σ ν²/S of each used beam alone (scalar NIS, SPEC §6) and how many: the time-averaged
  // NIS nis_sum / nis_beams of a consistent filter stays near 1.
  double nis_sum{0.0};
  int nis_beams{0};
};

class Estimator {
 public:
  virtual ~Estimator() = default;
  virtual std::string_view name() const = 0;  // "none", "ekf", "fej", "oc"
  virtual void Predict(std::int32_t ticks_left, std::int32_t ticks_right) = 0;
  // The bumper's state over the encoder interval the next Predict describes (the robot's own
  // sensor): while pressed the wheels may slip against what the robot pushes
  // (slam/contact_slip.h). Estimators that do not model it ignore it.
  virtual void SetBumper(bool /*pressed*/) {}
  // One scan: one reading per sensor, in sensor order. `oracle` holds the ground-truth labels
  // for oracle association and is null otherwise.
  virtual void Update(const std::vector<RangeReading>& scan,
                      const std::vector<OracleLabel>* oracle) = 0;
  virtual Pose2 pose() const = 0;
  virtual Eigen::Matrix3d pose_covariance() const = 0;
  virtual std::vector<MapFeature> map() const = 0;
  virtual EstimatorCounters counters() const { return {}; }
  // Live association hypotheses (1 for a single filter, more in scenario mode).
  virtual int hypotheses() const { return 1; }
  // Per valid beam, what the estimator decided it was (association estimators; else empty).
  virtual std::vector<BeamDecision> decisions() const { return {}; }
};

}  // namespace irslam::slam
