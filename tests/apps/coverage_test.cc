// Floor coverage (apps/coverage.h) against hand-computed areas, and the robot-vacuum
// controller against the worlds that trapped the wall follower (issue 11): it leaves them
// and covers the room. A short seeded version of the coverage sweep (`irslam coverage`,
// scripts/coverage_sweep.sh) runs every shipped world once.
#include "apps/coverage.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "apps/run_loop.h"
#include "apps/run_metrics.h"
#include "core/angle.h"
#include "coverage_runs.h"
#include "trap_worlds.h"
#include "worlds/true_map.h"
#include "worlds/world_loader.h"

namespace irslam::app {
namespace {

worlds::World Rectangle() {
  return worlds::LoadWorld(std::string(IRSLAM_SOURCE_DIR) + "/worlds/rectangle.json");
}

StepRecord At(double t, Vec2 p, double theta = 0.0, bool bumper = false) {
  StepRecord s;
  s.time_s = t;
  s.truth = {p.x, p.y, theta};
  s.bumper = bumper;
  return s;
}

TEST(CoverageTest, CleaningTimeGrowsWithTheFlat) {
  EXPECT_EQ(CleaningTime_s(12.0), 1200.0);   // at least 20 minutes
  EXPECT_EQ(CleaningTime_s(25.0), 1200.0);
  EXPECT_EQ(CleaningTime_s(150.0), 7200.0);  // a 150 m² flat: 2 hours
}

TEST(CoverageTest, ReachableFloorOfTheRectangleIsItsOpeningOnTheGrid) {
  // 4 m × 3 m of free space; the round body misses a square r × r less a quarter disc in
  // each corner. The grid counts cells by their centre: within a few cells of the area.
  const worlds::World world = Rectangle();
  const CoverageTracker tracker(world);
  const double r = world.robot.radius_m;
  EXPECT_NEAR(tracker.reachable_m2(), 12.0 - (4.0 - kPi) * r * r, 10 * 0.02 * 0.02);
  EXPECT_EQ(tracker.swept_m2(), 0.0);
}

TEST(CoverageTest, AStraightPassSweepsTheBodysCapsule) {
  const worlds::World world = Rectangle();
  CoverageTracker tracker(world);
  const double r = world.robot.radius_m;
  double swept = 0.0;
  // 2 m along y = 1.505 (off the cell centres' rows, so no row sits exactly at distance r).
  for (int k = 0; k <= 200; ++k) swept += tracker.Visit({1.0 + 0.01 * k, 1.505});
  EXPECT_NEAR(swept, 2.0 * r * 2.0 + kPi * r * r, 0.01);
  EXPECT_NEAR(tracker.swept_m2(), swept, 1e-12);
  // Back over the same line: nothing new.
  for (int k = 200; k >= 0; --k) EXPECT_EQ(tracker.Visit({1.0 + 0.01 * k, 1.505}), 0.0);
}

// Lawn-mower rows across the rectangle at 0.2 m/s (y = 0.17, 0.47, …, 2.57 and 2.83), the
// bumper pressed for 0.5 s every `bump_every_s` (0: never).
std::vector<StepRecord> LawnMower(double bump_every_s) {
  std::vector<double> rows;
  for (int k = 0; k <= 8; ++k) rows.push_back(0.17 + 0.3 * k);
  rows.push_back(2.83);
  std::vector<StepRecord> steps;
  double t = 0.0;
  bool forward = true;
  for (double y : rows) {
    for (int k = 0; k <= 366; ++k) {
      const double x = forward ? 0.17 + 0.01 * k : 3.83 - 0.01 * k;
      steps.push_back(At(t, {x, y}, 0.0, bump_every_s > 0.0 && std::fmod(t, bump_every_s) < 0.5));
      t += 0.05;
    }
    forward = !forward;
  }
  return steps;
}

TEST(CoverageTest, TimesToHalfAndNinetyPercentAreWhenTheFractionFirstGetsThere) {
  const worlds::World world = Rectangle();
  const CoverageMetrics m = EvaluateCoverage(world, LawnMower(0.0));
  ASSERT_TRUE(m.time_to_50_s && m.time_to_90_s);
  EXPECT_GT(m.floor_coverage_fraction, 0.97);
  // Rows of 18.35 s, each adding a 0.3 m strip of the 3 m: half the floor during the 5th
  // row (y up to 1.5 m), 90 % during the 9th (y up to 2.7 m).
  EXPECT_NEAR(*m.time_to_50_s, 4.87 * 18.35, 3.0);
  EXPECT_NEAR(*m.time_to_90_s, 8.87 * 18.35, 3.0);
  EXPECT_EQ(m.trap_windows, 0);
  EXPECT_EQ(m.bumps_per_minute, 0.0);
}

TEST(CoverageTest, BumpingInOnePlaceIsATrapWindowAndBumpingOnNewFloorIsNot) {
  const worlds::World world = Rectangle();
  std::vector<StepRecord> stuck;
  for (int k = 0; k <= 12000; ++k) {  // 120 s at 100 Hz in one place, bumper pressed for
    const double t = 0.01 * k;        // 0.5 s every 10 s: onsets at t = 0, 10, …, 120 s
    stuck.push_back(At(t, {1.0, 1.0}, 0.0, std::fmod(t, 10.0) < 0.5));
  }
  const CoverageMetrics a = EvaluateCoverage(world, stuck);
  EXPECT_EQ(a.trap_windows, 61);  // every window [s, s + 60 s], s = 0 … 60 s
  EXPECT_NEAR(a.trapped_s, 120.0, 1e-9);
  EXPECT_NEAR(a.bumps_per_minute, 13 / 2.0, 1e-9);
  ASSERT_TRUE(a.first_trap_s);
  EXPECT_EQ(*a.first_trap_s, 0.0);
  // The same bumping while the rows sweep 3.6 m² of new floor a minute.
  const CoverageMetrics b = EvaluateCoverage(world, LawnMower(10.0));
  EXPECT_EQ(b.trap_windows, 0);
  EXPECT_EQ(b.low_gain_windows, 0);
  EXPECT_GT(b.bumps_per_minute, 5.0);
}

TEST(CoverageTest, PressingOnWedgedInOnePlaceIsATrapWindowAndPressingAlongNewFloorIsNot) {
  const worlds::World world = Rectangle();
  // 120 s at 100 Hz in one place, the bumper pressed after t = 30 s: one bump onset, and
  // 90 s pressed. A window is busy once 15 s of it are pressed: each of the 61 windows
  // [s, s + 60 s], s = 0 … 60, has 30 s or more; new floor: only the first stamp's.
  std::vector<StepRecord> wedged;
  for (int k = 0; k <= 12000; ++k) wedged.push_back(At(0.01 * k, {1.0, 1.0}, 0.0, 0.01 * k > 30.0 + 1e-9));
  const CoverageMetrics a = EvaluateCoverage(world, wedged);
  EXPECT_NEAR(a.bumper_pressed_s, 90.0, 1e-6);
  EXPECT_EQ(a.trap_windows, 61);
  ASSERT_TRUE(a.first_trap_s);
  EXPECT_EQ(*a.first_trap_s, 0.0);
  // Pressed after t = 46 s instead: 14 s in the first window [0, 60] (not busy), 15 s in
  // [1, 61] (busy): windows s = 1 … 60.
  for (StepRecord& s : wedged) s.bumper = s.time_s > 46.0 + 1e-9;
  const CoverageMetrics b = EvaluateCoverage(world, wedged);
  EXPECT_EQ(b.trap_windows, 60);
  ASSERT_TRUE(b.first_trap_s);
  EXPECT_EQ(*b.first_trap_s, 1.0);
  // The lawn-mower rows with the bumper held all the way (brushing a wall, say): 3.6 m² of
  // new floor a minute, no trap.
  std::vector<StepRecord> rows = LawnMower(0.0);
  for (StepRecord& s : rows) s.bumper = true;
  const CoverageMetrics c = EvaluateCoverage(world, rows);
  EXPECT_EQ(c.trap_windows, 0);
  EXPECT_GT(c.bumper_pressed_s, 0.99 * rows.back().time_s);
}

TEST(CoverageTest, FifteenSecondsOfTurningInPlaceMakeAWindowBusyToTheStep) {
  const worlds::World world = Rectangle();
  // 120 s at 100 Hz in one place, turning at 1 rad/s after t = 45 s: the first window
  // [0, 60] holds exactly 15 s of turning (1500 steps), the rule's threshold, so every
  // window s = 0 … 60 is busy (the rule's times are summed in whole microseconds, so a
  // window that holds the threshold exactly meets it).
  auto turning_after = [](double t0) {
    std::vector<StepRecord> steps;
    for (int k = 0; k <= 12000; ++k) {
      const double t = 0.01 * k;
      steps.push_back(At(t, {1.0, 1.0}, std::max(0.0, t - t0), false));
    }
    return steps;
  };
  const CoverageMetrics a = EvaluateCoverage(world, turning_after(45.0));
  EXPECT_NEAR(a.in_place_turning_s, 75.0, 1e-6);
  EXPECT_EQ(a.trap_windows, 61);
  ASSERT_TRUE(a.first_trap_s);
  EXPECT_EQ(*a.first_trap_s, 0.0);
  // Turning after t = 46 s: 14 s in [0, 60] (not busy), 15 s in [1, 61]: windows s = 1 … 60.
  const CoverageMetrics b = EvaluateCoverage(world, turning_after(46.0));
  EXPECT_EQ(b.trap_windows, 60);
  ASSERT_TRUE(b.first_trap_s);
  EXPECT_EQ(*b.first_trap_s, 1.0);
}

TEST(CoverageTest, BumpingAcrossAFinishedRoomIsATrapWindowAndGlidingAcrossItIsNot) {
  // The rows twice. The second pass finds no new floor: bumping every 10 s while it does
  // is what the issue calls a trap (wherever the robot is); driving the rows again without
  // a bump or a turn in place is only low-gain.
  const worlds::World world = Rectangle();
  auto twice = [](double second_bump_every_s) {
    std::vector<StepRecord> steps = LawnMower(0.0);
    const double t_end = steps.back().time_s;
    for (const StepRecord& s : LawnMower(second_bump_every_s)) {
      steps.push_back(s);
      steps.back().time_s += t_end + 0.05;
    }
    return steps;
  };
  const std::vector<StepRecord> bumping = twice(10.0);
  const double first_pass_s = LawnMower(0.0).back().time_s;
  const CoverageMetrics a = EvaluateCoverage(world, bumping);
  // Every window lying in the second pass (bump onsets every 10 s: 6 per window) and the
  // windows reaching back into the first pass's last seconds, which add little floor.
  const int second_pass_windows =
      static_cast<int>(std::floor(bumping.back().time_s) - 60.0 - std::ceil(first_pass_s)) + 1;
  EXPECT_GE(a.trap_windows, second_pass_windows);
  ASSERT_TRUE(a.first_trap_s);
  EXPECT_LE(*a.first_trap_s, first_pass_s);
  EXPECT_GE(*a.first_trap_s, first_pass_s - 60.0);
  const CoverageMetrics b = EvaluateCoverage(world, twice(0.0));
  EXPECT_GE(b.low_gain_windows, second_pass_windows);
  EXPECT_EQ(b.trap_windows, 0);
}

// --- The default controller in the trap worlds. -----------------------------------------
// The no-trap rule read literally (apps/coverage.h: no minute bumping or turning in
// place with < 0.25 m² of new floor, wherever the robot is) does not hold yet in these rooms
// either: coverage_targets_test.cc asserts it, labelled `target`.

using testing::CleanFor;
using testing::Outcome;

class TableLegsTest : public ::testing::TestWithParam<double> {};

// Legs 0.4–0.8 m from the top wall: the old follower circled them for most of a run.
TEST_P(TableLegsTest, VacuumLeavesTheLegsAndCoversTheRoom) {
  const worlds::World world = testing::TableLegsRoom(GetParam());
  for (std::uint64_t seed : {1, 2, 3}) {
    const Outcome o = CleanFor(world, seed);
    const CoverageMetrics& c = o.metrics.coverage;
    EXPECT_GE(c.floor_coverage_fraction, 0.8) << "seed " << seed;
    EXPECT_GE(o.metrics.boundary_seen_fraction, 0.95) << "seed " << seed;
  }
}

TEST_P(TableLegsTest, WallFollowerIsNoLongerCapturedByTheLegs) {
  // Ten minutes of right-hand wall following: every wall of the room is seen (the literal
  // no-trap rule is a target: coverage_targets_test.cc).
  const worlds::World world = testing::TableLegsRoom(GetParam());
  for (std::uint64_t seed : {1, 2, 3}) {
    const Outcome o = CleanFor(world, seed, "wall-follow", 600.0);
    EXPECT_EQ(o.metrics.boundary_seen_fraction, 1.0) << "seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(FromWall, TableLegsTest, ::testing::Values(0.4, 0.5, 0.6, 0.7, 0.8),
                         [](const auto& info) { return std::to_string(static_cast<int>(std::lround(100 * info.param))) + "cm"; });

// Seconds the robot's centre spent inside the washroom, and the floor of it swept.
struct WashroomVisit {
  double inside_s{0.0};
  double last_inside_s{-1.0};
  double swept_fraction{0.0};
};

WashroomVisit Washroom(const worlds::World& world, const RunResult& run) {
  WashroomVisit v;
  CoverageGrid grid;
  EvaluateCoverage(world, run.steps, {}, &grid);
  auto inside = [](Vec2 p) { return p.x > testing::kWashroomX0 && p.y > testing::kWashroomY0; };
  for (std::size_t k = 1; k < run.steps.size(); ++k) {
    if (!inside(run.steps[k].truth.translation())) continue;
    v.inside_s += run.steps[k].time_s - run.steps[k - 1].time_s;
    v.last_inside_s = run.steps[k].time_s;
  }
  int floor = 0, swept = 0;
  for (int j = 0; j < grid.ny; ++j) {
    for (int i = 0; i < grid.nx; ++i) {
      const std::uint8_t c = grid.cells[static_cast<std::size_t>(j) * grid.nx + i];
      if (c == CoverageGrid::kNotFloor || !inside(grid.Centre(i, j))) continue;
      ++floor;
      swept += c == CoverageGrid::kSwept;
    }
  }
  v.swept_fraction = floor > 0 ? static_cast<double>(swept) / floor : 0.0;
  return v;
}

TEST(WashroomTest, VacuumCleansTheWashroomAndComesOut) {
  // 1.2 m × 1.5 m behind a 0.8 m door: the old follower looped inside for most of a run.
  const worlds::World world = testing::WashroomRoom();
  for (std::uint64_t seed : {1, 2, 3}) {
    const Outcome o = CleanFor(world, seed);
    const CoverageMetrics& c = o.metrics.coverage;
    const WashroomVisit v = Washroom(world, o.run);
    EXPECT_GE(c.floor_coverage_fraction, 0.8) << "seed " << seed;
    EXPECT_GE(v.swept_fraction, 0.6) << "seed " << seed;
    // It does not stay: under a quarter of the run in a room of 10 % of the floor.
    EXPECT_LT(v.inside_s, 0.25 * o.metrics.duration_s) << "seed " << seed;
    EXPECT_GE(o.metrics.boundary_seen_fraction, 0.9) << "seed " << seed;
  }
}

TEST(PocketTest, VacuumCleansBesideTheCabinetsWithoutPivotingThere) {
  const worlds::World world = testing::PocketRoom();
  for (std::uint64_t seed : {1, 2, 3}) {
    const Outcome o = CleanFor(world, seed);
    const CoverageMetrics& c = o.metrics.coverage;
    EXPECT_GE(c.floor_coverage_fraction, 0.8) << "seed " << seed;
    EXPECT_GE(o.metrics.boundary_seen_fraction, 0.9) << "seed " << seed;
  }
}

// --- The sweep's coverage bound, seed 1, every shipped world. ----------------------------

class CoverageSweepTest : public ::testing::TestWithParam<std::string> {};

// The short seeded version of `irslam coverage` (scripts/coverage_sweep.sh, the README's
// table): seed 1, the cleaning time of each world, the default controller. The sweep's
// other two bounds (boundary seen ≥ 0.9, no trap window) do not hold in every apartment
// yet: tests/apps/coverage_targets_test.cc keeps them, labelled `target`.
TEST_P(CoverageSweepTest, SeedOneSweepsAtLeastSixtyPercentOfTheFloor) {
  const worlds::World world = worlds::LoadWorld(GetParam());
  const Outcome o = CleanFor(world, 1);
  RecordProperty("floor_coverage_fraction", std::to_string(o.metrics.coverage.floor_coverage_fraction));
  EXPECT_GE(o.metrics.coverage.floor_coverage_fraction, 0.6);
  EXPECT_GT(o.metrics.distance_m, 0.5 * 0.2 * o.metrics.duration_s);
}

INSTANTIATE_TEST_SUITE_P(Shipped, CoverageSweepTest, ::testing::ValuesIn(testing::ShippedWorlds()),
                         testing::WorldTestName);

}  // namespace
}  // namespace irslam::app
