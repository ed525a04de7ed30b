// Angle helpers: wrapping to (−π, π] and degree conversion at the JSON boundary.
#pragma once

#include <cmath>
#include <numbers>

namespace irslam {

inline constexpr double kPi = std::numbers::pi;

// Wraps an angle to (−π, π]. Exact for inputs already in range.
inline double WrapAngle(double a_rad) {
  if (a_rad > -kPi && a_rad <= kPi) return a_rad;
  double w = std::remainder(a_rad, 2.0 * kPi);  // in [−π, π]
  if (w <= -kPi) w += 2.0 * kPi;
  return w;
}

inline constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
inline constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }

}  // namespace irslam
