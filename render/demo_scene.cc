#include "render/demo_scene.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/angle.h"

namespace irslam::render {
namespace {

// Point at arc length s along a closed polyline (wrapping).
Vec2 AlongLoop(const std::vector<Vec2>& loop, double s, double* heading_rad) {
  double total = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i) total += Distance(loop[i], loop[(i + 1) % loop.size()]);
  s = std::fmod(s, total);
  if (s < 0) s += total;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Vec2 a = loop[i], b = loop[(i + 1) % loop.size()];
    const double l = Distance(a, b);
    if (s <= l) {
      if (heading_rad) *heading_rad = std::atan2(b.y - a.y, b.x - a.x);
      return a + (b - a) * (s / l);
    }
    s -= l;
  }
  return loop.front();
}

}  // namespace

Scene MakeDemoScene(double frame) {
  Scene scene;
  const double h = kDemoHalfWall;
  const std::vector<Vec2> inner = {{h, h}, {5 - h, h}, {5 - h, 3 - h}, {3 - h, 3 - h},
                                   {3 - h, 5 - h}, {h, 5 - h}};
  const std::vector<Vec2> outer = {{-h, -h}, {5 + h, -h}, {5 + h, 3 + h}, {3 + h, 3 + h},
                                   {3 + h, 5 + h}, {-h, 5 + h}};
  const std::vector<Vec2> box = {{3.6, 0.6}, {3.6, 1.0}, {4.2, 1.0}, {4.2, 0.6}};  // clockwise
  scene.solids.push_back({outer, {inner}});
  scene.solids.push_back({box, {}});
  scene.default_friction = 0.8;
  scene.patches.push_back({{{0.5, 2.0}, {2.0, 2.0}, {2.0, 2.6}, {0.5, 2.6}}, 0.1, "wet tiles"});
  scene.patches.push_back({{{0.4, 3.4}, {1.6, 3.4}, {1.6, 4.4}, {0.4, 4.4}}, 1.2, "rug"});

  // True map: the inside ring counter-clockwise and the box clockwise keep free space on the
  // left of every edge.
  for (const auto* ring : {&inner, &box}) {
    for (std::size_t i = 0; i < ring->size(); ++i) {
      scene.true_walls.push_back({(*ring)[i], (*ring)[(i + 1) % ring->size()]});
    }
  }
  scene.true_corners = {{{h, h}, 0.0, true, true},
                        {{5 - h, h}, kPi / 2, true, true},
                        {{5 - h, 3 - h}, kPi, true, true},
                        {{3 - h, 3 - h}, 0.0, false, true},
                        {{3 - h, 5 - h}, kPi, true, true},
                        {{h, 5 - h}, -kPi / 2, true, true},
                        {{3.6, 0.6}, 0.0, false, true},
                        {{4.2, 0.6}, kPi / 2, false, true},
                        {{4.2, 1.0}, kPi, false, true},
                        {{3.6, 1.0}, -kPi / 2, false, true}};

  // A wall-following loop 0.35 m inside the room, walked up to `frame`.
  const double d = 0.35 + h;
  const std::vector<Vec2> loop = {{d, d}, {5 - d, d}, {5 - d, 3 - d}, {3 - d, 3 - d},
                                  {3 - d, 5 - d}, {d, 5 - d}};
  const double length = 2 * (5 - 2 * d) + 2 * (3 - 2 * d) + 2 * (2.0);
  const double travelled = std::clamp(frame, 0.0, 1.0) * 1.5 * length;
  const int n = std::max(2, static_cast<int>(travelled / 0.02));
  double heading = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double s = travelled * k / n;
    Vec2 p = AlongLoop(loop, s, &heading);
    p += Vec2{0.0, 0.015 * std::sin(3.1 * s)};  // controller wobble
    scene.true_path.push_back(p);
    // Dead reckoning drifts: a slowly growing heading bias rotates it about the start.
    const double drift = 0.012 * s;
    const Vec2 q = p - loop.front();
    scene.dead_reckoning_path.push_back(loop.front() + Vec2{q.x * std::cos(drift) - q.y * std::sin(drift),
                                                            q.x * std::sin(drift) + q.y * std::cos(drift)} * 1.01);
    scene.estimated_path.push_back(p + Vec2{0.02 * std::sin(0.7 * s), 0.02 * std::cos(0.9 * s)});
  }
  const Vec2 robot_p = scene.true_path.back();
  const Pose2 robot{robot_p.x, robot_p.y, heading};
  scene.robot = robot;
  scene.robot_radius_m = 0.17;
  scene.start_pose = Pose2{loop.front().x, loop.front().y, 0.0};

  // Two sensor fans (5 rays over 4°, SPEC §4), ray cast against the true walls: right
  // (ψ = −90°) and front-right (ψ = −45°), no return beyond 0.8 m.
  for (const double psi : {-kPi / 2, -kPi / 4}) {
    const Vec2 mount = robot * Vec2{0.17 * std::cos(psi), 0.17 * std::sin(psi)};
    for (int r = 0; r < 5; ++r) {
      const Vec2 u = UnitVector(robot.theta_rad + psi + DegToRad(-2.0 + r));
      double range = 0.8;
      bool hit = false;
      for (const TrueWallMark& w : scene.true_walls) {
        // mount + t·u = a + s·(b − a): solve with 2-D cross products.
        const Vec2 e = w.b - w.a;
        const double den = Cross(u, e);
        if (std::abs(den) < 1e-12) continue;
        const double t = Cross(w.a - mount, e) / den;
        const double sa = Cross(w.a - mount, u) / den;
        if (t > 0.0 && t < range && sa >= 0.0 && sa <= 1.0) {
          range = t;
          hit = true;
        }
      }
      scene.rays.push_back({mount, mount + u * range, hit});
    }
  }

  scene.estimated_pose = Pose2{scene.estimated_path.back().x, scene.estimated_path.back().y,
                               WrapAngle(heading + 0.03)};
  scene.estimated_pose_cov_xy = Cov2{0.0016, 0.0004, 0.0009};
  scene.estimated_heading_var_rad2 = 0.0025;

  // Estimated walls along the inside ring, observed over most of their length.
  for (std::size_t i = 0; i < inner.size(); ++i) {
    const Vec2 a = inner[i], b = inner[(i + 1) % inner.size()];
    const double phi = std::atan2(b.y - a.y, b.x - a.x) + 0.004 * (i % 3 == 0 ? 1 : -1);
    const Vec2 nrm{-std::sin(phi), std::cos(phi)};
    const double r = Dot(nrm, a) + 0.01;
    const double sa = Dot(UnitVector(phi), a), sb = Dot(UnitVector(phi), b);
    // (r, φ) covariance of a line known to σ_m = 8 mm at its observed middle s_mid and to
    // σ_φ in direction: offset(s) = δr + s δφ must have variance σ_m² at s = s_mid.
    const double s_mid = 0.5 * (sa + sb), sm = 0.008, sp = 0.003 + 0.001 * i;
    scene.estimated_walls.push_back({r, phi, sa + 0.3, sb - 0.3,
                                     Cov2{sm * sm + s_mid * s_mid * sp * sp, -s_mid * sp * sp, sp * sp}});
  }
  for (std::size_t i = 0; i < 6; ++i) {
    const TrueCornerMark& t = scene.true_corners[i];
    scene.estimated_corners.push_back({t.p + Vec2{0.02, -0.015}, t.phi_c_rad + 0.01, t.concave,
                                       Cov2{2e-4 + 1e-4 * i, 5e-5, 1.5e-4}});
  }

  scene.grid = true;
  scene.overlay.title = "l-room (demo scene)";
  scene.overlay.time_s = 600.0 * frame;
  scene.overlay.speedup = 10.0;
  scene.overlay.hypotheses = 3;
  scene.overlay.slam_position_error_m = 0.021;
  scene.overlay.slam_heading_error_rad = 0.01;
  scene.overlay.odometry_position_error_m = 0.41;
  scene.overlay.lines = {"estimator fej, scenario DA"};
  scene.bounds_min = {-h, -h};
  scene.bounds_max = {5 + h, 5 + h};
  return scene;
}

}  // namespace irslam::render
