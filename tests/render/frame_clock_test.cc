// Tests render/frame_clock.h: which simulated times get a video frame.
#include "render/frame_clock.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace irslam::render {
namespace {

TEST(FrameClockTest, FrameKIsAtKTimesSpeedupOverFps) {
  const FrameClock clock(30.0, 10.0);
  EXPECT_DOUBLE_EQ(clock.FrameTime(0), 0.0);
  EXPECT_DOUBLE_EQ(clock.FrameTime(3), 1.0);      // 3 · 10 / 30
  EXPECT_DOUBLE_EQ(clock.FrameTime(90), 30.0);
  EXPECT_DOUBLE_EQ(clock.frame_interval_s(), 1.0 / 3.0);
}

TEST(FrameClockTest, CountsFramesUpToAndIncludingTheDuration) {
  // D = 4 s, 10 fps, speed-up 2: frames at 0, 0.2, …, 4.0 s ⇒ 21.
  EXPECT_EQ(FrameClock(10.0, 2.0).FrameCount(4.0), 21);
  // D = 600 s, 30 fps, speed-up 10: 1800 intervals ⇒ 1801 frames.
  EXPECT_EQ(FrameClock(30.0, 10.0).FrameCount(600.0), 1801);
  // Slow motion: speed-up 0.5 at 20 fps over 1 s ⇒ every 25 ms ⇒ 41 frames.
  EXPECT_EQ(FrameClock(20.0, 0.5).FrameCount(1.0), 41);
  EXPECT_EQ(FrameClock(20.0, 0.5).FrameCount(0.0), 1);
}

// Drives the clock the way the run loop does: step physics, draw every due frame.
std::vector<double> FrameStepTimes(double fps, double speedup, double dt_s, int steps) {
  FrameClock clock(fps, speedup);
  std::vector<double> drawn_at;
  for (int n = 0; n <= steps; ++n) {
    const double t = n * dt_s;
    while (clock.Due(t)) {
      drawn_at.push_back(t);
      clock.Advance();
    }
  }
  return drawn_at;
}

TEST(FrameClockTest, LoopDrawsEveryFrameOnceAtTheFirstStepReachingIt) {
  // 200 Hz physics, 25 fps, speed-up 4: a frame every 0.16 s = every 32 steps exactly.
  const std::vector<double> t = FrameStepTimes(25.0, 4.0, 0.005, 2000);  // 10 s
  ASSERT_EQ(static_cast<std::int64_t>(t.size()), FrameClock(25.0, 4.0).FrameCount(10.0));
  ASSERT_EQ(t.size(), 63u);  // ⌊10 / 0.16⌋ + 1
  for (std::size_t k = 0; k < t.size(); ++k) EXPECT_NEAR(t[k], 0.16 * k, 1e-9) << k;
}

TEST(FrameClockTest, FramesFasterThanPhysicsRepeatAStep) {
  // 100 fps at speed-up 0.1 wants a frame every 1 ms of sim time; physics steps 5 ms, so
  // each step is shown in 5 consecutive frames.
  const std::vector<double> t = FrameStepTimes(100.0, 0.1, 0.005, 4);  // 0 … 20 ms
  ASSERT_EQ(t.size(), 21u);
  EXPECT_DOUBLE_EQ(t[0], 0.0);
  EXPECT_NEAR(t[1], 0.005, 1e-12);
  EXPECT_NEAR(t[5], 0.005, 1e-12);
  EXPECT_NEAR(t[6], 0.010, 1e-12);
}

TEST(FrameClockTest, RejectsNonPositiveOrNonFiniteRates) {
  EXPECT_THROW(FrameClock(0.0, 1.0), RenderError);
  EXPECT_THROW(FrameClock(-30.0, 1.0), RenderError);
  EXPECT_THROW(FrameClock(30.0, 0.0), RenderError);
  EXPECT_THROW(FrameClock(30.0, std::numeric_limits<double>::infinity()), RenderError);
  EXPECT_THROW(FrameClock(std::numeric_limits<double>::quiet_NaN(), 1.0), RenderError);
  try {
    FrameClock(30.0, -2.0);
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("--speedup"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace irslam::render
