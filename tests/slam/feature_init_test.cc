// Specifies slam/feature_init.h: hit points, TLS walls and corners from a wall (SPEC §5.3).
#include "slam/feature_init.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/angle.h"
#include "core/random.h"
#include "slam/wall_model.h"
#include "tests/slam/numeric_diff.h"

namespace irslam::slam {
namespace {

using testing::NumericJacobian;

TEST(FeatureInitTest, HitPointLiesOnThePredictedWall) {
  const SensorModel sensor{Pose2{0.12, -0.12, DegToRad(-45.0)}};
  const Eigen::Vector3d pose(1.0, 0.4, DegToRad(15.0));
  const Eigen::Vector2d wall(0.0, 0.0);
  const double z = PredictWallRange(pose, wall, sensor).range_m;
  const HitPoint hit = ComputeHitPoint(pose, sensor, z);
  EXPECT_NEAR(WallSignedDistance(wall, hit.point), 0.0, 1e-12);
}

TEST(FeatureInitTest, HitPointJacobiansMatchFiniteDifferences) {
  const SensorModel sensor{Pose2{0.12, -0.12, DegToRad(-45.0)}};
  const Eigen::Vector3d pose(1.0, 0.4, DegToRad(-115.0));
  const double z = 0.37;
  const HitPoint hit = ComputeHitPoint(pose, sensor, z);
  const auto point = [&](const Eigen::Vector3d& x, double r) -> Eigen::VectorXd {
    const Vec2 p = ComputeHitPoint(x, sensor, r).point;
    return Eigen::Vector2d(p.x, p.y);
  };
  const Eigen::MatrixXd Jx = NumericJacobian([&](const Eigen::VectorXd& x) { return point(x, z); }, pose);
  const Eigen::MatrixXd Jz = NumericJacobian(
      [&](const Eigen::VectorXd& r) { return point(pose, r(0)); }, Eigen::VectorXd::Constant(1, z));
  EXPECT_LT((hit.J_pose - Jx).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((hit.J_range - Jz).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(FeatureInitTest, TwoPointWallIsTheLineThroughThemWithFreeSpaceOnTheLeft) {
  // Points on x = 2 (vertical: the slope form of the thesis fails here), free side x < 2.
  const WallFit fit = FitWallTls({{2.0, 0.3}, {2.0, 1.1}}, Vec2{1.5, 0.5});
  EXPECT_NEAR(fit.wall(1), DegToRad(90.0), 1e-12);  // n(90°) = (−1, 0) points to x < 2
  EXPECT_NEAR(fit.wall(0), -2.0, 1e-12);
  const WallFit other_side = FitWallTls({{2.0, 0.3}, {2.0, 1.1}}, Vec2{2.5, 0.5});
  EXPECT_NEAR(other_side.wall(1), DegToRad(-90.0), 1e-12);
  EXPECT_NEAR(other_side.wall(0), 2.0, 1e-12);
}

TEST(FeatureInitTest, TlsRecoversANoiselessLine) {
  const double phi = DegToRad(-33.0), r = 0.7;
  const Vec2 n{-std::sin(phi), std::cos(phi)}, u = UnitVector(phi);
  std::vector<Vec2> points;
  for (double s : {-0.4, -0.1, 0.05, 0.3, 0.55}) points.push_back(r * n + s * u);
  const WallFit fit = FitWallTls(points, r * n + 0.3 * n);
  EXPECT_NEAR(fit.wall(0), r, 1e-12);
  EXPECT_NEAR(fit.wall(1), phi, 1e-12);
}

TEST(FeatureInitTest, TlsJacobianMatchesFiniteDifferences) {
  RandomStream random(7, "tls-jacobian-test");
  const double phi = DegToRad(140.0), r = -0.5;
  const Vec2 n{-std::sin(phi), std::cos(phi)}, u = UnitVector(phi);
  Eigen::VectorXd flat(12);
  for (int i = 0; i < 6; ++i) {
    const Vec2 p = r * n + (0.1 * i) * u + random.Gaussian(0.0, 0.02) * n;
    flat(2 * i) = p.x;
    flat(2 * i + 1) = p.y;
  }
  const Vec2 free_point = r * n + 0.4 * n;
  const auto fit = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
    std::vector<Vec2> pts;
    for (int i = 0; i < v.size() / 2; ++i) pts.push_back({v(2 * i), v(2 * i + 1)});
    return FitWallTls(pts, free_point).wall;
  };
  std::vector<Vec2> pts;
  for (int i = 0; i < 6; ++i) pts.push_back({flat(2 * i), flat(2 * i + 1)});
  const WallFit analytic = FitWallTls(pts, free_point);
  const Eigen::MatrixXd numeric = NumericJacobian(fit, flat);
  EXPECT_LT((analytic.J_points - numeric).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(FeatureInitTest, TlsRejectsDegenerateInput) {
  EXPECT_THROW(FitWallTls({{1.0, 1.0}}, Vec2{}), std::invalid_argument);
  EXPECT_THROW(FitWallTls({{1.0, 1.0}, {1.0, 1.0}}, Vec2{}), std::invalid_argument);
}

TEST(FeatureInitTest, CornerIsTheProjectionOfThePointOntoTheWall) {
  // Known wall y = 0.5 along +x (free above), point (3, 1.4) on a wall x = 3.
  const CornerInit init = InitCornerFromWall(Eigen::Vector2d(0.5, 0.0), Vec2{3.0, 1.4},
                                             CornerType::kConcave, CornerSegment::kB);
  EXPECT_NEAR(init.corner(0), 3.0, 1e-12);
  EXPECT_NEAR(init.corner(1), 0.5, 1e-12);
  EXPECT_NEAR(init.corner(2), DegToRad(90.0), 1e-12);
  // The known wall is exactly the corner's segment it was declared to become.
  for (CornerType type : {CornerType::kConcave, CornerType::kConvex}) {
    for (CornerSegment seg : {CornerSegment::kA, CornerSegment::kB}) {
      const Eigen::Vector2d wall(-0.8, DegToRad(37.0));
      const CornerInit c = InitCornerFromWall(wall, Vec2{0.4, 1.9}, type, seg);
      const Eigen::Vector2d back = CornerSegmentWall(c.corner, type, seg);
      EXPECT_NEAR(back(0), wall(0), 1e-12);
      EXPECT_NEAR(WrapAngle(back(1) - wall(1)), 0.0, 1e-12);
    }
  }
}

// Thesis eq. 35–36 with b₁ = r_w / cos φ_w (the intercept of y = tan φ_w x + b₁, SPEC §5.3):
//   x_c = (y_z − b₁ + x_z / tan φ_w) / (tan φ_w + 1 / tan φ_w)
//   y_c = b₁ + tan φ_w · x_c
TEST(FeatureInitTest, CornerEqualsThesisEquations35And36WhereDefined) {
  RandomStream random(11, "corner-thesis-test");
  for (int trial = 0; trial < 50; ++trial) {
    const double phi = random.Uniform(-kPi, kPi);
    if (std::abs(std::cos(phi)) < 0.05 || std::abs(std::sin(phi)) < 0.05) continue;
    const double r = random.Uniform(-2.0, 2.0);
    const Vec2 point{random.Uniform(-3.0, 3.0), random.Uniform(-3.0, 3.0)};
    const double b1 = r / std::cos(phi);
    const double t = std::tan(phi);
    const double x_c = (point.y - b1 + point.x / t) / (t + 1.0 / t);
    const double y_c = b1 + t * x_c;
    const CornerInit init = InitCornerFromWall(Eigen::Vector2d(r, phi), point,
                                               CornerType::kConcave, CornerSegment::kA);
    EXPECT_NEAR(init.corner(0), x_c, 1e-9);
    EXPECT_NEAR(init.corner(1), y_c, 1e-9);
    EXPECT_NEAR(init.corner(2), phi, 1e-12);  // eq. 28: φ_c = φ_w,L
  }
}

TEST(FeatureInitTest, CornerJacobiansMatchFiniteDifferences) {
  const Eigen::Vector2d wall(-0.8, DegToRad(37.0));
  const Vec2 point{0.4, 1.9};
  for (CornerType type : {CornerType::kConcave, CornerType::kConvex}) {
    for (CornerSegment seg : {CornerSegment::kA, CornerSegment::kB}) {
      const CornerInit init = InitCornerFromWall(wall, point, type, seg);
      const Eigen::MatrixXd Jp = NumericJacobian(
          [&](const Eigen::VectorXd& p) -> Eigen::VectorXd {
            return InitCornerFromWall(wall, Vec2{p(0), p(1)}, type, seg).corner;
          },
          Eigen::Vector2d(point.x, point.y));
      const Eigen::MatrixXd Jw = NumericJacobian(
          [&](const Eigen::VectorXd& w) -> Eigen::VectorXd {
            return InitCornerFromWall(w, point, type, seg).corner;
          },
          wall);
      EXPECT_LT((init.J_point - Jp).cwiseAbs().maxCoeff(), 1e-8);
      EXPECT_LT((init.J_wall - Jw).cwiseAbs().maxCoeff(), 1e-8);
    }
  }
}

}  // namespace
}  // namespace irslam::slam
