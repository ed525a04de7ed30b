// The coverage sweep's bounds that do not hold in every shipped world yet (issue 11; README,
// "Coverage"): seed 1, each world's cleaning time, the default controller — at least 90 %
// of the boundary seen, and no trap window (apps/coverage.h). Labelled `target`: `make test`
// leaves them out, `ctest -L target` runs them.
#include <gtest/gtest.h>

#include "coverage_runs.h"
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

INSTANTIATE_TEST_SUITE_P(Shipped, CoverageTargetTest, ::testing::ValuesIn(testing::ShippedWorlds()),
                         testing::WorldTestName);

}  // namespace
}  // namespace irslam::app
