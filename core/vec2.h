// A 2-D vector in metres: the one point/direction type every module shares.
#pragma once

#include <cmath>

namespace irslam {

struct Vec2 {
  double x{0.0};
  double y{0.0};

  constexpr Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  constexpr Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  constexpr Vec2 operator-() const { return {-x, -y}; }
  constexpr Vec2 operator*(double s) const { return {x * s, y * s}; }
  constexpr Vec2 operator/(double s) const { return {x / s, y / s}; }
  Vec2& operator+=(Vec2 o) { x += o.x; y += o.y; return *this; }
  Vec2& operator-=(Vec2 o) { x -= o.x; y -= o.y; return *this; }
  constexpr bool operator==(const Vec2&) const = default;
};

inline constexpr Vec2 operator*(double s, Vec2 v) { return {s * v.x, s * v.y}; }
inline constexpr double Dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
// z-component of the 3-D cross product: > 0 when b is counter-clockwise from a.
inline constexpr double Cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double Norm(Vec2 v) { return std::hypot(v.x, v.y); }
inline double Distance(Vec2 a, Vec2 b) { return Norm(a - b); }
// u(β) = (cos β, sin β): unit vector at angle β from the x-axis.
inline Vec2 UnitVector(double angle_rad) { return {std::cos(angle_rad), std::sin(angle_rad)}; }
// Rotates v by +90° (counter-clockwise).
inline constexpr Vec2 Perp(Vec2 v) { return {-v.y, v.x}; }

}  // namespace irslam
