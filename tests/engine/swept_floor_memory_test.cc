// Specifies engine/swept_floor_memory.h: swept areas against hand computations.
#include "engine/swept_floor_memory.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/angle.h"

namespace irslam::engine {
namespace {

TEST(SweptFloorMemoryTest, AStraightRunSweepsAStripOfTheFootprintsWidth) {
  // Body 0.17 m, cells 0.10 m: the footprint radius is 0.12 m, so a long run sweeps the cell
  // rows whose centres lie within 0.12 m of its line: two rows either side (centres at ±0.05
  // and ±0.15 would be 0.15 > 0.12: only ±0.05) — a 0.2 m strip for a line along y = 0.
  SweptFloorMemory memory(0.17, 0.10);
  double area = 0.0;
  for (int k = 0; k <= 500; ++k) area += memory.Sweep(0.01 * k, {0.01 * k, 0.0});
  EXPECT_NEAR(area, 0.2 * 5.0, 0.2 * 0.3);  // ± the footprint's ends
  EXPECT_DOUBLE_EQ(memory.total_m2(), area);
  EXPECT_TRUE(memory.Swept({2.0, 0.04}));
  EXPECT_FALSE(memory.Swept({2.0, 0.16}));
  // Driving the same line again sweeps nothing new.
  double again = 0.0;
  for (int k = 0; k <= 500; ++k) again += memory.Sweep(10.0 + 0.01 * k, {0.01 * k, 0.0});
  EXPECT_EQ(again, 0.0);
  EXPECT_EQ(memory.NewAreaSince(15.0, 5.0), 0.0);
  EXPECT_NEAR(memory.NewAreaSince(15.0, 15.0), area, 1e-12);
}

TEST(SweptFloorMemoryTest, UnsweptFractionLooksAlongARay) {
  SweptFloorMemory memory(0.17, 0.10);
  for (int k = 0; k <= 200; ++k) memory.Sweep(0.0, {0.01 * k, 0.0});  // swept x ∈ [0, 2]
  EXPECT_EQ(memory.UnsweptFractionAlong({0.0, 0.0}, 0.0, 0.0, 1.5), 0.0);   // along the strip
  EXPECT_EQ(memory.UnsweptFractionAlong({1.0, 0.0}, 0.5 * kPi, 0.3, 1.5), 1.0);  // across it
  const double half = memory.UnsweptFractionAlong({1.5, 0.0}, 0.0, 0.0, 1.0);  // [1.5, 2.5]
  EXPECT_NEAR(half, 0.5, 0.1);
}

}  // namespace
}  // namespace irslam::engine
