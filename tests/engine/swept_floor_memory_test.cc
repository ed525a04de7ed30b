// Specifies engine/swept_floor_memory.h: swept areas against hand computations.
#include "engine/swept_floor_memory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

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

// NewAreaSince keeps its latest answer per window length; asked every step, as the vacuum
// asks, it must still equal the sum of the gains Sweep returned within the window, added
// newest first (bit for bit), through gains arriving, gains leaving the window, empty windows
// and several window lengths asked in turn.
TEST(SweptFloorMemoryTest, NewAreaSinceAskedEveryStepIsTheSumOfTheWindowsGains) {
  SweptFloorMemory memory(0.17, 0.10);
  std::vector<std::pair<double, double>> gains;  // (time, area) of every Sweep that found some
  const auto expected = [&gains](double t, double window_s) {
    double area = 0.0;
    for (auto it = gains.rbegin(); it != gains.rend() && t - it->first <= window_s; ++it) area += it->second;
    return area;
  };
  int checked = 0, nonzero = 0;
  for (int k = 0; k <= 6000; ++k) {
    const double t = 0.01 * k;
    // Out along x for 20 s, a 10 s stop, back over the same strip, then new floor along y.
    Vec2 p{0.0, 0.0};
    if (t < 20.0) p = {0.1 * t, 0.0};
    else if (t < 30.0) p = {2.0, 0.0};
    else if (t < 50.0) p = {2.0 - 0.1 * (t - 30.0), 0.0};
    else p = {0.0, 0.1 * (t - 50.0)};
    if (k % 2 == 0) {  // a sweep every 2 steps
      const double a = memory.Sweep(t, p);
      if (a > 0.0) gains.emplace_back(t, a);
    }
    for (double window_s : {2.0, 20.0, 40.0}) {
      const double got = memory.NewAreaSince(t, window_s);
      ASSERT_EQ(got, expected(t, window_s)) << "t = " << t << " s, window " << window_s << " s";
      ++checked;
      nonzero += got > 0.0 ? 1 : 0;
    }
  }
  EXPECT_EQ(checked, 3 * 6001);
  EXPECT_GT(nonzero, 0);
  EXPECT_LT(nonzero, checked);  // empty windows were asked too (the stop, the way back)
}

TEST(SweptFloorMemoryTest, UnsweptFractionLooksAlongARay) {
  SweptFloorMemory memory(0.17, 0.10);
  for (int k = 0; k <= 200; ++k) memory.Sweep(0.0, {0.01 * k, 0.0});  // swept x ∈ [0, 2]
  EXPECT_EQ(memory.UnsweptFractionAlong({0.0, 0.0}, 0.0, 0.0, 1.5), 0.0);   // along the strip
  EXPECT_EQ(memory.UnsweptFractionAlong({1.0, 0.0}, 0.5 * kPi, 0.3, 1.5), 1.0);  // across it
  const double half = memory.UnsweptFractionAlong({1.5, 0.0}, 0.0, 0.0, 1.0);  // [1.5, 2.5]
  EXPECT_NEAR(half, 0.5, 0.1);
}

// A 2 m × 1 m room swept row by row (rows 0.1 m apart, centre at y ∈ [0.2, 0.8]), walls
// sensed all round; `open_east` leaves the east wall out over y ∈ [0.2, 0.8] (a doorway onto
// floor never swept).
SweptFloorMemory SweptRoom(bool open_east) {
  SweptFloorMemory memory(0.17, 0.10);
  double t = 0.0;
  for (int row = 0; row <= 6; ++row) {
    const double y = 0.2 + 0.1 * row;
    for (int k = 0; k <= 160; ++k) memory.Sweep(t += 0.05, {0.2 + 0.01 * k, y});
  }
  for (int k = 0; k <= 40; ++k) {
    const double x = -0.1 + 0.055 * k;
    memory.MarkObstacle({x, -0.05});
    memory.MarkObstacle({x, 1.05});
  }
  for (int k = 0; k <= 22; ++k) {
    const double y = -0.05 + 0.05 * k;
    memory.MarkObstacle({-0.05, y});
    if (!open_east || y < 0.1 || y > 0.9) memory.MarkObstacle({2.15, y});
  }
  return memory;
}

TEST(SweptFloorMemoryTest, PathToFrontierLeadsOverDrivenFloorToTheUnsweptDoorway) {
  const SweptFloorMemory memory = SweptRoom(/*open_east=*/true);
  const auto path = memory.PathToFrontier({0.2, 0.5}, nullptr, 50.0);
  ASSERT_TRUE(path.has_value());
  // The only unswept floor the walls leave open lies east of x = 2.15: the goal is a driven
  // cell at the east end, facing east (within the 22.5° of the search's directions).
  EXPECT_GT(path->goal.x, 1.6);
  EXPECT_LT(path->goal.x, 1.9 + 1e-9);
  EXPECT_LT(std::abs(WrapAngle(path->heading_rad)), DegToRad(50.0));
  EXPECT_TRUE(memory.Visited(path->goal));
  // Over driven cells, each step one cell (≤ 0.1·√2), about as long as the straight line.
  ASSERT_FALSE(path->waypoints.empty());
  EXPECT_TRUE(memory.Visited(path->waypoints.front()));
  for (std::size_t k = 1; k < path->waypoints.size(); ++k) {
    EXPECT_TRUE(memory.Visited(path->waypoints[k]));
    EXPECT_LE(Distance(path->waypoints[k], path->waypoints[k - 1]), 0.1 * std::sqrt(2.0) + 1e-9);
  }
  EXPECT_GT(path->length_m, 1.3);
  EXPECT_LT(path->length_m, 2.5);
}

TEST(SweptFloorMemoryTest, NoFrontierInAClosedSweptRoomOrWhenTheDoorwayIsExcluded) {
  EXPECT_FALSE(SweptRoom(/*open_east=*/false).PathToFrontier({0.2, 0.5}, nullptr, 50.0).has_value());
  const SweptFloorMemory open = SweptRoom(/*open_east=*/true);
  EXPECT_FALSE(open.PathToFrontier({0.2, 0.5}, [](Vec2 goal) { return goal.x > 1.5; }, 50.0).has_value());
  // A search bounded below the way's length finds nothing either.
  EXPECT_FALSE(open.PathToFrontier({0.2, 0.5}, nullptr, 1.0).has_value());
}

}  // namespace
}  // namespace irslam::engine
