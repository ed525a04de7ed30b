// Specifies slam/rectilinear.h: the rectilinear prior founds an axis family from a wall,
// constrains walls that are on it by the exact Gaussian conditioning (hand computation),
// leaves diagonal and slightly-off walls free, and decides nothing while a wall's direction
// is too uncertain to tell.
#include "slam/rectilinear.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/angle.h"
#include "slam/ekf_slam.h"

namespace irslam::slam {
namespace {

RobotModel Robot() {
  RobotModel robot;
  robot.sensors = DefaultIrSensors();
  return robot;
}

EkfSlam Filter() {
  return EkfSlam(Robot(), OdometryNoise{}, JacobianMode::kFej, Pose2{0.0, 0.0, 0.0},
                 Eigen::Matrix3d(Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal()));
}

// A wall of direction φ known to σ_φ, independent of the pose and of the other walls.
int AddWall(EkfSlam& f, double d, double phi, double sigma_phi) {
  const Eigen::MatrixXd G = Eigen::MatrixXd::Zero(2, f.state_size());
  return f.AddFeature(StateKind::kWall, Eigen::Vector2d(d, phi), G,
                      Eigen::Matrix2d(Eigen::Vector2d(1e-4, sigma_phi * sigma_phi).asDiagonal()),
                      Vec2{1.0, 2.0});
}

double Phi(const EkfSlam& f, int id) { return f.mean()(EkfSlam::AngleIndex(*f.Find(id))); }
double VarPhi(const EkfSlam& f, int id) {
  const int i = EkfSlam::AngleIndex(*f.Find(id));
  return f.covariance()(i, i);
}

TEST(RectilinearTest, FirstWallFoundsAFamilyThatCopiesItsDirection) {
  EkfSlam f = Filter();
  const int w = AddWall(f, 0.5, DegToRad(91.0), DegToRad(0.5));
  RectilinearPrior prior;
  EXPECT_EQ(prior.Apply(f), 0);
  ASSERT_EQ(prior.families().size(), 1u);
  const StateBlock* axis = f.Find(prior.families()[0]);
  ASSERT_NE(axis, nullptr);
  EXPECT_EQ(axis->kind, StateKind::kAxis);
  EXPECT_EQ(axis->dim, 1);
  // α = φ − π/2 (folded into [−π/4, π/4]), perfectly correlated with φ.
  EXPECT_NEAR(f.mean()(axis->offset), DegToRad(1.0), 1e-12);
  const int i = EkfSlam::AngleIndex(*f.Find(w));
  EXPECT_NEAR(f.covariance()(axis->offset, axis->offset), f.covariance()(i, i), 1e-15);
  EXPECT_NEAR(f.covariance()(axis->offset, i), f.covariance()(i, i), 1e-15);
  EXPECT_TRUE(prior.on_axis(w));
}

TEST(RectilinearTest, PerpendicularWallIsConditionedExactlyOnTheAxis) {
  EkfSlam f = Filter();
  const double s1 = DegToRad(0.5), s2 = DegToRad(1.2);
  const int w1 = AddWall(f, 0.5, DegToRad(0.3), s1);
  RectilinearPrior prior;
  prior.Apply(f);
  const int w2 = AddWall(f, 1.0, DegToRad(90.0 - 0.4), s2);
  EXPECT_EQ(prior.Apply(f), 1);
  EXPECT_TRUE(prior.on_axis(w2));
  // Hand computation: δ = φ2 − φ1 − π/2 = −0.7°, S = σ1² + σ2², constraint noise σ_t².
  // Conditioning on δ + e = 0 (e ~ N(0, σ_t²)): δ_post = δ·σ_t²/(S + σ_t²),
  // var(φ2)_post = σ2² − σ2⁴/(S + σ_t²).
  const double st = prior.options().tolerance_rad;
  const double delta = DegToRad(-0.7), S = s1 * s1 + s2 * s2;
  const double delta_post = Phi(f, w2) - Phi(f, w1) - 0.5 * kPi;
  EXPECT_NEAR(delta_post, delta * st * st / (S + st * st), 1e-9);
  EXPECT_NEAR(VarPhi(f, w2), s2 * s2 - s2 * s2 * s2 * s2 / (S + st * st), 1e-12);
  // The first wall moves by its share: −δ·σ1²/(S + σ_t²).
  EXPECT_NEAR(Phi(f, w1) - DegToRad(0.3), delta * s1 * s1 / (S + st * st), 1e-9);
}

TEST(RectilinearTest, DiagonalWallStaysFreeAndFoundsTheSecondFamily) {
  // The slanted wall of a 135° corner: 45° off the axes.
  EkfSlam f = Filter();
  AddWall(f, 0.5, 0.0, DegToRad(0.5));
  RectilinearPrior prior;
  prior.Apply(f);
  const double diagonal = DegToRad(45.0 + 0.2);
  const int w = AddWall(f, 1.0, diagonal, DegToRad(0.6));
  EXPECT_EQ(prior.Apply(f), 0);
  EXPECT_EQ(Phi(f, w), diagonal);  // never moved
  EXPECT_EQ(prior.families().size(), 2u);
  // A third wall parallel to the diagonal one is on the second family.
  const int w3 = AddWall(f, 2.0, DegToRad(135.0 + 0.1), DegToRad(0.6));
  EXPECT_EQ(prior.Apply(f), 1);
  EXPECT_TRUE(prior.on_axis(w3));
  EXPECT_NEAR(Phi(f, w3) - Phi(f, w) - 0.5 * kPi, 0.0, DegToRad(0.25));
}

TEST(RectilinearTest, SlightlyOffAxisWallIsFreeOnceItsDirectionIsKnown) {
  // A 3.56° wall (as in r2v_022236b3): known to 0.3°, it is 12σ off the axis.
  EkfSlam f = Filter();
  AddWall(f, 0.5, 0.0, DegToRad(0.2));
  RectilinearOptions one_family;
  one_family.max_families = 1;
  RectilinearPrior prior(one_family);
  prior.Apply(f);
  const double off = DegToRad(90.0 + 3.56);
  const int w = AddWall(f, 1.0, off, DegToRad(0.3));
  EXPECT_EQ(prior.Apply(f), 0);
  EXPECT_TRUE(prior.free(w));
  EXPECT_EQ(Phi(f, w), off);
}

TEST(RectilinearTest, NothingIsDecidedWhileTheDirectionIsTooUncertain) {
  // σ = 3°: an on-axis wall and a 3.56° wall cannot be told apart yet.
  EkfSlam f = Filter();
  AddWall(f, 0.5, 0.0, DegToRad(0.2));
  RectilinearPrior prior;
  prior.Apply(f);
  const int on = AddWall(f, 1.0, DegToRad(90.0), DegToRad(3.0));
  const int off = AddWall(f, 1.5, DegToRad(93.56), DegToRad(3.0));
  EXPECT_EQ(prior.Apply(f), 0);
  EXPECT_FALSE(prior.on_axis(on) || prior.free(on));
  EXPECT_FALSE(prior.on_axis(off) || prior.free(off));
  EXPECT_EQ(prior.families().size(), 1u);
}

TEST(RectilinearTest, DisabledPriorChangesNothing) {
  EkfSlam f = Filter();
  AddWall(f, 0.5, 0.0, DegToRad(0.2));
  AddWall(f, 1.0, DegToRad(90.5), DegToRad(1.0));
  const Eigen::VectorXd x = f.mean();
  RectilinearOptions off;
  off.enabled = false;
  RectilinearPrior prior(off);
  EXPECT_EQ(prior.Apply(f), 0);
  EXPECT_EQ(f.mean(), x);
  EXPECT_TRUE(prior.families().empty());
}

}  // namespace
}  // namespace irslam::slam
