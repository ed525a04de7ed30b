// The coverage sweep's bounds that do not hold in every shipped world yet (issue 11; README,
// "Coverage"): seed 1, each world's cleaning time, the default controller — at least 90 %
// of the boundary seen, and no trap window (apps/coverage.h). Labelled `target`: `make test`
// leaves them out, `ctest -L target` runs them.
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "coverage_runs.h"
#include "trap_worlds.h"
#include "worlds/world_loader.h"

namespace irslam::app {
namespace {

class CoverageTargetTest : public ::testing::TestWithParam<std::string> {};

TEST_P(CoverageTargetTest, SeedOneSeesNinetyPercentOfTheBoundaryAndIsNeverTrapped) {
  const worlds::World world = worlds::LoadWorld(GetParam());
  const testing::Outcome o = testing::CleanFor(world, 1);
  const CoverageMetrics& c = o.metrics.coverage;
  EXPECT_GE(o.metrics.boundary_seen_fraction, 0.9);
  EXPECT_EQ(c.trap_windows, 0) << "first at " << c.first_trap_s.value_or(-1) << " s";
}

// The constructed worlds that trapped the old follower (trap_worlds.h), seeds 1–3, each for
// its cleaning time: not one minute bumping or turning in place without new floor.
TEST(TrapWorldTargetTest, VacuumNeverSpendsAMinuteBumpingOrPivotingWithoutNewFloor) {
  std::vector<std::pair<std::string, worlds::World>> rooms;
  for (double d : {0.4, 0.5, 0.6, 0.7, 0.8}) rooms.emplace_back("legs " + std::to_string(d), testing::TableLegsRoom(d));
  rooms.emplace_back("washroom", testing::WashroomRoom());
  rooms.emplace_back("pocket", testing::PocketRoom());
  for (const auto& [name, world] : rooms) {
    for (std::uint64_t seed : {1, 2, 3}) {
      const CoverageMetrics c = testing::CleanFor(world, seed).metrics.coverage;
      EXPECT_EQ(c.trap_windows, 0) << name << " seed " << seed << ", first at " << c.first_trap_s.value_or(-1);
    }
  }
}

TEST(TrapWorldTargetTest, WallFollowerNeverSpendsAMinuteBumpingOrPivotingAmongTheLegs) {
  for (double d : {0.4, 0.5, 0.6, 0.7, 0.8}) {
    for (std::uint64_t seed : {1, 2, 3}) {
      const CoverageMetrics c =
          testing::CleanFor(testing::TableLegsRoom(d), seed, "wall-follow", 600.0).metrics.coverage;
      EXPECT_EQ(c.trap_windows, 0) << "legs " << d << " seed " << seed;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Shipped, CoverageTargetTest, ::testing::ValuesIn(testing::ShippedWorlds()),
                         testing::WorldTestName);

}  // namespace
}  // namespace irslam::app
