// The constructed world of the scenario tests: line segments, one exact ray per beam, the
// legs of a driven path as exact encoder counts, and the comparison of two estimators fed the
// same run (scenario_estimator_test.cc, scenario_replay_test.cc).
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "core/angle.h"
#include "core/random.h"
#include "core/sensor_frame.h"
#include "core/vec2.h"
#include "slam/range_prediction.h"
#include "slam/robot_model.h"
#include "slam/scenario/scenario_estimator.h"

namespace irslam::slam::scenario::constructed {

struct Segment {
  Vec2 a, b;
};

// Distance along the ray o + t·u(β) to the nearest segment, if any.
inline std::optional<double> CastRay(Vec2 o, double beam_rad, const std::vector<Segment>& walls) {
  const Vec2 d = UnitVector(beam_rad);
  std::optional<double> best;
  for (const Segment& s : walls) {
    const Vec2 e = s.b - s.a;
    const double denom = Cross(d, e);
    if (std::abs(denom) < 1e-12) continue;
    const double t = Cross(s.a - o, e) / denom;
    const double v = Cross(s.a - o, d) / denom;
    if (t > 0.0 && v >= 0.0 && v <= 1.0 && (!best || t < *best)) best = t;
  }
  return best;
}

// One motion command of the constructed run: travel ds and turn dθ per encoder step.
struct Leg {
  int steps;
  double ds_m;
  double dtheta_rad;
};

// The integer encoder counts of one step of a leg, the rounding remainders carried to the
// next step: the counts' motion (SPEC §5.1) is the truth, up to a count.
class CountStream {
 public:
  explicit CountStream(const RobotModel& robot) : robot_(robot) {}
  std::pair<std::int32_t, std::int32_t> Step(const Leg& leg) {
    const double mpc = robot_.metres_per_count();
    left_ += (leg.ds_m - 0.5 * leg.dtheta_rad * robot_.wheel_base_m) / mpc;
    right_ += (leg.ds_m + 0.5 * leg.dtheta_rad * robot_.wheel_base_m) / mpc;
    const auto left = static_cast<std::int32_t>(std::lround(left_));
    const auto right = static_cast<std::int32_t>(std::lround(right_));
    left_ -= left;
    right_ -= right;
    return {left, right};
  }

 private:
  RobotModel robot_;
  double left_{0.0}, right_{0.0};
};

// One scan from the true pose: per sensor one exact ray, range σ = noise_rel · d, beyond the
// maximum range no return, below the minimum an invalid reading; with `clutter` > 0 that
// share of the readings is a spurious return uniform over the sensor's span instead (one
// uniform draw per reading, before its Gaussian).
inline std::vector<RangeReading> ConstructedScan(const Eigen::Vector3d& truth,
                                                 const std::vector<SensorModel>& sensors,
                                                 const std::vector<Segment>& walls,
                                                 RandomStream& noise, double clutter = 0.0) {
  std::vector<RangeReading> scan;
  for (const SensorModel& s : sensors) {
    RangeReading r;
    const BeamRay ray = MakeBeamRay(truth, s);
    const std::optional<double> d = CastRay(ray.origin, ray.beam_rad, walls);
    const double u = clutter > 0.0 ? noise.Uniform(0.0, 1.0) : 1.0;
    if (u < clutter) {
      r.status = RangeReading::Status::kValid;
      r.range_m = s.min_range_m + (s.max_range_m - s.min_range_m) * u / clutter;
    } else if (d) {
      const double z = *d + s.noise_rel * *d * noise.Gaussian();
      if (z > s.max_range_m) {
        r.status = RangeReading::Status::kNoReturn;
      } else if (z < s.min_range_m) {
        r.status = RangeReading::Status::kInvalid;
      } else {
        r.status = RangeReading::Status::kValid;
        r.range_m = z;
      }
    }
    scan.push_back(r);
  }
  return scan;
}

// Two estimators that saw the same run hold the same estimate bit for bit: the same beam
// decisions, the same map (parameters, covariances, extents), the same best branch's
// covariance and the same commit, drop and replay counts.
inline void ExpectSameEstimate(const ScenarioEstimator& a, const ScenarioEstimator& b) {
  EXPECT_EQ(a.pose().x, b.pose().x);
  EXPECT_EQ(a.pose().y, b.pose().y);
  EXPECT_EQ(a.pose().theta_rad, b.pose().theta_rad);
  const std::vector<BeamDecision> da = a.decisions();
  const std::vector<BeamDecision> db = b.decisions();
  ASSERT_EQ(da.size(), db.size());
  for (std::size_t k = 0; k < da.size(); ++k) {
    EXPECT_EQ(da[k].scan, db[k].scan);
    EXPECT_EQ(da[k].sensor, db[k].sensor);
    EXPECT_EQ(da[k].kind, db[k].kind) << "decision " << k;
    EXPECT_EQ(da[k].feature_id, db[k].feature_id) << "decision " << k;
  }
  const std::vector<MapFeature> ma = a.map();
  const std::vector<MapFeature> mb = b.map();
  ASSERT_EQ(ma.size(), mb.size());
  for (std::size_t k = 0; k < ma.size(); ++k) {
    EXPECT_EQ(ma[k].type, mb[k].type);
    EXPECT_EQ(ma[k].id, mb[k].id);
    EXPECT_TRUE(ma[k].params == mb[k].params) << "feature " << k;
    EXPECT_TRUE(ma[k].covariance == mb[k].covariance) << "feature " << k;
    EXPECT_EQ(ma[k].extent_min, mb[k].extent_min);
    EXPECT_EQ(ma[k].extent_max, mb[k].extent_max);
  }
  EXPECT_TRUE(a.best().filter.covariance() == b.best().filter.covariance());
  const ScenarioCounters& ca = a.scenario_counters();
  const ScenarioCounters& cb = b.scenario_counters();
  EXPECT_EQ(ca.commits, cb.commits);
  EXPECT_EQ(ca.beams_dropped, cb.beams_dropped);
  EXPECT_EQ(ca.replays, cb.replays);
}

}  // namespace irslam::slam::scenario::constructed
