// Same world, inputs and seed ⇒ byte-identical frames and truth; a different seed differs
// (SPEC §3). One canonical 60 s run is pinned by a hash of its printed frames and truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <string>

#include "core/random.h"
#include "engine/make_controller.h"
#include "engine/simulation.h"
#include "test_worlds.h"

namespace irslam::engine {
namespace {

// The canonical printout of a frame and its truth: every field, round-trip precision.
void Print(std::string& out, const SensorFrame& f, const TruthFrame& t) {
  char line[512];
  std::snprintf(line, sizeof line, "%.17g %d %d %d | %.17g %.17g %.17g %.17g %.17g %.17g %d", f.time_s,
                f.ticks_left, f.ticks_right, f.bumper ? 1 : 0, t.pose.x, t.pose.y, t.pose.theta_rad,
                t.wheel_angle_left_rad, t.wheel_angle_right_rad, t.omega_rad_s, t.in_contact ? 1 : 0);
  out += line;
  for (std::size_t i = 0; i < f.ranges.size(); ++i) {
    const BeamTruth& b = t.beams[i];
    std::snprintf(line, sizeof line, " [%d %.17g %d %.17g %d %d]", static_cast<int>(f.ranges[i].status),
                  f.ranges[i].range_m, b.hit ? 1 : 0, b.true_range_m, b.true_wall, b.obstacle);
    out += line;
  }
  out += '\n';
}

// A 4 m × 3 m room with a wet patch, a box and a table leg: every part of the engine runs.
worlds::World CanonicalWorld() {
  worlds::World w = testing::BoxRoom(4.0, 3.0, 0.8);
  w.start = {1.0, 0.5, 0.0};
  w.floor.patches.push_back({"wet", {{2.0, 0.0}, {2.6, 0.0}, {2.6, 3.0}, {2.0, 3.0}}, 0.1});
  worlds::ObstacleDef box;
  box.polygon = {{2.8, 1.2}, {3.3, 1.2}, {3.3, 1.6}, {2.8, 1.6}};
  w.obstacles.push_back(box);
  worlds::ObstacleDef leg;
  leg.circle_center = Vec2{1.2, 2.0};
  leg.circle_radius_m = 0.03;
  w.obstacles.push_back(leg);
  return w;
}

std::string PrintedRun(std::uint64_t seed, double seconds, const std::string& kind = "wall-follow") {
  Simulation sim(CanonicalWorld(), testing::WithSeed(seed));
  ControllerDef def;
  def.kind = kind;
  auto controller = MakeController(def, sim.world().robot, seed);
  std::string out;
  SensorFrame frame;
  const int frames = static_cast<int>(seconds * sim.world().robot.encoder_rate_hz);
  for (int i = 0; i < frames; ++i) {
    frame = sim.Step(controller->Command(frame));
    Print(out, frame, sim.truth());
  }
  return out;
}

TEST(DeterminismTest, SameSeedGivesByteIdenticalFrames) {
  EXPECT_EQ(PrintedRun(5, 30.0), PrintedRun(5, 30.0));
  EXPECT_EQ(PrintedRun(5, 30.0, "bounce"), PrintedRun(5, 30.0, "bounce"));
  EXPECT_EQ(PrintedRun(5, 60.0, "vacuum"), PrintedRun(5, 60.0, "vacuum"));
}

TEST(DeterminismTest, DifferentSeedGivesADifferentRun) {
  EXPECT_NE(PrintedRun(5, 10.0), PrintedRun(6, 10.0));
}

TEST(DeterminismTest, CanonicalSixtySecondRunIsPinned) {
  const std::string printout = PrintedRun(1, 60.0);
  // FNV-1a of the printout. Changes only when the physics, sensor or controller model
  // changes on purpose (then re-pin and say why in the commit).
  const std::uint64_t hash = HashName(printout);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016" PRIx64, hash);
  EXPECT_EQ(std::string(hex), "3519e4303bd2352c") << "lines: " << std::count(printout.begin(), printout.end(), '\n');
}

}  // namespace
}  // namespace irslam::engine
