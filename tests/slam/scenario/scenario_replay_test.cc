// Replays of scenario association (slam/scenario/scenario_estimator.h) from a kept branch set
// (the checkpoint before the disputed scan) against replays from the last committed state:
// the scans before the disputed one never see the dropped beam, so both must give the same
// estimate bit for bit — decisions, poses, hypotheses, maps. Constructed scans as in
// scenario_estimator_test.cc (one exact ray per beam, seeded range noise, exact odometry), laps
// of a room with spurious returns and tight ambiguity limits, so that many beams are dropped
// and replayed.
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "core/angle.h"
#include "core/random.h"
#include "slam/motion_model.h"
#include "slam/range_prediction.h"
#include "slam/scenario/scenario_estimator.h"
#include "tests/slam/scenario/constructed_scans.h"

namespace irslam::slam::scenario {
namespace {

using constructed::CastRay;
using constructed::Leg;
using constructed::Segment;

constexpr double kSpeed_m_per_step = 0.002;  // 0.2 m/s at 100 Hz
constexpr int kStepsPerScan = 5;
constexpr double kClutter = 0.15;  // share of spurious returns (uniform over the span)

// A 3 × 2.5 m room with a 0.4 m box in it; counter-clockwise laps 0.35 m from the walls
// (the right-hand beams on the wall), turning on the spot at the corners.
std::vector<Segment> Room() {
  return {{{0.0, 0.0}, {3.0, 0.0}}, {{3.0, 0.0}, {3.0, 2.5}}, {{3.0, 2.5}, {0.0, 2.5}},
          {{0.0, 2.5}, {0.0, 0.0}}, {{1.3, 1.0}, {1.7, 1.0}}, {{1.7, 1.0}, {1.7, 1.4}},
          {{1.7, 1.4}, {1.3, 1.4}}, {{1.3, 1.4}, {1.3, 1.0}}};
}

std::vector<Leg> Laps(int laps) {
  const int turn = 120;
  std::vector<Leg> legs;
  for (int k = 0; k < laps; ++k) {
    for (const double len : {2.3, 1.8, 2.3, 1.8}) {
      legs.push_back({static_cast<int>(std::lround(len / kSpeed_m_per_step)), kSpeed_m_per_step, 0.0});
      legs.push_back({turn, 0.0, 0.5 * kPi / turn});
    }
  }
  return legs;
}

EstimatorDef MakeDef() {
  EstimatorDef def;
  def.jacobians = JacobianMode::kFej;
  def.robot.sensors = DefaultIrSensors();
  def.start = {0.35, 0.35, 0.0};
  // Tight ambiguity limits: most ambiguities end in a drop and a replay.
  def.scenario.ambiguity_max_beams = 10;
  def.scenario.ambiguity_max_travel_m = 0.2;
  return def;
}

struct Trace {
  std::vector<Pose2> poses;
  std::vector<int> hypotheses;
};

// Feeds the same constructed run to every estimator, scan by scan.
std::vector<Trace> Drive(const std::vector<ScenarioEstimator*>& ests, const EstimatorDef& def,
                         std::uint64_t seed, int laps) {
  const std::vector<Segment> walls = Room();
  RandomStream noise(seed, "scenario replay test range noise");
  std::vector<Trace> traces(ests.size());
  Eigen::Vector3d truth(def.start.x, def.start.y, def.start.theta_rad);
  const double mpc = def.robot.metres_per_count();
  double acc_left = 0.0, acc_right = 0.0;
  int step = 0;
  for (const Leg& leg : Laps(laps)) {
    for (int k = 0; k < leg.steps; ++k, ++step) {
      acc_left += (leg.ds_m - 0.5 * leg.dtheta_rad * def.robot.wheel_base_m) / mpc;
      acc_right += (leg.ds_m + 0.5 * leg.dtheta_rad * def.robot.wheel_base_m) / mpc;
      const auto left = static_cast<std::int32_t>(std::lround(acc_left));
      const auto right = static_cast<std::int32_t>(std::lround(acc_right));
      acc_left -= left;
      acc_right -= right;
      truth = PropagatePose(truth, left, right, def.robot);
      for (ScenarioEstimator* e : ests) e->Predict(left, right);
      if (step % kStepsPerScan != kStepsPerScan - 1) continue;
      std::vector<RangeReading> scan;
      for (const SensorModel& s : def.robot.sensors) {
        const BeamRay ray = MakeBeamRay(truth, s);
        const std::optional<double> d = CastRay(ray.origin, ray.beam_rad, walls);
        RangeReading r;
        const double u = noise.Uniform(0.0, 1.0);
        if (u < kClutter) {  // a spurious return anywhere in the sensor's span
          r.status = RangeReading::Status::kValid;
          r.range_m = s.min_range_m + (s.max_range_m - s.min_range_m) * u / kClutter;
        } else if (d) {
          const double z = *d + s.noise_rel * *d * noise.Gaussian();
          if (z > s.max_range_m) {
            r.status = RangeReading::Status::kNoReturn;
          } else if (z >= s.min_range_m) {
            r.status = RangeReading::Status::kValid;
            r.range_m = z;
          }
        }
        scan.push_back(r);
      }
      for (std::size_t i = 0; i < ests.size(); ++i) {
        ests[i]->Update(scan, nullptr);
        traces[i].poses.push_back(ests[i]->pose());
        traces[i].hypotheses.push_back(ests[i]->hypotheses());
      }
    }
  }
  return traces;
}

void ExpectSameEstimate(const ScenarioEstimator& a, const Trace& ta, const ScenarioEstimator& b,
                        const Trace& tb) {
  ASSERT_EQ(ta.poses.size(), tb.poses.size());
  for (std::size_t k = 0; k < ta.poses.size(); ++k) {
    ASSERT_EQ(ta.hypotheses[k], tb.hypotheses[k]) << "scan " << k;
    // Bit for bit: the same arithmetic on the same numbers.
    ASSERT_EQ(ta.poses[k].x, tb.poses[k].x) << "scan " << k;
    ASSERT_EQ(ta.poses[k].y, tb.poses[k].y) << "scan " << k;
    ASSERT_EQ(ta.poses[k].theta_rad, tb.poses[k].theta_rad) << "scan " << k;
  }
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

class ScenarioReplayTest : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(ScenarioReplayTest, ReplayFromTheDisputedScanIsTheReplayFromTheRoot) {
  const EstimatorDef def = MakeDef();
  ScenarioEstimator from_root(def, 0);  // no checkpoints: every replay from the root
  ScenarioEstimator kept(def);           // the default budget
  // A budget of about two branch sets of the final map: checkpoints of the early scans of
  // a long ambiguity only, so replays also start before the disputed scan.
  const auto n = static_cast<std::size_t>(20);
  ScenarioEstimator small(def, 2 * 8 * (n * n + n));
  const std::vector<Trace> t = Drive({&from_root, &kept, &small}, def, GetParam(), 2);

  const ScenarioCounters& root = from_root.scenario_counters();
  const ScenarioCounters& ck = kept.scenario_counters();
  ASSERT_GT(root.replays, 20) << "too few replays: nothing was tested";
  EXPECT_EQ(root.replays_from_checkpoint, 0);
  EXPECT_EQ(root.checkpoints_kept, 0);
  EXPECT_GT(ck.replays_from_checkpoint, 0) << "no replay started from a checkpoint";
  EXPECT_LT(ck.scans_replayed, root.scans_replayed);
  EXPECT_LE(small.scenario_counters().checkpoint_bytes_max, 2 * 8 * (n * n + n));

  ExpectSameEstimate(from_root, t[0], kept, t[1]);
  ExpectSameEstimate(from_root, t[0], small, t[2]);
}

INSTANTIATE_TEST_SUITE_P(Seeds, ScenarioReplayTest, ::testing::Values(1, 2, 3));

}  // namespace
}  // namespace irslam::slam::scenario
