// The IR range finder model (SPEC §4): fan of rays, σ = σ_rel·d, no return beyond max range,
// invalid under min range, dropout; and its ray casting into the Box2D world.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "core/angle.h"
#include "engine/ir_sensor.h"
#include "engine/simulation.h"
#include "test_worlds.h"

namespace irslam::engine {
namespace {

// Ray intersection with the infinite line x = wall_x (the analytic world of the unit tests).
class VerticalLineCaster : public RayCaster {
 public:
  explicit VerticalLineCaster(double wall_x) : wall_x_(wall_x) {}
  std::optional<RayHit> CastRay(Vec2 from, Vec2 to) const override {
    if (to.x == from.x) return std::nullopt;
    const double t = (wall_x_ - from.x) / (to.x - from.x);
    if (t < 0.0 || t > 1.0) return std::nullopt;
    RayHit hit;
    hit.fraction = t;
    hit.point = from + t * (to - from);
    return hit;
  }

 private:
  double wall_x_;
};

worlds::IrSensorDef ForwardSensor() {
  worlds::IrSensorDef def;
  def.robot_from_sensor = {0.0, 0.0, 0.0};
  return def;
}

struct Moments {
  double mean{0.0}, sigma{0.0};
  int valid{0};
};

Moments ReadMany(const IrSensor& sensor, const IrTruth& truth, int n, std::uint64_t seed) {
  RandomStream noise(seed, "ir_noise"), dropout(seed, "ir_dropout");
  double sum = 0.0, sum2 = 0.0;
  Moments m;
  for (int i = 0; i < n; ++i) {
    const RangeReading r = sensor.Read(truth, noise, dropout);
    if (!r.valid()) continue;
    ++m.valid;
    sum += r.range_m;
    sum2 += r.range_m * r.range_m;
  }
  m.mean = sum / m.valid;
  m.sigma = std::sqrt(std::max(0.0, sum2 / m.valid - m.mean * m.mean) * m.valid / (m.valid - 1.0));
  return m;
}

class IrNoiseTest : public ::testing::TestWithParam<double> {};

TEST_P(IrNoiseTest, MeanAndSigmaOfTenThousandReadingsMatchTheModel) {
  const double d = GetParam();
  const IrSensor sensor(ForwardSensor());
  const IrTruth truth = sensor.Trace({0.0, 0.0, 0.0}, VerticalLineCaster(d));
  ASSERT_TRUE(truth.hit);
  ASSERT_NEAR(truth.range_m, d, 1e-12);  // the central ray is the nearest on a face-on wall
  const Moments m = ReadMany(sensor, truth, 10000, 7);
  EXPECT_EQ(m.valid, 10000);
  EXPECT_NEAR(m.mean, d, 0.03 * d);
  EXPECT_NEAR(m.sigma, 0.10 * d, 0.03 * 0.10 * d);
}

INSTANTIATE_TEST_SUITE_P(Distances, IrNoiseTest, ::testing::Values(0.15, 0.3, 0.5, 0.75));

TEST(IrSensorTest, ReportsNoReturnBeyondMaxRange) {
  const IrSensor sensor(ForwardSensor());
  RandomStream noise(1, "ir_noise"), dropout(1, "ir_dropout");
  const IrTruth far = sensor.Trace({0.0, 0.0, 0.0}, VerticalLineCaster(0.81));
  EXPECT_FALSE(far.hit);
  for (int i = 0; i < 1000; ++i) {
    EXPECT_EQ(sensor.Read(far, noise, dropout).status, RangeReading::Status::kNoReturn);
  }
  // Just inside max range the reading is valid, even when noise pushes it past 0.8 m.
  const IrTruth near = sensor.Trace({0.0, 0.0, 0.0}, VerticalLineCaster(0.79));
  ASSERT_TRUE(near.hit);
  int above_max = 0;
  for (int i = 0; i < 1000; ++i) {
    const RangeReading r = sensor.Read(near, noise, dropout);
    ASSERT_TRUE(r.valid());
    above_max += r.range_m > 0.8;
  }
  EXPECT_GT(above_max, 100);  // P(z > 0.8) = P(ε > 0.127) ≈ 0.45
}

TEST(IrSensorTest, ReportsInvalidUnderMinRange) {
  const IrSensor sensor(ForwardSensor());
  RandomStream noise(1, "ir_noise"), dropout(1, "ir_dropout");
  const IrTruth close = sensor.Trace({0.0, 0.0, 0.0}, VerticalLineCaster(0.09));
  ASSERT_TRUE(close.hit);
  for (int i = 0; i < 1000; ++i) {
    EXPECT_EQ(sensor.Read(close, noise, dropout).status, RangeReading::Status::kInvalid);
  }
}

TEST(IrSensorTest, DropoutLosesTheConfiguredFractionOfReadings) {
  worlds::IrSensorDef def = ForwardSensor();
  def.dropout = 0.2;
  const IrSensor sensor(def);
  const IrTruth truth = sensor.Trace({0.0, 0.0, 0.0}, VerticalLineCaster(0.4));
  RandomStream noise(3, "ir_noise"), dropout(3, "ir_dropout");
  const int n = 10000;
  int lost = 0;
  for (int i = 0; i < n; ++i) lost += sensor.Read(truth, noise, dropout).status == RangeReading::Status::kNoReturn;
  // Binomial σ = sqrt(n·p·(1−p)) = 40; ±4σ.
  EXPECT_NEAR(lost, 2000, 160);
}

TEST(IrSensorTest, NearestRayOfTheFanGivesTheRangeOnAnObliqueWall) {
  // Beam at 30° to the wall normal: the fan ray closest to the normal is nearest,
  // d = x_w / cos(30° − 2°).
  const IrSensor sensor(ForwardSensor());
  const double beam = DegToRad(30.0);
  const IrTruth truth = sensor.Trace({0.0, 0.0, beam}, VerticalLineCaster(0.4));
  ASSERT_TRUE(truth.hit);
  EXPECT_NEAR(truth.range_m, 0.4 / std::cos(beam - DegToRad(2.0)), 1e-12);
}

// --- Ray casting into Box2D -------------------------------------------------------------

// Ray/convex polygon intersection: the smallest t ≥ 0 on from + t·(to − from), t ≤ 1.
std::optional<double> RayPolygon(Vec2 from, Vec2 to, const std::vector<Vec2>& poly) {
  std::optional<double> best;
  const Vec2 d = to - from;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()], e = b - a;
    const double den = Cross(d, e);
    if (std::abs(den) < 1e-15) continue;
    const double t = Cross(a - from, e) / den, s = Cross(a - from, d) / den;
    if (t >= 0.0 && t <= 1.0 && s >= 0.0 && s <= 1.0 && (!best || t < *best)) best = t;
  }
  return best;
}

