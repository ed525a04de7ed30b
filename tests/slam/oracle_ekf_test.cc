// Specifies slam/oracle_ekf.h on the synthetic robot (no Box2D): the estimator drives along
// the walls of a 4 × 3 m room at 0.2 m/s with the two default sensors (σ = 10 % of range)
// and must map every wall accurately, beat dead reckoning, and be consistent (SPEC §6).
#include "slam/oracle_ekf.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/angle.h"
#include "slam/chi_square.h"
#include "slam/map_evaluation.h"
#include "slam/trajectory_evaluation.h"
#include "tests/slam/synthetic_sim.h"

namespace irslam::slam {
namespace {

using testing::RunOracle;
using testing::SyntheticDef;

TEST(OracleEkfTest, RejectsScansWithoutLabelsOrWithTheWrongSize) {
  EstimatorDef def;
  def.robot.sensors = DefaultIrSensors();
  OracleEkf ekf(def, {});
  std::vector<RangeReading> scan(2);
  std::vector<OracleLabel> labels(1);
  EXPECT_THROW(ekf.Update(scan, nullptr), std::invalid_argument);
  EXPECT_THROW(ekf.Update(scan, &labels), std::invalid_argument);
  def.robot.sensors.clear();
  EXPECT_THROW(OracleEkf(def, {}), std::invalid_argument);
}

TEST(OracleEkfTest, ClutterLabelsAreIgnored) {
  EstimatorDef def;
  def.robot.sensors = DefaultIrSensors();
  OracleEkf ekf(def, {});
  RangeReading hit;
  hit.status = RangeReading::Status::kValid;
  hit.range_m = 0.3;
  const std::vector<RangeReading> scan = {hit, hit};
  const std::vector<OracleLabel> labels(2);  // −1: clutter
  for (int k = 0; k < 20; ++k) {
    ekf.Predict(9, 9);
    ekf.Update(scan, &labels);
  }
  EXPECT_TRUE(ekf.map().empty());
  EXPECT_EQ(ekf.counters().beams_unlabelled, 40);
  EXPECT_EQ(ekf.filter().state_size(), 3);
}

struct RoomCase {
  const char* name;
  testing::SyntheticRoom room;
};

class OracleRoomTest : public ::testing::TestWithParam<int> {};

// 10 simulated minutes of wall following, FEJ, oracle association.
TEST_P(OracleRoomTest, MapsEveryWallAndBeatsDeadReckoning) {
  const testing::SyntheticRoom room =
      GetParam() == 0 ? testing::RectangleRoom(4.0, 3.0) : testing::LRoom();
  SyntheticDef sim;
  sim.seed = 3;
  const testing::SyntheticRun run = RunOracle(room, sim, "fej", sim.true_odometry, 600.0);
  const TrajectoryMetrics slam = EvaluateTrajectory(run.slam);
  const TrajectoryMetrics dr = EvaluateTrajectory(run.dead_reckoning);
  const MapMetrics map = EvaluateMap(run.map, testing::TrueMapOf(room));
  EXPECT_LE(slam.ate_rmse_m, 0.05);
  EXPECT_LT(slam.ate_rmse_m, dr.ate_rmse_m);
  EXPECT_LE(slam.final_heading_error_rad, DegToRad(2.0));
  EXPECT_EQ(map.walls_found, map.walls_seen);
  EXPECT_EQ(map.walls_spurious, 0);
  EXPECT_LE(map.wall_angle_max_rad, DegToRad(2.0));
  EXPECT_LE(map.wall_offset_max_m, 0.03);
  EXPECT_GE(run.counters.corners_initialised, 2);  // the corner models run in the loop
  EXPECT_EQ(map.corners_type_correct, map.corners_found);
  EXPECT_LE(map.corner_position_rmse_m, 0.05);
  RecordProperty("ate_rmse_m", std::to_string(slam.ate_rmse_m));
  RecordProperty("dead_reckoning_ate_rmse_m", std::to_string(dr.ate_rmse_m));
}

INSTANTIATE_TEST_SUITE_P(Rooms, OracleRoomTest, ::testing::Values(0, 1),
                         [](const auto& info) { return info.param == 0 ? "Rectangle" : "LRoom"; });

// ANEES(k) over 50 seeded runs of 2 simulated minutes against the two-sided 95 % band of
// χ²_{3·50}/50 = [2.36, 3.72]; the first 5 s (before the first wall is mapped) are cut.
double AneesInBandFraction(const std::string& jacobians, double* time_average) {
  constexpr int kRuns = 50;
  constexpr double kCutS = 5.0;
  std::vector<double> anees;
  for (int r = 0; r < kRuns; ++r) {
    SyntheticDef sim;
    sim.seed = 1000 + r;
    const testing::SyntheticRun run =
        RunOracle(testing::RectangleRoom(4.0, 3.0), sim, jacobians, sim.true_odometry, 120.0);
    if (anees.empty()) anees.assign(run.slam.size(), 0.0);
    for (std::size_t k = 0; k < run.slam.size(); ++k) {
      const TrajectorySample& s = run.slam[k];
      anees[k] += ComputePoseNees(s.truth, s.estimate, s.covariance).pose / kRuns;
    }
  }
  const ChiSquareBand band = AverageNeesBand(kRuns, 3);
  double sum = 0.0;
  int in = 0, n = 0;
  for (std::size_t k = static_cast<std::size_t>(kCutS * 100.0); k < anees.size(); ++k) {
    sum += anees[k];
    in += band.Contains(anees[k]) ? 1 : 0;
    ++n;
  }
  *time_average = sum / n;
  return static_cast<double>(in) / n;
}

TEST(OracleEkfConsistencyTest, FejAndOcPoseAneesLieInTheChiSquareBand) {
  double fej_mean = 0.0, standard_mean = 0.0;
  const double fej_in = AneesInBandFraction("fej", &fej_mean);
  const double standard_in = AneesInBandFraction("standard", &standard_mean);
  double oc_mean = 0.0;
  const double oc_in = AneesInBandFraction("oc", &oc_mean);
  const ChiSquareBand band = AverageNeesBand(50, 3);
  EXPECT_TRUE(band.Contains(fej_mean)) << "FEJ time-averaged ANEES " << fej_mean;
  EXPECT_GE(fej_in, 0.90) << "FEJ ANEES in band for " << fej_in << " of the steps";
  EXPECT_TRUE(band.Contains(oc_mean)) << "oc time-averaged ANEES " << oc_mean;
  EXPECT_GE(oc_in, 0.90) << "oc ANEES in band for " << oc_in << " of the steps";
  std::printf("oc %.3f (%.0f %% of steps in band)\n", oc_mean, 100 * oc_in);
  RecordProperty("fej_anees", std::to_string(fej_mean));
  RecordProperty("fej_in_band", std::to_string(fej_in));
  RecordProperty("standard_anees", std::to_string(standard_mean));
  RecordProperty("standard_in_band", std::to_string(standard_in));
  std::printf("ANEES (50 runs × 120 s, band [%.2f, %.2f]): FEJ %.3f (%.0f %% of steps in band), "
              "standard %.3f (%.0f %%)\n",
              band.lower, band.upper, fej_mean, 100 * fej_in, standard_mean, 100 * standard_in);
}

}  // namespace
}  // namespace irslam::slam
