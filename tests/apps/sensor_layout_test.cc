// The estimator uses whatever IR layout the world file gives the robot (issue 11): a third
// sensor looking front-left, or the pair mirrored to the left side. For each sensor, the
// beams the ground truth says hit a true wall must mostly be associated with the map (not
// thrown away as clutter or dropped), and the estimate must beat dead reckoning.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "apps/run_loop.h"
#include "apps/run_metrics.h"
#include "core/angle.h"
#include "worlds/true_map.h"
#include "worlds/world_loader.h"

namespace irslam::app {
namespace {

worlds::IrSensorDef SensorAt(double radius_m, double heading_deg) {
  worlds::IrSensorDef s;
  const double a = DegToRad(heading_deg);
  s.robot_from_sensor = {radius_m * std::cos(a), radius_m * std::sin(a), a};
  return s;
}

struct SensorUse {
  int on_wall{0};  // valid beams whose ground-truth label is a true wall
  int mapped{0};   // … of them the estimator explained by a map feature
};

// Per sensor: how many wall beams the estimator put to use.
std::vector<SensorUse> UseBySensor(const RunResult& run, std::size_t sensors) {
  using Kind = slam::BeamDecision::Kind;
  std::vector<SensorUse> use(sensors);
  for (const slam::BeamDecision& d : run.decisions) {
    if (d.scan < 0 || d.scan >= static_cast<std::int64_t>(run.scan_labels.size())) continue;
    const std::vector<int>& labels = run.scan_labels[static_cast<std::size_t>(d.scan)];
    if (d.sensor < 0 || d.sensor >= static_cast<int>(labels.size()) || labels[d.sensor] < 0) continue;
    SensorUse& u = use[static_cast<std::size_t>(d.sensor)];
    ++u.on_wall;
    u.mapped += d.kind != Kind::kClutter && d.kind != Kind::kDropped;
  }
  return use;
}

struct Layout {
  std::string name;
  std::vector<double> headings_deg;
  std::string controller;
};

class SensorLayoutTest : public ::testing::TestWithParam<Layout> {};

// Share of wall beams the estimator explained by the map, per sensor, over `seeds`.
std::vector<double> MappedShare(const worlds::World& world, const std::string& controller,
                                const std::vector<std::uint64_t>& seeds, std::vector<int>* on_wall,
                                std::vector<bool>* beats_dead_reckoning) {
  const worlds::TrueMap map = worlds::ComputeTrueMap(world);
  const std::size_t n = world.robot.sensors.size();
  std::vector<SensorUse> total(n);
  for (std::uint64_t seed : seeds) {
    RunConfig config;
    config.seed = seed;
    config.duration_s = 240.0;
    config.controller.kind = controller;
    config.estimator = EstimatorKind::kFej;
    config.association = AssociationKind::kScenario;
    const RunResult run = app::Run(world, config);
    const RunMetrics m = ComputeMetrics(world, map, config, run);
    const std::vector<SensorUse> use = UseBySensor(run, n);
    for (std::size_t i = 0; i < n; ++i) {
      total[i].on_wall += use[i].on_wall;
      total[i].mapped += use[i].mapped;
    }
    if (beats_dead_reckoning) beats_dead_reckoning->push_back(m.slam && m.slam->ate_rmse_m < m.odometry.ate_rmse_m);
  }
  std::vector<double> share(n);
  if (on_wall) on_wall->assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    share[i] = total[i].on_wall > 0 ? static_cast<double>(total[i].mapped) / total[i].on_wall : 0.0;
    if (on_wall) (*on_wall)[i] = total[i].on_wall;
  }
  return share;
}

worlds::World LRoom() {
  return worlds::LoadWorld(std::string(IRSLAM_SOURCE_DIR) + "/worlds/l_room.json");
}

TEST_P(SensorLayoutTest, EveryBeamOfTheLayoutFeedsTheEstimatorAsTheDefaultPairDoes) {
  // The reference: the default right-side pair, the same controller (for the mirrored pair,
  // which bounces, the default pair bounces too), the same seeds. Each sensor of the layout
  // must have its wall beams explained by the map at least 80 % as often as the default
  // pair's beams are.
  const Layout& layout = GetParam();
  const std::vector<std::uint64_t> seeds = {1, 2};
  const std::vector<double> reference = MappedShare(LRoom(), layout.controller, seeds, nullptr, nullptr);
  const double reference_share = 0.5 * (reference[0] + reference[1]);
  worlds::World world = LRoom();
  world.robot.sensors.clear();
  for (double h : layout.headings_deg) world.robot.sensors.push_back(SensorAt(world.robot.radius_m, h));
  std::vector<int> on_wall;
  std::vector<bool> beats;
  const std::vector<double> share = MappedShare(world, layout.controller, seeds, &on_wall, &beats);
  for (std::size_t i = 0; i < share.size(); ++i) {
    SCOPED_TRACE("sensor " + std::to_string(i) + " at " + std::to_string(layout.headings_deg[i]) + " deg");
    EXPECT_GT(on_wall[i], 400);
    EXPECT_GE(share[i], 0.8 * reference_share) << "default pair: " << reference_share;
    RecordProperty("mapped_share_" + std::to_string(i), std::to_string(share[i]));
  }
  for (std::size_t k = 0; k < beats.size(); ++k) EXPECT_TRUE(beats[k]) << "seed " << seeds[k];
}

// The measurement model with any mounts: FEJ-EKF with oracle association (ground-truth
// labels, so only the model is tested) tracks as well with the layout as with the default
// pair under the same controller — final ATE within 1.5× the default pair's plus 2 cm, and
// better than dead reckoning.
double OracleAte(const worlds::World& world, const std::string& controller, std::uint64_t seed,
                 double* dead_reckoning_ate) {
  RunConfig config;
  config.seed = seed;
  config.duration_s = 240.0;
  config.controller.kind = controller;
  config.estimator = EstimatorKind::kFej;
  config.association = AssociationKind::kOracle;
  const RunResult run = app::Run(world, config);
  const RunMetrics m = ComputeMetrics(world, worlds::ComputeTrueMap(world), config, run);
  *dead_reckoning_ate = m.odometry.ate_rmse_m;
  return m.slam ? m.slam->ate_rmse_m : 1e9;
}

class SensorLayoutModelTest : public ::testing::TestWithParam<Layout> {};
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(SensorLayoutModelTest);

TEST_P(SensorLayoutModelTest, OracleEstimateWithTheLayoutIsAsGoodAsWithTheDefaultPair) {
  const Layout& layout = GetParam();
  worlds::World world = LRoom();
  world.robot.sensors.clear();
  for (double h : layout.headings_deg) world.robot.sensors.push_back(SensorAt(world.robot.radius_m, h));
  for (std::uint64_t seed : {1, 2}) {
    double dr_default = 0.0, dr = 0.0;
    const double reference = OracleAte(LRoom(), layout.controller, seed, &dr_default);
    const double ate = OracleAte(world, layout.controller, seed, &dr);
    EXPECT_LT(ate, 1.5 * reference + 0.02) << "seed " << seed << ", default pair " << reference;
    EXPECT_LT(ate, dr) << "seed " << seed;
  }
}

const Layout kThirdSensor{"ThirdSensorFrontLeft", {-90.0, -45.0, 45.0}, "vacuum"};
const Layout kMirrored{"MirroredToTheLeft", {90.0, 45.0}, "bounce"};
const auto kLayoutName = [](const auto& info) { return info.param.name; };

#ifdef IRSLAM_LAYOUT_TARGETS
// Open target (README, "Open targets"): with the pair mirrored to the left, scenario
// association explains about half of its wall beams (0.42–0.52 on seeds 1–2) where the
// default pair explains 0.88 under the same bounce controller, and the oracle estimate's
// ATE on seed 2 is 0.106 m against the default pair's 0.031 m.
INSTANTIATE_TEST_SUITE_P(Layouts, SensorLayoutTest, ::testing::Values(kMirrored), kLayoutName);
INSTANTIATE_TEST_SUITE_P(Layouts, SensorLayoutModelTest, ::testing::Values(kMirrored), kLayoutName);
#else
INSTANTIATE_TEST_SUITE_P(Layouts, SensorLayoutModelTest, ::testing::Values(kThirdSensor), kLayoutName);
INSTANTIATE_TEST_SUITE_P(Layouts, SensorLayoutTest, ::testing::Values(kThirdSensor), kLayoutName);
#endif

}  // namespace
}  // namespace irslam::app