class WallOrientationTest : public ::testing::TestWithParam<int> {};

// A 1 m long, 0.1 m thick wall crossing the beam 0.5 m ahead of the sensor at every
// orientation; the parallel case is offset sideways by 0.3 m (no return).
TEST_P(WallOrientationTest, RangeMatchesAnalyticIntersectionAtEveryOrientation) {
  const double alpha = DegToRad(GetParam());
  worlds::World w = testing::BoxRoom(6.0, 6.0);
  worlds::IrSensorDef sensor;
  sensor.robot_from_sensor = {w.robot.radius_m, 0.0, 0.0};
  w.robot.sensors = {sensor};
  w.start = {1.5, 3.0, 0.0};
  const Vec2 origin{1.5 + w.robot.radius_m, 3.0};
  const bool parallel = std::abs(std::sin(alpha)) < 1e-9;
  const Vec2 centre = origin + Vec2{0.5, parallel ? 0.3 : 0.0};
  const Vec2 u = UnitVector(alpha), n = Perp(u);
  worlds::WallDef wall;
  wall.points = {centre - 0.5 * u, centre + 0.5 * u};
  w.walls.push_back(wall);
  const std::vector<Vec2> box = {centre - 0.5 * u - 0.05 * n, centre + 0.5 * u - 0.05 * n,
                                 centre + 0.5 * u + 0.05 * n, centre - 0.5 * u + 0.05 * n};
  std::optional<double> expected;
  for (int k = 0; k < sensor.fan_rays; ++k) {
    const double off = sensor.fan_aperture_rad * (static_cast<double>(k) / (sensor.fan_rays - 1) - 0.5);
    const auto t = RayPolygon(origin, origin + sensor.max_range_m * UnitVector(off), box);
    if (t && (!expected || *t * sensor.max_range_m < *expected)) expected = *t * sensor.max_range_m;
  }

  Simulation sim(w, SimulationDef{});
  SensorFrame frame;
  while (!frame.has_scan()) frame = sim.Step({0.0, 0.0});
  const BeamTruth& beam = sim.truth().beams.at(0);
  if (!expected) {
    EXPECT_FALSE(beam.hit);
    EXPECT_EQ(frame.ranges[0].status, RangeReading::Status::kNoReturn);
  } else {
    ASSERT_TRUE(beam.hit);
    EXPECT_NEAR(beam.true_range_m, *expected, 2e-5);  // Box2D works in float
    EXPECT_EQ(frame.ranges[0].status, RangeReading::Status::kValid);
    EXPECT_EQ(beam.obstacle, -1);
    EXPECT_FALSE(beam.clutter);
  }
}

