// Decides which simulation times get a video frame, decoupling the video clock from the
// physics step.
//
// A video at `fps` frames per second and speed-up `speedup` (simulated seconds per video
// second) shows frame k at simulated time t_k = k · speedup / fps, k = 0, 1, 2, …. The loop
// asks Due(t) after each physics step and draws a frame (then Advance()) while it is true,
// so frame k shows the first physics state at or after t_k. A run of duration D gets the
// frames with t_k ≤ D: FrameCount(D) = ⌊D · fps / speedup⌋ + 1 (the final state included).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "render/render_error.h"

namespace irslam::render {

class FrameClock {
 public:
  // Throws RenderError unless fps and speedup are finite and positive.
  FrameClock(double fps, double speedup) : fps_(fps), speedup_(speedup) {
    if (!(std::isfinite(fps) && fps > 0.0)) {
      throw RenderError("--fps: expected a positive number of frames per second, got " +
                        std::to_string(fps));
    }
    if (!(std::isfinite(speedup) && speedup > 0.0)) {
      throw RenderError("--speedup: expected a positive factor (simulated seconds per video "
                        "second), got " + std::to_string(speedup));
    }
  }

  double fps() const { return fps_; }
  double speedup() const { return speedup_; }
  // Simulated seconds between frames: speedup / fps.
  double frame_interval_s() const { return speedup_ / fps_; }

  // t_k = k · speedup / fps, computed from k (no accumulated rounding).
  double FrameTime(std::int64_t k) const { return static_cast<double>(k) * speedup_ / fps_; }

  std::int64_t next_frame() const { return next_; }
  double next_frame_time_s() const { return FrameTime(next_); }

  // True when the next frame's time has been reached at simulated time t. The tolerance
  // absorbs the rounding of t = n · dt so a frame due exactly on a step is not deferred.
  bool Due(double sim_time_s) const {
    return next_frame_time_s() <= sim_time_s + TimeTolerance(sim_time_s);
  }
  void Advance() { ++next_; }

  // Frames of a run of duration D: those with t_k ≤ D.
  std::int64_t FrameCount(double duration_s) const {
    if (!(duration_s >= 0.0)) return 0;
    return static_cast<std::int64_t>(
               std::floor((duration_s + TimeTolerance(duration_s)) * fps_ / speedup_)) + 1;
  }

 private:
  static double TimeTolerance(double t) { return 1e-9 * std::max(1.0, std::abs(t)); }

  double fps_;
  double speedup_;
  std::int64_t next_{0};
};

}  // namespace irslam::render
