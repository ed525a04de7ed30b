// The constructed world of the scenario tests: line segments, one exact ray per beam, and the
// legs of a driven path (scenario_estimator_test.cc, scenario_replay_test.cc).
#pragma once

#include <cmath>
#include <optional>
#include <vector>

#include "core/angle.h"
#include "core/vec2.h"

namespace irslam::slam::scenario::constructed {

struct Segment {
  Vec2 a, b;
};

// Distance along the ray o + t·u(β) to the nearest segment, if any.
inline std::optional<double> CastRay(Vec2 o, double beam_rad, const std::vector<Segment>& walls) {
  const Vec2 d = UnitVector(beam_rad);
  std::optional<double> best;
  for (const Segment& s : walls) {
    const Vec2 e = s.b - s.a;
    const double denom = Cross(d, e);
    if (std::abs(denom) < 1e-12) continue;
    const double t = Cross(s.a - o, e) / denom;
    const double v = Cross(s.a - o, d) / denom;
    if (t > 0.0 && v >= 0.0 && v <= 1.0 && (!best || t < *best)) best = t;
  }
  return best;
}

// One motion command of the constructed run: travel ds and turn dθ per encoder step.
struct Leg {
  int steps;
  double ds_m;
  double dtheta_rad;
};

}  // namespace irslam::slam::scenario::constructed