INSTANTIATE_TEST_SUITE_P(Degrees, WallOrientationTest, ::testing::Range(0, 180, 15));

TEST(IrSensorTest, RobotsOwnBodyIsNeverHit) {
  // One sensor at the centre (inside the body), one behind the robot looking forward
  // through it: both must see the x = 4 wall, not the robot.
  worlds::World w = testing::BoxRoom(4.0, 3.0);
  worlds::IrSensorDef inside, behind;
  inside.robot_from_sensor = {0.0, 0.0, 0.0};
  behind.robot_from_sensor = {-0.3, 0.0, 0.0};
  w.robot.sensors = {inside, behind};
  w.start = {3.6, 1.5, 0.0};
  Simulation sim(w, SimulationDef{});
  SensorFrame frame;
  while (!frame.has_scan()) frame = sim.Step({0.0, 0.0});
  ASSERT_EQ(sim.truth().beams.size(), 2u);
  for (const BeamTruth& b : sim.truth().beams) {
    ASSERT_TRUE(b.hit);
    EXPECT_NEAR(b.point.x, 4.0, 1e-5);
  }
  EXPECT_NEAR(sim.truth().beams[0].true_range_m, 0.4, 1e-5);
  EXPECT_NEAR(sim.truth().beams[1].true_range_m, 0.7, 1e-5);
}

TEST(IrSensorTest, RobotAloneInOpenSpaceSeesNothing) {
  Simulation sim(testing::BoxRoom(6.0, 6.0), SimulationDef{});
  SensorFrame frame;
  while (!frame.has_scan()) frame = sim.Step({0.0, 0.0});
  for (const RangeReading& r : frame.ranges) EXPECT_EQ(r.status, RangeReading::Status::kNoReturn);
  for (const BeamTruth& b : sim.truth().beams) EXPECT_FALSE(b.hit);
}

TEST(IrSensorTest, ScansArriveAtTheSensorRate) {
  Simulation sim(testing::BoxRoom(4.0, 3.0), SimulationDef{});
  int scans = 0;
  for (int i = 0; i < 100; ++i) scans += sim.Step({0.0, 0.0}).has_scan();  // 1 s
  EXPECT_EQ(scans, 20);
}

TEST(IrSensorTest, BeamLabelsNameTheTrueWallHit) {
  // Robot near the y = 0 wall facing +x: the right beam (ψ = −90°) hits that wall.
  worlds::World w = testing::BoxRoom(4.0, 3.0);
  w.start = {2.0, 0.5, 0.0};
  Simulation sim(w, SimulationDef{});
  SensorFrame frame;
  while (!frame.has_scan()) frame = sim.Step({0.0, 0.0});
  const BeamTruth& side = sim.truth().beams.at(0);
  ASSERT_TRUE(side.hit);
  EXPECT_NEAR(side.true_range_m, 0.5 - w.robot.radius_m, 1e-5);
  ASSERT_GE(side.true_wall, 0);
  const worlds::TrueWall& wall = sim.true_map().walls.at(side.true_wall);
  EXPECT_NEAR(wall.a.y, 0.0, 1e-6);  // the true map's union is exact to ~1e-7 m
  EXPECT_NEAR(wall.b.y, 0.0, 1e-6);
}

TEST(IrSensorTest, CircleObstacleIsLabelledClutter) {
  worlds::World w = testing::BoxRoom(4.0, 3.0);
  w.start = {2.0, 1.5, 0.0};
  worlds::ObstacleDef leg;
  leg.circle_center = Vec2{2.0, 1.5 - w.robot.radius_m - 0.3};
  leg.circle_radius_m = 0.03;
  w.obstacles.push_back(leg);
  Simulation sim(w, SimulationDef{});
  SensorFrame frame;
  while (!frame.has_scan()) frame = sim.Step({0.0, 0.0});
  const BeamTruth& side = sim.truth().beams.at(0);
  ASSERT_TRUE(side.hit);
  EXPECT_NEAR(side.true_range_m, 0.3 - 0.03, 1e-4);  // nearest fan ray: the central one
  EXPECT_TRUE(side.clutter);
  EXPECT_EQ(side.obstacle, 0);
  EXPECT_EQ(side.true_wall, -1);
}

}  // namespace
}  // namespace irslam::engine
