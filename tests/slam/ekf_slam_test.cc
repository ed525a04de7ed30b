// Specifies slam/ekf_slam.h: propagation, updates, augmentation, removal, copy semantics,
// the FEJ nullspace property (SPEC §5.4) and long-run covariance health.
#include "slam/ekf_slam.h"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "core/angle.h"
#include "slam/dead_reckoning.h"
#include "slam/motion_model.h"
#include "slam/oracle_ekf.h"
#include "slam/wall_model.h"
#include "tests/slam/synthetic_sim.h"

namespace irslam::slam {
namespace {

RobotModel Robot() {
  RobotModel robot;
  robot.sensors = DefaultIrSensors();
  return robot;
}

// A filter on the floor wall y = 0 (known with some uncertainty), robot 0.35 m above it.
EkfSlam FilterWithWall(JacobianMode mode, int* wall_id) {
  EkfSlam f(Robot(), OdometryNoise{}, mode, Pose2{0.5, 0.35, 0.0},
            Eigen::Matrix3d(Eigen::Vector3d(1e-4, 1e-4, 1e-3).asDiagonal()));
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(2, 3);
  *wall_id = f.AddFeature(StateKind::kWall, Eigen::Vector2d(0.01, 0.02), G,
                          Eigen::Matrix2d(Eigen::Vector2d(1e-4, 1e-3).asDiagonal()));
  return f;
}

TEST(EkfSlamTest, PredictWithoutFeaturesEqualsDeadReckoning) {
  EkfSlam f(Robot(), OdometryNoise{}, JacobianMode::kStandard, Pose2{1.0, 2.0, 0.3});
  DeadReckoning dr(Robot(), OdometryNoise{}, Pose2{1.0, 2.0, 0.3});
  for (int k = 0; k < 200; ++k) {
    f.Predict(10 + k % 3, 12 - k % 5);
    dr.Predict(10 + k % 3, 12 - k % 5);
  }
  EXPECT_NEAR(f.pose().x, dr.pose().x, 1e-12);
  EXPECT_NEAR(f.pose().theta_rad, dr.pose().theta_rad, 1e-12);
  EXPECT_LT((f.pose_covariance() - dr.covariance()).cwiseAbs().maxCoeff(), 1e-15);
}

// OdometryNoise::count_quantisation: the floors' lag is a bounded error of the pose now. The
// reported covariance adds it at the current heading; the state's covariance does not carry
// it, so it does not accumulate: without other noise, after 200 intervals of driving and
// turning, pose_covariance() is the term itself and P_rr is still zero.
TEST(EkfSlamTest, CountQuantisationIsReportedWithThePoseAndNotPropagated) {
  OdometryNoise noise{0.0, 0.0};
  noise.count_quantisation = true;
  EkfSlam f(Robot(), noise, JacobianMode::kFej, Pose2{1.0, 2.0, 0.3});
  for (int k = 0; k < 200; ++k) f.Predict(10 + k % 3, 12 - k % 5);
  EXPECT_EQ((f.covariance().topLeftCorner<3, 3>()), Eigen::Matrix3d::Zero());
  const Eigen::Matrix3d term = CountQuantisationCovariance(f.pose().theta_rad, Robot());
  EXPECT_LT((f.pose_covariance() - term).cwiseAbs().maxCoeff(), 1e-20);
  EkfSlam without(Robot(), OdometryNoise{0.0, 0.0}, JacobianMode::kFej, Pose2{1.0, 2.0, 0.3});
  EXPECT_EQ(without.pose_covariance(), Eigen::Matrix3d::Zero());
}

TEST(EkfSlamTest, PredictPropagatesCrossCovarianceAndLeavesTheMapAlone) {
  int wall = -1;
  EkfSlam f = FilterWithWall(JacobianMode::kStandard, &wall);
  // Correlate pose and wall with one update, then predict.
  const BeamObservation obs = f.PredictBeam(wall, CornerSegment::kA, 0, 0.19);
  f.ApplyUpdate(std::span(&obs, 1));
  const Eigen::MatrixXd before = f.covariance();
  const Eigen::Vector3d pose = f.mean().head<3>();
  f.Predict(20, 25);
  const Eigen::Matrix3d F = f.last_propagation_jacobian();
  EXPECT_LT((f.covariance().topRightCorner(3, 2) - F * before.topRightCorner(3, 2)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(f.covariance().bottomRightCorner(2, 2), before.bottomRightCorner(2, 2));
  EXPECT_NE(f.mean().head<3>(), pose);
}

TEST(EkfSlamTest, JosephUpdateEqualsTheTextbookKalmanUpdate) {
  int wall = -1;
  EkfSlam f = FilterWithWall(JacobianMode::kStandard, &wall);
  f.Predict(40, 40);
  const Eigen::MatrixXd P = f.covariance();
  const Eigen::VectorXd x = f.mean();
  BeamObservation beams[2] = {f.PredictBeam(wall, CornerSegment::kA, 0, 0.2),
                              f.PredictBeam(wall, CornerSegment::kA, 1, 0.30)};
  ASSERT_TRUE(beams[0].valid && beams[1].valid);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, 5);
  Eigen::Vector2d nu;
  Eigen::Matrix2d R = Eigen::Matrix2d::Zero();
  for (int j = 0; j < 2; ++j) {
    H.block<1, 3>(j, 0) = beams[j].H_pose;
    H.block<1, 2>(j, 3) = beams[j].H_feature.head<2>();
    nu(j) = beams[j].nu;
    R(j, j) = beams[j].R;
  }
  const Eigen::MatrixXd S = H * P * H.transpose() + R;
  const Eigen::MatrixXd K = P * H.transpose() * S.inverse();
  const Eigen::MatrixXd expected_P = P - K * S * K.transpose();
  EXPECT_LT((f.InnovationCovariance(beams) - S).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(f.MahalanobisSquared(beams), nu.dot(S.inverse() * nu), 1e-9);
  f.ApplyUpdate(beams);
  EXPECT_LT((f.covariance() - expected_P).cwiseAbs().maxCoeff(), 1e-12);
  Eigen::VectorXd expected_x = x + K * nu;
  EXPECT_LT((f.mean() - expected_x).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(EkfSlamTest, AugmentationCarriesTheFullJointCovariance) {
  int wall = -1;
  EkfSlam f = FilterWithWall(JacobianMode::kStandard, &wall);
  f.Predict(30, 35);
  const Eigen::MatrixXd P = f.covariance();
  Eigen::MatrixXd G(3, 5);
  G << 1, 0, 0.2, 0.5, -0.1, 0, 1, 0.3, 0.0, 0.4, 0, 0, 1, 0, 1;
  const Eigen::Matrix3d Rz = Eigen::Vector3d(1e-4, 2e-4, 3e-4).asDiagonal();
  const int corner = f.AddFeature(StateKind::kConcaveCorner, Eigen::Vector3d(1, 2, 0.5), G, Rz);
  const StateBlock* b = f.Find(corner);
  ASSERT_NE(b, nullptr);
  const Eigen::MatrixXd Pff = f.covariance().block(b->offset, b->offset, 3, 3);
  EXPECT_LT((Pff - (G * P * G.transpose() + Rz)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((f.covariance().block(b->offset, 0, 3, 5) - G * P).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(b->first_estimate, Eigen::Vector3d(1, 2, 0.5));
}

TEST(EkfSlamTest, RemovingAStateKeepsTheRestOfTheJointCovariance) {
  int wall = -1;
  EkfSlam f = FilterWithWall(JacobianMode::kStandard, &wall);
  const int clone = f.AddPoseClone();
  f.Predict(30, 35);
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(2, f.state_size());
  G(0, 1) = 1.0;
  G(1, 2) = 1.0;
  const int wall2 = f.AddFeature(StateKind::kWall, Eigen::Vector2d(3, 0.1), G, Eigen::Matrix2d::Identity() * 1e-3);
  const Eigen::MatrixXd P = f.covariance();
  f.RemoveState(clone);
  // Remaining order: pose (0..2), wall (3..4), wall2 (was 8..9).
  std::vector<int> keep = {0, 1, 2, 3, 4, 8, 9};
  EXPECT_EQ(f.covariance(), P(keep, keep));
  EXPECT_EQ(f.Find(wall2)->offset, 5);
  EXPECT_EQ(f.Find(clone), nullptr);
}

TEST(EkfSlamTest, CopiesAreIndependentBeliefs) {
  int wall = -1;
  EkfSlam f = FilterWithWall(JacobianMode::kFej, &wall);
  EkfSlam copy = f;
  const BeamObservation obs = copy.PredictBeam(wall, CornerSegment::kA, 0, 0.25);
  copy.ApplyUpdate(std::span(&obs, 1));
  copy.Predict(10, 10);
  EXPECT_NE(copy.mean(), f.mean());
  const BeamObservation again = f.PredictBeam(wall, CornerSegment::kA, 0, 0.25);
  EXPECT_EQ(again.nu, obs.nu);  // the original is untouched
}

TEST(EkfSlamTest, ParseJacobianModeRejectsUnknownNames) {
  EXPECT_EQ(ParseJacobianMode("fej"), JacobianMode::kFej);
  EXPECT_EQ(ParseJacobianMode("standard"), JacobianMode::kStandard);
  EXPECT_EQ(ParseJacobianMode("oc"), JacobianMode::kObservabilityConstrained);
  EXPECT_THROW(ParseJacobianMode("FEJ-EKF"), std::invalid_argument);
}

// N (n × 3): global translation δx, δy and rotation δψ about the world origin, at the robot
// pose `pose` and the feature values `features` (SPEC §5.4).
Eigen::MatrixXd Nullspace(const EkfSlam& f, const Eigen::Vector3d& pose,
                          const std::vector<Eigen::Vector3d>& features) {
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(f.state_size(), 3);
  N.block<3, 3>(0, 0) << 1, 0, -pose(1), 0, 1, pose(0), 0, 0, 1;
  for (std::size_t i = 0; i < f.blocks().size(); ++i) {
    const StateBlock& b = f.blocks()[i];
    const Eigen::Vector3d& v = features[i];
    if (b.kind == StateKind::kWall) {  // anchored (d, φ): δd = n·t + (u·a) δψ
      const Vec2 u = UnitVector(v(1));
      N.block<2, 3>(b.offset, 0) << -u.y, u.x, Dot(u, b.anchor), 0, 0, 1;
    } else if (b.kind == StateKind::kAxis) {  // an axis direction turns with the map
      N.block<1, 3>(b.offset, 0) << 0, 0, 1;
    } else {
      N.block<3, 3>(b.offset, 0) << 1, 0, -v(1), 0, 1, v(0), 0, 0, 1;
    }
  }
  return N;
}

Eigen::RowVectorXd FullRow(const EkfSlam& f, const BeamObservation& b) {
  Eigen::RowVectorXd h = Eigen::RowVectorXd::Zero(f.state_size());
  h.head<3>() = b.H_pose;
  h.segment(b.feature_offset, b.feature_dim) = b.H_feature.head(b.feature_dim);
  return h;
}

// The linearisation point each mode uses: FEJ the robot prior and first estimates,
// standard the latest estimates.
std::vector<Eigen::Vector3d> FeaturePoints(const EkfSlam& f) {
  std::vector<Eigen::Vector3d> out;
  for (const StateBlock& b : f.blocks()) {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    if (f.mode() == JacobianMode::kFej) {
      v = b.first_estimate;
    } else {
      v.head(b.dim) = f.mean().segment(b.offset, b.dim);
    }
    out.push_back(v);
  }
  return out;
}

struct NullspaceResiduals {
  double max_HN{0.0};             // |H_k N_k|
  double max_propagation{0.0};    // |Φ_k N_k − N_{k+1}|
  double max_next_HPhiN{0.0};     // |H_{k+1} Φ_k N_k|: the propagated direction observed?
  double max_jacobian_change{0.0};  // "oc": max |H − H_latest| / |H_latest| (the projection)
  int beams{0};
};

// Runs the oracle filter through 40 s of the synthetic room (walls, then a corner after the
// first turn) and measures the nullspace property at every step. N_k is built at the point
// the step's measurements are linearised at (FEJ: robot prior and first estimates; standard:
// the latest estimates before the update; "oc": the directions the filter carries). Residuals
// are relative to |H|·|N|.
NullspaceResiduals MeasureNullspace(JacobianMode mode) {
  testing::SyntheticDef def;
  def.seed = 5;
  testing::SyntheticSim sim(testing::RectangleRoom(4.0, 3.0), def);
  EstimatorDef est;
  est.jacobians = mode;
  est.robot = sim.robot();
  est.start = sim.start();
  OracleEkf oracle(est, testing::TopologyOf(testing::RectangleRoom(4.0, 3.0)));
  const auto point_of = [mode](const EkfSlam& f) -> Eigen::Vector3d {
    return mode == JacobianMode::kFej ? f.pose_prior() : Eigen::Vector3d(f.mean().head<3>());
  };
  const auto relative = [](const Eigen::MatrixXd& product, const Eigen::RowVectorXd& h,
                           const Eigen::MatrixXd& N) {
    return product.cwiseAbs().maxCoeff() / (h.cwiseAbs().maxCoeff() * N.cwiseAbs().maxCoeff());
  };
  NullspaceResiduals res;
  for (int k = 0; k < 100 * 40; ++k) {
    const testing::SyntheticFrame frame = sim.Step();
    const EkfSlam& f = oracle.filter();
    const bool oc = mode == JacobianMode::kObservabilityConstrained;
    const Eigen::MatrixXd Nk =
        oc ? f.unobservable_directions() : Nullspace(f, point_of(f), FeaturePoints(f));
    std::vector<int> ids_k;
    for (const StateBlock& b : f.blocks()) ids_k.push_back(b.id);
    if (!frame.scan.empty()) {
      for (const StateBlock& b : f.blocks()) {
        if (!IsMapFeature(b)) continue;
        for (CornerSegment seg : {CornerSegment::kA, CornerSegment::kB}) {
          for (int s = 0; s < 2; ++s) {
            const BeamObservation obs = f.PredictBeam(b.id, seg, s, 0.3);
            if (!obs.valid) continue;
            const Eigen::RowVectorXd h = FullRow(f, obs);
            res.max_HN = std::max(res.max_HN, relative(h * Nk, h, Nk));
            ++res.beams;
            if (oc) {
              const RangePrediction latest = f.PredictBeamStart(b.id, seg, s).latest;
              Eigen::RowVectorXd h_latest = Eigen::RowVectorXd::Zero(f.state_size());
              h_latest.head<3>() = latest.H_pose;
              h_latest.segment(b.offset, b.dim) = latest.H_feature.head(b.dim);
              res.max_jacobian_change = std::max(
                  res.max_jacobian_change, (h - h_latest).norm() / h_latest.norm());
            }
          }
        }
      }
      oracle.Update(frame.scan, &frame.labels);
    }
    oracle.Predict(frame.ticks_left, frame.ticks_right);
    const EkfSlam& after = oracle.filter();
    std::vector<int> ids_next;
    for (const StateBlock& b : after.blocks()) ids_next.push_back(b.id);
    if (ids_next != ids_k || ids_k.empty()) continue;  // the update added or removed states
    Eigen::MatrixXd Phi = Eigen::MatrixXd::Identity(after.state_size(), after.state_size());
    Phi.topLeftCorner<3, 3>() = after.last_propagation_jacobian();
    const Eigen::MatrixXd Nk1 = oc ? after.unobservable_directions()
                                   : Nullspace(after, point_of(after), FeaturePoints(after));
    res.max_propagation = std::max(res.max_propagation, (Phi * Nk - Nk1).cwiseAbs().maxCoeff());
    for (const StateBlock& b : after.blocks()) {
      if (!IsMapFeature(b)) continue;
      const BeamObservation obs = after.PredictBeam(b.id, CornerSegment::kA, 0, 0.3);
      if (!obs.valid) continue;
      const Eigen::RowVectorXd h = FullRow(after, obs);
      res.max_next_HPhiN = std::max(res.max_next_HPhiN, relative(h * Phi * Nk, h, Nk));
    }
  }
  return res;
}

TEST(FejTest, MeasurementJacobianAnnihilatesNullspace) {
  const NullspaceResiduals fej = MeasureNullspace(JacobianMode::kFej);
  EXPECT_LT(fej.max_HN, 1e-12);
}

TEST(FejTest, PropagationMapsNullspaceOntoNextNullspace) {
  const NullspaceResiduals fej = MeasureNullspace(JacobianMode::kFej);
  EXPECT_LT(fej.max_propagation, 1e-12);
  EXPECT_LT(fej.max_next_HPhiN, 1e-12);
}

// "oc" meets FEJ's two rules with the latest estimate's Jacobians: every Jacobian it uses
// annihilates the directions it carries, the propagation Jacobian it reports maps them onto the
// next step's, and the next measurement does not observe them; its Jacobians differ from the
// standard EKF's by the projection only (the directions drift from the latest estimate's
// nullspace by the updates' corrections: a few per cent here).
TEST(ObservabilityConstrainedTest, JacobiansAnnihilateTheCarriedNullspace) {
  const NullspaceResiduals oc = MeasureNullspace(JacobianMode::kObservabilityConstrained);
  EXPECT_GT(oc.beams, 100);
  EXPECT_LT(oc.max_HN, 1e-12);
  EXPECT_LT(oc.max_propagation, 1e-12);
  EXPECT_LT(oc.max_next_HPhiN, 1e-12);
  EXPECT_GT(oc.max_jacobian_change, 0.0);
  EXPECT_LT(oc.max_jacobian_change, 0.1);
  std::printf("oc: %d beams, largest change of a Jacobian by the projection %.4f\n", oc.beams,
              oc.max_jacobian_change);
}

TEST(FejTest, StandardEkfObservesTheUnobservableDirections) {
  const NullspaceResiduals standard = MeasureNullspace(JacobianMode::kStandard);
  // At one linearisation point H·N = 0 holds for any Jacobian evaluated there; the standard
  // EKF breaks the chain: its propagated nullspace is not the next step's, so the next
  // measurement "sees" a global motion.
  EXPECT_LT(standard.max_HN, 1e-12);
  EXPECT_GT(standard.max_propagation, 1e-4);
  EXPECT_GT(standard.max_next_HPhiN, 1e-4);
}

TEST(EkfSlamTest, CovarianceStaysSymmetricPositiveSemiDefiniteOverAnHour) {
  testing::SyntheticDef def;
  def.seed = 17;
  const testing::SyntheticRoom room = testing::LRoom();
  testing::SyntheticSim sim(room, def);
  EstimatorDef est;
  est.robot = sim.robot();
  est.start = sim.start();
  OracleEkf oracle(est, testing::TopologyOf(room));
  double worst_eigen = 0.0, worst_asym = 0.0;
  for (int k = 0; k < 100 * 3600; ++k) {
    const testing::SyntheticFrame frame = sim.Step();
    oracle.Predict(frame.ticks_left, frame.ticks_right);
    if (!frame.scan.empty()) oracle.Update(frame.scan, &frame.labels);
    if (k % 1000 == 999) {
      const Eigen::MatrixXd& P = oracle.filter().covariance();
      worst_asym = std::max(worst_asym, (P - P.transpose()).cwiseAbs().maxCoeff());
      const double min_eigen =
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(P, Eigen::EigenvaluesOnly).eigenvalues()(0);
      worst_eigen = std::min(worst_eigen, min_eigen / std::max(1e-12, P.diagonal().maxCoeff()));
    }
  }
  EXPECT_EQ(worst_asym, 0.0);
  EXPECT_GT(worst_eigen, -1e-12);
  EXPECT_GT(oracle.counters().walls_initialised + oracle.counters().corners_initialised, 3);
}

// The spot model (SensorModel::fan_rays): on a wall the reading is the nearest ray's, the
// one closest to the normal. A sensor at the robot centre looking −45° at the floor y = 0
// from 0.30 m: one ray reads 0.30 / cos 45°; 5 rays over 4° read 0.30 / cos 43°.
TEST(EkfSlamTest, SpotModelPredictsTheNearestRayOfTheFan) {
  for (const int rays : {1, 5}) {
    RobotModel robot;
    SensorModel sensor;
    sensor.robot_from_sensor = Pose2{0.0, 0.0, DegToRad(-45.0)};
    sensor.fan_rays = rays;
    sensor.fan_aperture_rad = DegToRad(4.0);
    robot.sensors = {sensor};
    EkfSlam f(robot, OdometryNoise{}, JacobianMode::kStandard, Pose2{0.0, 0.30, 0.0},
              Eigen::Matrix3d(Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal()));
    const int wall = f.AddFeature(StateKind::kWall, Eigen::Vector2d(0.0, 0.0),
                                  Eigen::MatrixXd::Zero(2, 3), Eigen::Matrix2d::Identity() * 1e-4);
    const BeamObservation obs = f.PredictBeam(wall, CornerSegment::kA, 0, 0.4);
    const double incidence_deg = rays == 1 ? 45.0 : 43.0;
    EXPECT_NEAR(obs.predicted_m, 0.30 / std::cos(DegToRad(incidence_deg)), 1e-12) << rays;
    // The Jacobian is the chosen ray's: ∂z/∂y_r = 1 / cos(incidence) (farther from the floor).
    EXPECT_NEAR(obs.H_pose(1), 1.0 / std::cos(DegToRad(incidence_deg)), 1e-9) << rays;
  }
}

// Wheel radius errors as states (OdometryNoise::wheel_scale_sigma_rel): a robot whose
// right wheel is 1 % large drives straight along a mapped wall (its right wheel turning
// 1/1.01 as far), so by its nominal radii the counts say it turns right while the wall says
// it does not. Noise-free ranges: the estimated ε_R − ε_L must approach the true 0.01.
TEST(EkfSlamTest, WheelScaleStatesLearnAWheelRadiusError) {
  OdometryNoise odometry;
  odometry.wheel_scale_sigma_rel = 0.02;
  EkfSlam f(Robot(), odometry, JacobianMode::kFej, Pose2{0.0, 0.35, 0.0},
            Eigen::Matrix3d(Eigen::Vector3d(1e-6, 1e-6, 1e-6).asDiagonal()));
  ASSERT_EQ(f.robot_dim(), 5);
  const Eigen::Vector2d floor(0.0, 0.0);
  const int wall = f.AddFeature(StateKind::kWall, floor, Eigen::MatrixXd::Zero(2, 5),
                                Eigen::Matrix2d::Identity() * 1e-10);
  const double eps_right = 0.01;
  Eigen::Vector3d truth(0.0, 0.35, 0.0);
  for (int k = 0; k < 1000; ++k) {
    const double left = 10.0, right = 10.0 / (1.0 + eps_right);
    truth = PropagatePose(truth, left, right * (1.0 + eps_right), f.robot());
    f.Predict(left, right);
    if (k % 5 != 4) continue;
    std::vector<BeamObservation> beams;
    for (int i = 0; i < static_cast<int>(f.robot().sensors.size()); ++i) {
      const double z = PredictWallRange(truth, floor, f.robot().sensors[i]).range_m;
      beams.push_back(f.PredictBeam(wall, CornerSegment::kA, i, z));
    }
    f.ApplyUpdate(beams);
  }
  const double difference = f.mean()(4) - f.mean()(3);
  const double sigma = std::sqrt(f.covariance()(3, 3) + f.covariance()(4, 4) -
                                 2.0 * f.covariance()(3, 4));
  EXPECT_NEAR(difference, eps_right, 0.001);
  EXPECT_LT(sigma, 0.002);  // from the prior's 0.028: the wall made it observable
  EXPECT_NEAR(truth(1), 0.35, 1e-9);  // the true path is straight
  EXPECT_NEAR(f.pose().y, truth(1), 0.002);
}

}  // namespace
}  // namespace irslam::slam
