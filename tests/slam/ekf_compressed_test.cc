// Specifies the compressed representation of slam/ekf_slam.h (Guivant & Nebot 2001): fed the
// same calls, it gives the dense filter's mean and covariance to 1e-9 — on a long synthetic
// run with 128 walls and corners, pose clones, an axis direction with linear constraints on
// passive walls, fusion constraints and removals, and through the oracle and scenario
// estimators — while its active part stays a small fraction of the state.
#include <algorithm>
#include <cstdio>
#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "core/angle.h"
#include "core/random.h"
#include "slam/ekf_slam.h"
#include "slam/estimator_def.h"
#include "slam/motion_model.h"
#include "slam/oracle_ekf.h"
#include "slam/scenario/scenario_estimator.h"
#include "tests/slam/synthetic_sim.h"

namespace irslam::slam {
namespace {

constexpr double kTol = 1e-9;

RobotModel Robot() {
  RobotModel robot;
  robot.sensors = DefaultIrSensors();
  return robot;
}

// Largest |a − b| over means (angle entries wrapped) and covariances.
double MeanDifference(const EkfSlam& a, const EkfSlam& b) {
  Eigen::VectorXd d = a.mean() - b.mean();
  d(2) = WrapAngle(d(2));
  for (const StateBlock& s : a.blocks()) {
    const int i = EkfSlam::AngleIndex(s);
    d(i) = WrapAngle(d(i));
  }
  return d.cwiseAbs().maxCoeff();
}
double CovarianceDifference(const EkfSlam& a, const EkfSlam& b) {
  return (a.covariance() - b.covariance()).cwiseAbs().maxCoeff();
}

// A loop track: the rectangle [0, 20] × [0, 10] driven counter-clockwise, walls 0.35 m to the
// robot's right (outside), cut into 0.5 m pieces (each its own feature), and the four
// concave corners of the outer rectangle.
struct TrackFeature {
  StateKind kind;
  Eigen::Vector3d truth;  // wall: (d, φ) about anchor; corner: (x, y, φ_c)
  Vec2 anchor;
  Vec2 near;  // a point of the robot's path from which the robot can see it
};

std::vector<TrackFeature> Track() {
  std::vector<TrackFeature> out;
  const double w = 20.0, h = 10.0, off = 0.35, piece = 0.5;
  struct Edge { Vec2 a, b; double phi; };
  const Edge edges[4] = {{{0, 0}, {w, 0}, 0.0},
                         {{w, 0}, {w, h}, 0.5 * kPi},
                         {{w, h}, {0, h}, kPi},
                         {{0, h}, {0, 0}, -0.5 * kPi}};
  for (const Edge& e : edges) {
    const Vec2 u = UnitVector(e.phi), n = Perp(u);  // n points into the free side
    const double length = std::sqrt(Dot(e.b - e.a, e.b - e.a));
    for (double s = 0.5 * piece; s < length; s += piece) {
      const Vec2 path = e.a + s * u;
      out.push_back({StateKind::kWall, Eigen::Vector3d(0.0, e.phi, 0.0), path - off * n, path});
    }
  }
  // Concave corners of the outer rectangle: arm A along the edge leaving the corner.
  const Vec2 c[4] = {{-off, -off}, {w + off, -off}, {w + off, h + off}, {-off, h + off}};
  const Vec2 p[4] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
  const double phi[4] = {0.0, 0.5 * kPi, kPi, -0.5 * kPi};
  for (int k = 0; k < 4; ++k) {
    out.push_back({StateKind::kConcaveCorner, Eigen::Vector3d(c[k].x, c[k].y, phi[k]), {}, p[k]});
  }
  return out;
}

// The commanded path: straight 0.01 m steps along each edge, 90° left turns in place.
struct Command { double left, right; };
std::vector<Command> Commands(const RobotModel& robot, int laps) {
  const double step_m = 0.01;
  const double counts = step_m / robot.metres_per_count();
  const double turn_counts = 0.25 * kPi * robot.wheel_base_m / robot.metres_per_count();  // 90°
  std::vector<Command> out;
  for (int lap = 0; lap < laps; ++lap) {
    for (int e = 0; e < 4; ++e) {
      const int steps = static_cast<int>(std::lround((e % 2 == 0 ? 20.0 : 10.0) / step_m));
      for (int k = 0; k < steps; ++k) out.push_back({counts, counts});
      for (int k = 0; k < 20; ++k) out.push_back({-turn_counts / 20.0, turn_counts / 20.0});
    }
  }
  return out;
}

// Drives a dense and a compressed filter with identical calls and compares them at every
// global update of the compressed one, and at the end.
TEST(EkfCompressedTest, LongLoopWithManyFeaturesAgreesWithDenseToRounding) {
  for (JacobianMode mode : {JacobianMode::kFej, JacobianMode::kStandard,
                            JacobianMode::kObservabilityConstrained}) {
    const RobotModel robot = Robot();
    OdometryNoise odometry;
    odometry.wheel_scale_sigma_rel = 0.01;  // wheel states in the robot block
    const Pose2 start{0.0, 0.0, 0.0};
    const Eigen::Matrix3d P0 = Eigen::Vector3d(1e-6, 1e-6, 1e-6).asDiagonal();
    EkfSlamOptions compressed_options;
    compressed_options.compressed.enabled = true;
    EkfSlam dense(robot, odometry, mode, start, P0);
    EkfSlam comp(robot, odometry, mode, start, P0, compressed_options);
    EkfSlam truth(robot, OdometryNoise{}, JacobianMode::kStandard, start);  // ranges only
    const std::vector<TrackFeature> track = Track();
    std::vector<int> ids(track.size(), -1), truth_ids(track.size(), -1);
    RandomStream noise(7, "compressed test");
    int axis = -1, clone = -1, clone_born = 0, passive_touches = 0, comparisons = 0;
    int max_active = 0, fused = 0, last_updates = 0;
    double worst_x = 0.0, worst_P = 0.0;
    const std::vector<Command> commands = Commands(robot, 2);
    for (int k = 0; k < static_cast<int>(commands.size()); ++k) {
      for (EkfSlam* f : {&dense, &comp, &truth}) f->Predict(commands[k].left, commands[k].right);
      const Pose2 true_pose = truth.pose();
      const Vec2 tp{true_pose.x, true_pose.y};
      // Map new features within 0.6 m of the path, from the pose estimate (G_x on the pose).
      for (std::size_t i = 0; i < track.size(); ++i) {
        const Vec2 d = track[i].near - tp;
        if (ids[i] != -1 || Dot(d, d) > 0.36) continue;  // −2: fused away
        const TrackFeature& t = track[i];
        const int dim = DimOf(t.kind);
        Eigen::VectorXd value = t.truth.head(dim);
        value(0) += noise.Gaussian(0.0, 0.01);
        value(dim - 1) += noise.Gaussian(0.0, 0.01);
        Eigen::MatrixXd G = Eigen::MatrixXd::Zero(dim, dense.state_size());
        G(0, 1) = 0.5;
        G(dim - 1, 2) = 1.0;
        const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(dim, dim) * 1e-4;
        ids[i] = dense.AddFeature(t.kind, value, G, R, t.anchor);
        EXPECT_EQ(comp.AddFeature(t.kind, value, G, R, t.anchor), ids[i]);
        Eigen::MatrixXd G0 = Eigen::MatrixXd::Zero(dim, truth.state_size());
        truth_ids[i] = truth.AddFeature(t.kind, t.truth.head(dim), G0,
                                        Eigen::MatrixXd::Zero(dim, dim), t.anchor);
        const double e = t.kind == StateKind::kWall ? 0.25 : 0.5;
        for (EkfSlam* f : {&dense, &comp, &truth}) {
          const int id = f == &truth ? truth_ids[i] : ids[i];
          if (t.kind == StateKind::kWall) f->SetExtent(id, -e, e);
          else f->SetExtent(id, e, e);
        }
      }
      // Up to one beam per sensor: the nearest valid prediction among features within 1.2 m,
      // measured from the truth with σ = 2 % of the range.
      std::vector<BeamObservation> dense_beams, comp_beams;
      for (int s = 0; s < 2; ++s) {
        int best = -1;
        double best_range = 0.0;
        for (std::size_t i = 0; i < track.size(); ++i) {
          const Vec2 d = track[i].near - tp;
          if (ids[i] < 0 || Dot(d, d) > 1.44) continue;
          const BeamObservation t = truth.PredictBeam(truth_ids[i], CornerSegment::kA, s, 0.0);
          if (!t.valid || t.predicted_m > 0.8) continue;
          if (best < 0 || t.predicted_m < best_range) {
            best = static_cast<int>(i);
            best_range = t.predicted_m;
          }
        }
        if (best < 0) continue;
        const double z = best_range * (1.0 + noise.Gaussian(0.0, 0.02));
        const BeamObservation a = dense.PredictBeam(ids[best], CornerSegment::kA, s, z);
        const BeamObservation b = comp.PredictBeam(ids[best], CornerSegment::kA, s, z);
        if (!a.valid || !b.valid) continue;
        ASSERT_NEAR(a.nu, b.nu, kTol);
        dense_beams.push_back(a);
        comp_beams.push_back(b);
      }
      if (!dense_beams.empty()) {
        ASSERT_NEAR(dense.MahalanobisSquared(dense_beams), comp.MahalanobisSquared(comp_beams),
                    1e-6);
        dense.ApplyUpdate(dense_beams);
        comp.ApplyUpdate(comp_beams);
      }
      // Stochastic clones: one lives 40 steps in every 100.
      if (k % 100 == 10) {
        clone = dense.AddPoseClone();
        EXPECT_EQ(comp.AddPoseClone(), clone);
        clone_born = k;
      }
      if (clone >= 0 && k - clone_born == 40) {
        dense.RemoveState(clone);
        comp.RemoveState(clone);
        clone = -1;
      }
      // An axis direction founded from the first wall; every 150 steps a linear constraint
      // φ_w − α − kπ/2 = 0 on the oldest unconstrained wall (passive once the robot has moved
      // on: a linear update with H non-zero on B).
      if (axis < 0 && ids[0] >= 0 && k > 200) {
        Eigen::MatrixXd G = Eigen::MatrixXd::Zero(1, dense.state_size());
        G(0, EkfSlam::AngleIndex(*dense.Find(ids[0]))) = 1.0;
        axis = dense.AddFeature(StateKind::kAxis, Eigen::VectorXd::Zero(1), G,
                                Eigen::MatrixXd::Zero(1, 1));
        EXPECT_EQ(comp.AddFeature(StateKind::kAxis, Eigen::VectorXd::Zero(1), G,
                                  Eigen::MatrixXd::Zero(1, 1)), axis);
      }
      if (axis >= 0 && k % 150 == 0) {
        const int target = static_cast<int>((k / 150) % track.size());
        if (ids[target] >= 0 && track[target].kind == StateKind::kWall &&
            dense.Find(ids[target]) != nullptr) {
          const int angle = EkfSlam::AngleIndex(*dense.Find(ids[target]));
          const int alpha = dense.Find(axis)->offset;
          if (!comp.IsActive(angle)) ++passive_touches;
          const double dev = WrapAngle(dense.mean()(angle) - dense.mean()(alpha));
          const double q = 0.5 * kPi * std::round(dev / (0.5 * kPi));
          Eigen::MatrixXd H = Eigen::MatrixXd::Zero(1, dense.state_size());
          H(0, angle) = 1.0;
          H(0, alpha) = -1.0;
          const Eigen::VectorXd nu = Eigen::VectorXd::Constant(1, -(dev - q));
          const Eigen::MatrixXd R = Eigen::MatrixXd::Constant(1, 1, 1e-5);
          dense.ApplyLinearUpdate(H, nu, R);
          comp.ApplyLinearUpdate(H, nu, R);
        }
      }
      // Fusion: in the second lap, every 500 steps two neighbouring pieces of one edge are
      // constrained to one line (d about origin and φ equal), and the second is removed.
      if (k > static_cast<int>(commands.size()) / 2 && k % 500 == 0) {
        const int i = (k / 500 * 7) % 100;
        if (track[i].kind == StateKind::kWall && track[i + 1].kind == StateKind::kWall &&
            std::abs(track[i].truth(1) - track[i + 1].truth(1)) < 1e-12 &&
            dense.Find(ids[i]) != nullptr && dense.Find(ids[i + 1]) != nullptr) {
          const StateBlock& x = *dense.Find(ids[i]);
          const StateBlock& y = *dense.Find(ids[i + 1]);
          // Anchored (d, φ) to the origin's r = d + n(φ)·a, linearised at the estimate.
          const auto row = [&](const StateBlock& b) {
            Eigen::RowVector2d r;
            r << 1.0, -Dot(UnitVector(dense.mean()(b.offset + 1)), b.anchor);  // ∂n/∂φ = −u
            return r;
          };
          Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, dense.state_size());
          H.block(0, x.offset, 1, 2) = row(x);
          H.block(0, y.offset, 1, 2) = -row(y);
          H(1, x.offset + 1) = 1.0;
          H(1, y.offset + 1) = -1.0;
          const auto r_of = [&](const StateBlock& b) {
            const Vec2 n = Perp(UnitVector(dense.mean()(b.offset + 1)));
            return dense.mean()(b.offset) + Dot(n, b.anchor);
          };
          Eigen::VectorXd nu(2);
          nu << -(r_of(x) - r_of(y)), -WrapAngle(dense.mean()(x.offset + 1) -
                                                 dense.mean()(y.offset + 1));
          const Eigen::MatrixXd R = Eigen::Matrix2d::Identity() * 1e-10;
          if (!comp.IsActive(x.offset) || !comp.IsActive(y.offset)) ++passive_touches;
          dense.ApplyLinearUpdate(H, nu, R);
          comp.ApplyLinearUpdate(H, nu, R);
          dense.RemoveState(ids[i + 1]);
          comp.RemoveState(ids[i + 1]);
          ids[i + 1] = -2;
          ++fused;
        }
      }
      max_active = std::max(max_active, comp.active_size());
      ASSERT_NEAR(dense.pose().x, comp.pose().x, kTol) << "step " << k;
      ASSERT_NEAR(dense.pose().theta_rad, comp.pose().theta_rad, kTol) << "step " << k;
      if (comp.global_updates() != last_updates) {
        last_updates = comp.global_updates();
        worst_x = std::max(worst_x, MeanDifference(dense, comp));
        worst_P = std::max(worst_P, CovarianceDifference(dense, comp));
        ASSERT_LE(worst_x, kTol) << "step " << k;
        ASSERT_LE(worst_P, kTol) << "step " << k;
        ++comparisons;
      }
    }
    comp.GlobalUpdate();
    EXPECT_LE(MeanDifference(dense, comp), kTol);
    EXPECT_LE(CovarianceDifference(dense, comp), kTol);
    std::printf("%s: %zu features, state %d, max active %d, %d global updates, %d passive "
                "touches, %d fusions, worst |dx| %.2e |dP| %.2e, end |dx| %.2e |dP| %.2e\n",
                std::string(EstimatorName(mode)).c_str(), track.size(), dense.state_size(),
                max_active, comparisons, passive_touches, fused, worst_x, worst_P,
                MeanDifference(dense, comp), CovarianceDifference(dense, comp));
    // The run did what it is named after: many features, many global updates, passive
    // parts touched, and an active part far smaller than the state.
    EXPECT_GE(static_cast<int>(track.size()), 100);
    EXPECT_GE(comparisons, 40) << "global updates";
    EXPECT_GE(passive_touches, 10);
    EXPECT_GE(fused, 3);
    EXPECT_LT(max_active, dense.state_size() / 4)
        << "max active " << max_active << " of " << dense.state_size();
    // The estimate is a real one: the track's walls were corrected towards the truth. Not
    // for "oc": it takes the unobservable directions of a new feature from G_x, and this
    // test's G_x (d on the pose's y by 0.5) is not a rigid motion's, so its projection
    // removes observable information here (measured: 2.4 m off); the agreement above holds.
    if (mode != JacobianMode::kObservabilityConstrained) {
      EXPECT_LT(std::abs(dense.pose().x - truth.pose().x), 0.05);
    }
  }
}

// A copy (a hypothesis branch) shares the passive part: updating the copy leaves the
// original's belief exactly as it was, and each follows its own dense twin.
TEST(EkfCompressedTest, CopiesAreIndependentBeliefs) {
  const RobotModel robot = Robot();
  EkfSlamOptions options;
  options.compressed.enabled = true;
  const Eigen::Matrix3d P0 = Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal();
  EkfSlam dense(robot, OdometryNoise{}, JacobianMode::kFej, Pose2{0.5, 0.35, 0.0}, P0);
  EkfSlam comp(robot, OdometryNoise{}, JacobianMode::kFej, Pose2{0.5, 0.35, 0.0}, P0, options);
  // The floor wall under the robot, and 30 walls far away (passive after a global update).
  std::vector<int> ids;
  for (int i = 0; i <= 30; ++i) {
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(2, dense.state_size());
    G(0, 1) = 1.0;
    G(1, 2) = 1.0;
    const Eigen::Vector2d wall(i == 0 ? 0.0 : 0.1 * i, i == 0 ? 0.0 : 0.05 * i);
    const Vec2 anchor{i == 0 ? 0.0 : 5.0 + i, 0.0};
    ids.push_back(dense.AddFeature(StateKind::kWall, wall, G, Eigen::Matrix2d::Identity() * 1e-4,
                                   anchor));
    comp.AddFeature(StateKind::kWall, wall, G, Eigen::Matrix2d::Identity() * 1e-4, anchor);
  }
  for (EkfSlam* f : {&dense, &comp}) f->SetExtent(ids[0], -1.0, 1.0);
  comp.GlobalUpdate();
  ASSERT_LT(comp.active_size(), 10);
  const auto update = [&](EkfSlam& f, double z0, double z1) {
    const BeamObservation beams[2] = {f.PredictBeam(ids[0], CornerSegment::kA, 0, z0),
                                      f.PredictBeam(ids[0], CornerSegment::kA, 1, z1)};
    f.ApplyUpdate(beams);
  };
  update(dense, 0.18, 0.33);
  update(comp, 0.18, 0.33);
  EkfSlam dense_branch = dense;
  EkfSlam comp_branch = comp;
  for (int k = 0; k < 20; ++k) {
    for (EkfSlam* f : {&dense_branch, &comp_branch}) {
      f->Predict(5.0, 5.0);
      update(*f, 0.19, 0.31);
    }
  }
  EXPECT_LE(MeanDifference(dense, comp), kTol);
  EXPECT_LE(CovarianceDifference(dense, comp), kTol);
  EXPECT_LE(MeanDifference(dense_branch, comp_branch), kTol);
  EXPECT_LE(CovarianceDifference(dense_branch, comp_branch), kTol);
  EXPECT_GT(MeanDifference(dense, dense_branch), 1e-4);  // the branch did move
  // Entry reads without a global update equal the assembled covariance.
  const int far = dense.Find(ids[20])->offset;
  EXPECT_FALSE(comp_branch.IsActive(far));
  const int before = comp_branch.global_updates();
  EXPECT_NEAR(comp_branch.CovarianceEntry(far, 0), dense_branch.covariance()(far, 0), kTol);
  EXPECT_NEAR(comp_branch.CovarianceEntry(far, far + 1), dense_branch.covariance()(far, far + 1),
              kTol);
  EXPECT_EQ(comp_branch.global_updates(), before);
}

// The oracle and scenario estimators built with the compressed filter (small radii, so the
// active part changes many times in a small room) give the dense filter's poses, maps and
// decisions.
TEST(EkfCompressedTest, EstimatorsGiveTheDenseEstimate) {
  for (bool scenario : {false, true}) {
    for (const testing::SyntheticRoom& room : {testing::LRoom(), testing::RectangleRoom(4.0, 3.0)}) {
      testing::SyntheticDef sim_def;
      sim_def.seed = 3;
      testing::SyntheticSim sim_a(room, sim_def), sim_b(room, sim_def);
      EstimatorDef def;
      def.jacobians = JacobianMode::kFej;
      def.robot = sim_a.robot();
      def.start = sim_a.start();
      def.compressed.enabled = false;
      EstimatorDef def_c = def;
      def_c.compressed.enabled = true;
      def_c.compressed.enter_radius_m = 0.5;
      def_c.compressed.active_radius_m = 0.7;
      def_c.compressed.leave_radius_m = 1.0;
      def_c.compressed.recheck_distance_m = 0.1;
      std::unique_ptr<Estimator> a, b;
      if (scenario) {
        a = MakeScenarioEkf(def);
        b = MakeScenarioEkf(def_c);
      } else {
        a = std::make_unique<OracleEkf>(def, testing::TopologyOf(room));
        b = std::make_unique<OracleEkf>(def_c, testing::TopologyOf(room));
      }
      double worst_pose = 0.0;
      SCOPED_TRACE(scenario ? "scenario" : "oracle");
      SCOPED_TRACE(room.edges());
      for (int k = 0; k < 100 * 600; ++k) {  // 600 s at 100 Hz
        const testing::SyntheticFrame f = sim_a.Step();
        sim_b.Step();
        a->Predict(f.ticks_left, f.ticks_right);
        b->Predict(f.ticks_left, f.ticks_right);
        if (!f.scan.empty()) {
          a->Update(f.scan, scenario ? nullptr : &f.labels);
          b->Update(f.scan, scenario ? nullptr : &f.labels);
        }
        const Pose2 pa = a->pose(), pb = b->pose();
        worst_pose = std::max({worst_pose, std::abs(pa.x - pb.x), std::abs(pa.y - pb.y),
                               std::abs(WrapAngle(pa.theta_rad - pb.theta_rad))});
        ASSERT_LE((a->pose_covariance() - b->pose_covariance()).cwiseAbs().maxCoeff(), kTol);
      }
      EXPECT_LE(worst_pose, kTol);
      const std::vector<MapFeature> ma = a->map(), mb = b->map();
      ASSERT_EQ(ma.size(), mb.size());
      ASSERT_GE(ma.size(), 2u);
      if (!scenario) {  // the active part did change: many global updates
        EXPECT_GE(static_cast<const OracleEkf&>(*b).filter().global_updates(), 20);
      }
      for (std::size_t i = 0; i < ma.size(); ++i) {
        EXPECT_LE((ma[i].params - mb[i].params).cwiseAbs().maxCoeff(), kTol);
        EXPECT_LE((ma[i].covariance - mb[i].covariance).cwiseAbs().maxCoeff(), kTol);
      }
      const EstimatorCounters ca = a->counters(), cb = b->counters();
      EXPECT_EQ(ca.beams_used, cb.beams_used);
      EXPECT_EQ(ca.walls_initialised, cb.walls_initialised);
      EXPECT_EQ(a->decisions().size(), b->decisions().size());
    }
  }
}

}  // namespace
}  // namespace irslam::slam
