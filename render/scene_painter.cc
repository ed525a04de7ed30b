#include "render/scene_painter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "core/angle.h"
#include "render/palette.h"

namespace irslam::render {
namespace {

std::string Format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

// What a legend swatch looks like.
enum class Swatch { kFill, kLine, kDashed, kBeam, kDimBeam, kLGlyph, kDots, kEllipse, kDisc, kArrow };

struct LegendEntry {
  Swatch swatch;
  Rgba color;
  std::string label;
};

class Painter {
 public:
  Painter(const Scene& scene, const Layout& layout)
      : scene_(scene), layout_(layout), cam_(layout.camera), u_(layout.unit) {}

  void Paint(DrawList* background, DrawList* foreground) {
    const PixelRect& m = layout_.map;
    const ClipRect map_clip{static_cast<int>(std::floor(m.x0)), static_cast<int>(std::floor(m.y0)),
                            static_cast<int>(std::ceil(m.x1)), static_cast<int>(std::ceil(m.y1))};
    out_ = background;
    out_->SetClip(&map_clip);
    Patches();
    Grid();
    Solids();
    TrueWalls();
    TrueCorners();
    StartPose();
    out_->SetClip(nullptr);
    Panel(/*dynamic=*/false);

    out_ = foreground;
    out_->SetClip(&map_clip);
    Coverage();
    WallBands();
    Paths();
    EstimatedWalls();
    EstimatedCorners();
    Robot();
    Rays();
    EstimatedPose();
    out_->SetClip(nullptr);
    Panel(/*dynamic=*/true);
  }

 private:
  Vec2 P(Vec2 world) const { return cam_.PixelFromWorld(world); }
  double Px(double metres) const { return metres * cam_.px_per_m; }
  std::vector<Vec2> P(const std::vector<Vec2>& world) const {
    std::vector<Vec2> px;
    px.reserve(world.size());
    for (Vec2 p : world) px.push_back(P(p));
    return px;
  }
  double TextScale() const { return 1.75 * u_; }

  // --- world layers -------------------------------------------------------------------

  static bool Slippery(double mu, double mu0) { return mu < mu0; }

  void Patches() {
    const double mu0 = scene_.default_friction;
    for (const FloorPatch& patch : scene_.patches) {
      if (patch.polygon.size() < 3) continue;
      const double rel = mu0 > 0.0 ? std::abs(patch.friction - mu0) / mu0 : 1.0;
      // Opacity grows with the relative difference from the default μ: 40/255 for a small
      // difference, up to 180/255 for μ = 0 or μ ≥ 2 μ_default.
      const auto alpha = static_cast<std::uint8_t>(40.0 + 140.0 * std::min(1.0, rel));
      const Rgba tint =
          (Slippery(patch.friction, mu0) ? palette::kSlippery : palette::kGrippy).WithAlpha(alpha);
      const std::vector<Vec2> px = P(patch.polygon);
      if (patch.friction != mu0) out_->FillPolygon({&px}, tint);
      out_->Polyline(px, 1.0 * u_, tint.WithAlpha(255), /*closed=*/true);

      // Label at the bounding-box centre when it fits.
      double x0 = px[0].x, x1 = px[0].x, y0 = px[0].y, y1 = px[0].y;
      for (Vec2 q : px) {
        x0 = std::min(x0, q.x); x1 = std::max(x1, q.x);
        y0 = std::min(y0, q.y); y1 = std::max(y1, q.y);
      }
      std::vector<std::string> label;
      if (!patch.name.empty()) label.push_back(patch.name);
      label.push_back(Format("mu %.2f", patch.friction));
      const double s = 1.5 * u_;
      const double line_h = DrawList::kLineHeightUnits * s;
      double widest = 0.0;
      for (const std::string& l : label) widest = std::max(widest, DrawList::TextWidthPx(l, s));
      const double block_h = line_h * label.size();
      if (widest + 4 * u_ > x1 - x0 || block_h + 4 * u_ > y1 - y0) continue;
      double y = 0.5 * (y0 + y1) - 0.5 * block_h + 2.0 * s;
      for (const std::string& l : label) {
        out_->Text({0.5 * (x0 + x1) - 0.5 * DrawList::TextWidthPx(l, s), y}, l, s,
                  palette::kText.WithAlpha(200));
        y += line_h;
      }
    }
  }

  // Metres between grid lines: 1 m, or the smallest of 2, 5, 10, … m keeping lines ≥ 20 px
  // apart.
  double GridStep() const {
    const double steps[] = {1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0};
    for (double s : steps) {
      if (Px(s) >= 20.0 * u_) return s;
    }
    return 100.0;
  }

  void Grid() {
    if (!scene_.grid) return;
    const PixelRect& m = layout_.map;
    const Vec2 lo = cam_.WorldFromPixel({m.x0, m.y1});
    const Vec2 hi = cam_.WorldFromPixel({m.x1, m.y0});
    const double step = GridStep();
    const double w = 1.0 * u_;
    const double s = 1.25 * u_;
    const Rgba label = palette::kText.WithAlpha(140);
    for (double x = std::ceil(lo.x / step) * step; x <= hi.x; x += step) {
      const double px = P({x, 0.0}).x;
      out_->Line({px, m.y0}, {px, m.y1}, w, palette::kGrid);
      const std::string t = Format("%g", x + 0.0);  // + 0.0: no "-0"
      out_->Text({px + 2 * u_, m.y1 - 10 * s}, t, s, label);
    }
    for (double y = std::ceil(lo.y / step) * step; y <= hi.y; y += step) {
      const double py = P({0.0, y}).y;
      out_->Line({m.x0, py}, {m.x1, py}, w, palette::kGrid);
      const std::string t = Format("%g", y + 0.0);
      out_->Text({m.x0 + 3 * u_, py - 9 * s}, t, s, label);
    }
  }

  void Solids() {
    for (const Polygon& poly : scene_.solids) {
      if (poly.outer.size() < 3) continue;
      std::vector<std::vector<Vec2>> rings;
      rings.reserve(1 + poly.holes.size());
      rings.push_back(P(poly.outer));
      for (const auto& h : poly.holes) rings.push_back(P(h));
      std::vector<const std::vector<Vec2>*> ptrs;
      for (const auto& r : rings) ptrs.push_back(&r);
      out_->FillPolygon(ptrs, palette::kSolid);
    }
  }

  static Vec2 WallPoint(const EstimatedWall& w, double s) {
    const Vec2 n{-std::sin(w.phi_rad), std::cos(w.phi_rad)};
    return n * w.r_m + UnitVector(w.phi_rad) * s;
  }

  void WallBands() {
    for (const EstimatedWall& w : scene_.estimated_walls) {
      if (!w.cov_r_phi) continue;
      const Cov2& c = *w.cov_r_phi;
      const Vec2 n{-std::sin(w.phi_rad), std::cos(w.phi_rad)};
      constexpr int kSamples = 24;
      std::vector<Vec2> ring;
      ring.reserve(2 * (kSamples + 1));
      std::array<double, kSamples + 1> half{};
      for (int k = 0; k <= kSamples; ++k) {
        const double s = w.s_begin_m + (w.s_end_m - w.s_begin_m) * k / kSamples;
        // σ²(s) = σ_r² + 2 s σ_rφ + s² σ_φ²: normal offset of the line at p(s).
        const double var = c.xx + 2.0 * s * c.xy + s * s * c.yy;
        half[k] = kZ95 * std::sqrt(std::max(0.0, var));
        ring.push_back(P(WallPoint(w, s) + n * half[k]));
      }
      for (int k = kSamples; k >= 0; --k) {
        const double s = w.s_begin_m + (w.s_end_m - w.s_begin_m) * k / kSamples;
        ring.push_back(P(WallPoint(w, s) - n * half[k]));
      }
      out_->FillPolygon({&ring}, palette::kEstimate.WithAlpha(55));
    }
  }

  // Ticks from the middle of a→b towards its left (free) side, about every 40 px.
  void Ticks(Vec2 a_world, Vec2 b_world, double length_px, double width_px, Rgba color,
             bool only_middle) {
    const Vec2 d = b_world - a_world;
    const double len_m = Norm(d);
    if (len_m <= 0.0) return;
    const Vec2 n = Perp(d / len_m);
    const int count = only_middle ? 1 : std::max(1, static_cast<int>(Px(len_m) / (40.0 * u_)));
    for (int i = 0; i < count; ++i) {
      const Vec2 base = a_world + d * ((i + 0.5) / count);
      out_->Line(P(base), P(base + n * (length_px / cam_.px_per_m)), width_px, color);
    }
  }

  void TrueWalls() {
    for (const TrueWallMark& w : scene_.true_walls) {
      out_->Line(P(w.a), P(w.b), 1.25 * u_, palette::kTrueWall);
      Ticks(w.a, w.b, 5.0 * u_, 1.25 * u_, palette::kTrueWall, /*only_middle=*/false);
    }
  }

  // An L along u(φ_c) and u(φ_c + π/2) from corner c (world), arms in pixels.
  void LGlyph(Vec2 c_world, double phi_c_rad, double arm_px, double width_px, Rgba color) {
    const Vec2 c = P(c_world);
    // Directions in pixel space (y flipped).
    const Vec2 ua_w = UnitVector(phi_c_rad), ub_w = UnitVector(phi_c_rad + kPi / 2);
    const Vec2 ua{ua_w.x, -ua_w.y}, ub{ub_w.x, -ub_w.y};
    out_->Polyline({c + ua * arm_px, c, c + ub * arm_px}, width_px, color, false, 0.0);
  }

  void TrueCorners() {
    for (const TrueCornerMark& k : scene_.true_corners) {
      const Rgba color = k.concave ? palette::kConcave : palette::kConvex;
      if (!k.right_angle) {
        out_->Disc(P(k.p), 3.5 * u_, color);
        continue;
      }
      // Offset into free space (inside Q for concave, outside for convex) so the glyph
      // sits beside the walls rather than on them.
      const Vec2 diag = (UnitVector(k.phi_c_rad) + UnitVector(k.phi_c_rad + kPi / 2)) / std::sqrt(2.0);
      const double offset_m = 4.0 * u_ / cam_.px_per_m;
      const Vec2 c = k.p + diag * (k.concave ? offset_m : -offset_m);
      LGlyph(c, k.phi_c_rad, 12.0 * u_, 2.0 * u_, color);
    }
  }

  // The swept and missed floor, cut on the renderer's dirty-tile grid (kDirtyTilePx): in each
  // tile, runs of equal cells row by row, merged with the rows above while they repeat
  // exactly. A tile's rectangles depend only on the cells under it, so a newly swept cell
  // changes the rectangles of its own tile only, and the renderer redraws only the tiles
  // whose triangles changed. Cell edges keep the exact pixel coordinates of the cell grid
  // and the cuts lie on whole pixels, where no sample lies, so each sample of the floor is
  // tinted once, whatever the decomposition (the translucent tint has no seams).
  void Coverage() {
    if (!scene_.coverage) return;
    const CoverageLayer& c = *scene_.coverage;
    if (c.nx <= 0 || c.ny <= 0 || c.cells.size() != static_cast<std::size_t>(c.nx) * c.ny) return;
    // Pixel edges of the cell columns (x grows with i) and rows (y falls as j grows).
    std::vector<double> xe(static_cast<std::size_t>(c.nx) + 1), ye(static_cast<std::size_t>(c.ny) + 1);
    for (int i = 0; i <= c.nx; ++i) xe[i] = P(c.origin + Vec2{i * c.cell_m, 0.0}).x;
    for (int j = 0; j <= c.ny; ++j) ye[j] = P(c.origin + Vec2{0.0, j * c.cell_m}).y;
    if (!(xe[c.nx] > xe[0]) || !(ye[0] > ye[c.ny])) return;
    const double tile = kDirtyTilePx;
    // The cells [lo, hi) whose pixel span meets [t0, t1) (edges ascending when `rising`).
    auto span = [](const std::vector<double>& e, bool rising, double t0, double t1) {
      const int n = static_cast<int>(e.size()) - 1;
      int lo = 0, hi = n;
      if (rising) {
        while (lo < n && e[lo + 1] <= t0) ++lo;
        hi = lo;
        while (hi < n && e[hi] < t1) ++hi;
      } else {
        while (lo < n && e[lo + 1] >= t1) ++lo;
        hi = lo;
        while (hi < n && e[hi] > t0) ++hi;
      }
      return std::pair{lo, hi};
    };
    struct Run {
      int i0, i1;  // [i0, i1)
      std::uint8_t value;
      double y_bottom;  // pixel y of the merged rectangle's lower edge
    };
    std::vector<Run> open, next;
    const int b_first = static_cast<int>(std::floor(ye[c.ny] / tile));
    const int b_last = static_cast<int>(std::floor(ye[0] / tile));
    const int a_first = static_cast<int>(std::floor(xe[0] / tile));
    const int a_last = static_cast<int>(std::floor(xe[c.nx] / tile));
    std::vector<std::pair<int, int>> columns;  // the cells of each tile column, once
    for (int a = a_first; a <= a_last; ++a) columns.push_back(span(xe, true, a * tile, (a + 1) * tile));
    for (int b = b_first; b <= b_last; ++b) {
      const double y0 = b * tile, y1 = (b + 1) * tile;
      const auto [j_lo, j_hi] = span(ye, false, y0, y1);  // rows j_hi - 1 (top) … j_lo (bottom)
      for (int a = a_first; a <= a_last; ++a) {
        const double x0 = a * tile, x1 = (a + 1) * tile;
        const auto [i_lo, i_hi] = columns[static_cast<std::size_t>(a - a_first)];
        if (i_lo >= i_hi || j_lo >= j_hi) continue;
        auto left = [&](int i) { return std::max(xe[i], x0); };
        auto right = [&](int i) { return std::min(xe[i], x1); };
        auto draw = [&](const Run& r, double y_top) {
          const Vec2 top_left{left(r.i0), y_top};
          const Vec2 bottom_right{right(r.i1), r.y_bottom};
          // Empty in the vertices' floats: a cell edge within rounding of the tile edge.
          if (!(static_cast<float>(bottom_right.x) > static_cast<float>(top_left.x)) ||
              !(static_cast<float>(bottom_right.y) > static_cast<float>(top_left.y))) {
            return;
          }
          out_->Rect(top_left, bottom_right,
                     r.value == CoverageLayer::kSwept ? palette::kSweptFloor : palette::kMissedFloor);
        };
        open.clear();
        for (int j = j_lo; j < j_hi; ++j) {  // bottom to top
          const double row_bottom = std::min(ye[j], y1);
          const double row_top = std::max(ye[j + 1], y0);
          const std::uint8_t* row = &c.cells[static_cast<std::size_t>(j) * c.nx];
          next.clear();
          std::size_t k = 0;
          for (int i = i_lo; i < i_hi;) {
            int e = i;
            while (e < i_hi && row[e] == row[i]) ++e;
            if (row[i] != CoverageLayer::kNotFloor) {
              Run r{i, e, row[i], row_bottom};
              while (k < open.size() && open[k].i0 < i) draw(open[k++], row_bottom);
              if (k < open.size() && open[k].i0 == i && open[k].i1 == e && open[k].value == row[i]) {
                r.y_bottom = open[k++].y_bottom;  // continues the rectangle from the row below
              }
              next.push_back(r);
            }
            i = e;
          }
          while (k < open.size()) draw(open[k++], row_bottom);
          std::swap(open, next);
          if (j + 1 == j_hi) {
            for (const Run& r : open) draw(r, row_top);
          }
        }
      }
    }
  }

  void Paths() {
    out_->Polyline(P(scene_.dead_reckoning_path), 1.75 * u_, palette::kDeadReckoning);
    out_->Polyline(P(scene_.estimated_path), 2.5 * u_, palette::kEstimate);
    out_->Polyline(P(scene_.true_path), 1.25 * u_, palette::kTruePath);
  }

  void EstimatedWalls() {
    for (const EstimatedWall& w : scene_.estimated_walls) {
      const Vec2 a = WallPoint(w, w.s_begin_m), b = WallPoint(w, w.s_end_m);
      out_->Line(P(a), P(b), 3.0 * u_, palette::kEstimate);
      // Orientation: one tick towards the free side (left of φ_w).
      const Vec2 dir = UnitVector(w.phi_rad) * (w.s_end_m >= w.s_begin_m ? 1.0 : -1.0);
      Ticks(a, a + dir * std::abs(w.s_end_m - w.s_begin_m), 6.0 * u_, 2.0 * u_,
            palette::kEstimate, /*only_middle=*/true);
    }
  }

  void Ellipse(Vec2 center_world, const Cov2& cov, Rgba color, double width_px) {
    const PixelEllipse e = EllipseInPixels(cov, cam_.px_per_m, kChi2TwoDof95);
    const Vec2 c = P(center_world);
    if (e.semi_a_px < 0.75 * width_px) {
      out_->Disc(c, 0.75 * width_px, color);  // smaller than a line: a dot says as much
      return;
    }
    out_->EllipseOutline(c, e.semi_a_px, std::max(e.semi_b_px, 0.0), e.angle_rad, width_px, color);
  }

  void EstimatedCorners() {
    for (const EstimatedCorner& k : scene_.estimated_corners) {
      const Rgba color = k.concave ? palette::kConcave : palette::kConvex;
      LGlyph(k.p, k.phi_c_rad, 14.0 * u_, 3.0 * u_, color);
      if (k.cov_xy) Ellipse(k.p, *k.cov_xy, color, 1.25 * u_);
    }
  }

  void Robot() {
    if (!scene_.robot) return;
    const Pose2& r = *scene_.robot;
    const Vec2 c = P(r.translation());
    const double rad = Px(scene_.robot_radius_m);
    out_->Disc(c, rad, palette::kRobotFill);
    out_->Ring(c, rad, 1.5 * u_, palette::kRobotOutline);
    out_->Line(c, P(r * Vec2{scene_.robot_radius_m, 0.0}), 1.5 * u_, palette::kRobotOutline);
  }

  void Rays() {
    for (const Ray& ray : scene_.rays) {
      if (!ray.hit) out_->Line(P(ray.from), P(ray.to), 1.0 * u_, palette::kBeam.WithAlpha(80));
    }
    for (const Ray& ray : scene_.rays) {
      if (!ray.hit) continue;
      out_->Line(P(ray.from), P(ray.to), 1.5 * u_, palette::kBeam);
      out_->Disc(P(ray.to), 3.0 * u_, palette::kBeam);
    }
  }

  void EstimatedPose() {
    if (!scene_.estimated_pose) return;
    const Pose2& e = *scene_.estimated_pose;
    const Vec2 c = P(e.translation());
    const double len = std::max(Px(scene_.robot_radius_m), 12.0 * u_);
    if (scene_.estimated_heading_var_rad2) {
      // ±1.96 σ_θ wedge, capped at a half turn.
      const double half = std::min(kPi, kZ95 * std::sqrt(std::max(0.0, *scene_.estimated_heading_var_rad2)));
      const int n = std::max(2, static_cast<int>(std::ceil(half / 0.05)));
      std::vector<Vec2> fan{c};
      for (int k = 0; k <= n; ++k) {
        const double a = e.theta_rad - half + 2.0 * half * k / n;
        fan.push_back(c + Vec2{std::cos(a), -std::sin(a)} * len);
      }
      for (std::size_t i = 1; i + 1 < fan.size(); ++i) {
        out_->Triangle(fan[0], fan[i], fan[i + 1], palette::kEstimate.WithAlpha(50));
      }
    }
    if (scene_.estimated_pose_cov_xy) Ellipse(e.translation(), *scene_.estimated_pose_cov_xy, palette::kEstimate, 1.5 * u_);
    Arrow(c, e.theta_rad, len, 2.0 * u_, palette::kEstimate);
    out_->Disc(c, 2.5 * u_, palette::kEstimate);
  }

  // An arrow from c (pixels) along world heading θ.
  void Arrow(Vec2 c, double heading_rad, double length_px, double width_px, Rgba color) {
    const Vec2 d{std::cos(heading_rad), -std::sin(heading_rad)};
    const Vec2 tip = c + d * length_px;
    const double head = 4.0 * width_px;
    out_->Line(c, tip - d * (0.8 * head), width_px, color);
    out_->Triangle(tip, tip - d * head + Perp(d) * (0.5 * head), tip - d * head - Perp(d) * (0.5 * head), color);
  }

  void StartPose() {
    if (!scene_.start_pose) return;
    const Pose2& s = *scene_.start_pose;
    const Vec2 c = P(s.translation());
    const double rad = Px(scene_.robot_radius_m);
    // Dashed outline of the robot's footprint plus a heading arrow.
    const int dashes = std::max(8, static_cast<int>(2.0 * kPi * rad / (8.0 * u_)));
    for (int k = 0; k < dashes; k += 1) {
      if (k % 2) continue;
      std::vector<Vec2> arc;
      for (int j = 0; j <= 4; ++j) {
        const double a = 2.0 * kPi * (k + j / 4.0) / dashes;
        arc.push_back(c + Vec2{std::cos(a), std::sin(a)} * rad);
      }
      out_->Polyline(arc, 1.25 * u_, palette::kText, false, 0.0);
    }
    Arrow(c, s.theta_rad, std::max(rad, 10.0 * u_), 1.5 * u_, palette::kText);
    const double ts = 1.5 * u_;
    out_->Text(c + Vec2{rad + 3.0 * u_, rad}, "start", ts, palette::kText);
  }

  // --- panel ---------------------------------------------------------------------------

  std::vector<LegendEntry> LegendEntries() const {
    std::vector<LegendEntry> e;
    if (!scene_.solids.empty()) e.push_back({Swatch::kFill, palette::kSolid, "wall / obstacle"});
    bool low = false, high = false;
    for (const FloorPatch& p : scene_.patches) {
      low |= p.friction < scene_.default_friction;
      high |= p.friction > scene_.default_friction;
    }
    if (low) e.push_back({Swatch::kFill, palette::kSlippery.WithAlpha(140),
                          Format("floor mu < %.2f", scene_.default_friction)});
    if (high) e.push_back({Swatch::kFill, palette::kGrippy.WithAlpha(140),
                           Format("floor mu > %.2f", scene_.default_friction)});
    if (!scene_.true_walls.empty()) e.push_back({Swatch::kLine, palette::kTrueWall, "true wall, ticks: free side"});
    bool tcc = false, tcx = false;
    for (const TrueCornerMark& c : scene_.true_corners) (c.concave ? tcc : tcx) = true;
    bool oblique = false;
    for (const TrueCornerMark& c : scene_.true_corners) oblique |= !c.right_angle;
    if (tcc) e.push_back({Swatch::kLGlyph, palette::kConcave, "concave corner"});
    if (tcx) e.push_back({Swatch::kLGlyph, palette::kConvex, "convex corner"});
    if (oblique) e.push_back({Swatch::kDots, palette::kConcave, "corner, not 90 deg"});
    if (scene_.start_pose) e.push_back({Swatch::kArrow, palette::kText, "start pose"});
    if (scene_.coverage) {
      e.push_back({Swatch::kFill, palette::kSweptFloor, "floor swept"});
      e.push_back({Swatch::kFill, palette::kMissedFloor, "floor not swept"});
    }
    if (scene_.true_path.size() > 1) e.push_back({Swatch::kLine, palette::kTruePath, "true path"});
    if (scene_.dead_reckoning_path.size() > 1)
      e.push_back({Swatch::kLine, palette::kDeadReckoning, "dead reckoning"});
    if (scene_.estimated_path.size() > 1 || scene_.estimated_pose)
      e.push_back({Swatch::kLine, palette::kEstimate, "SLAM estimate"});
    if (scene_.robot) e.push_back({Swatch::kDisc, palette::kRobotOutline, "robot (true pose)"});
    // Both beam entries whenever there are beams: whether a beam returns changes from frame
    // to frame, and a legend that flickered with it would also defeat the background reuse.
    if (!scene_.rays.empty()) {
      e.push_back({Swatch::kBeam, palette::kBeam, "IR beam, hit"});
      e.push_back({Swatch::kDimBeam, palette::kBeam.WithAlpha(80), "IR beam, no return"});
    }
    if (!scene_.estimated_walls.empty()) e.push_back({Swatch::kLine, palette::kEstimate, "mapped wall"});
    bool band = false;
    for (const EstimatedWall& w : scene_.estimated_walls) band |= w.cov_r_phi.has_value();
    if (band) e.push_back({Swatch::kFill, palette::kEstimate.WithAlpha(55), "95% wall band"});
    bool ecc = false, ecx = false, eell = false;
    for (const EstimatedCorner& c : scene_.estimated_corners) {
      (c.concave ? ecc : ecx) = true;
      eell |= c.cov_xy.has_value();
    }
    if (ecc) e.push_back({Swatch::kLGlyph, palette::kConcave, "mapped concave corner"});
    if (ecx) e.push_back({Swatch::kLGlyph, palette::kConvex, "mapped convex corner"});
    if (eell || scene_.estimated_pose_cov_xy)
      e.push_back({Swatch::kEllipse, palette::kEstimate, "95% covariance"});
    return e;
  }

  void DrawSwatch(const LegendEntry& e, Vec2 left_mid, double w, double h) {
    const Vec2 l = left_mid, r = left_mid + Vec2{w, 0.0};
    switch (e.swatch) {
      case Swatch::kFill:
        out_->Rect(l - Vec2{0.0, 0.5 * h}, r + Vec2{0.0, 0.5 * h}, e.color);
        break;
      case Swatch::kLine:
        out_->Line(l, r, 2.5 * u_, e.color);
        break;
      case Swatch::kDashed:
        out_->DashedLine(l, r, 2.0 * u_, 5.0 * u_, 3.0 * u_, e.color);
        break;
      case Swatch::kBeam:
        out_->Line(l, r, 1.5 * u_, e.color);
        out_->Disc(r, 3.0 * u_, e.color);
        break;
      case Swatch::kDimBeam:
        out_->Line(l, r, 1.0 * u_, e.color);
        break;
      case Swatch::kLGlyph: {
        const Vec2 c = l + Vec2{0.5 * w - 0.5 * h, 0.5 * h};
        out_->Polyline({c + Vec2{h, 0.0}, c, c - Vec2{0.0, h}}, 2.5 * u_, e.color, false, 0.0);
        break;
      }
      case Swatch::kDots:
        out_->Disc(l + Vec2{0.3 * w, 0.0}, 3.5 * u_, palette::kConcave);
        out_->Disc(l + Vec2{0.7 * w, 0.0}, 3.5 * u_, palette::kConvex);
        break;
      case Swatch::kEllipse:
        out_->EllipseOutline(l + Vec2{0.5 * w, 0.0}, 0.45 * w, 0.35 * h, 0.0, 1.5 * u_, e.color);
        break;
      case Swatch::kDisc:
        out_->Disc(l + Vec2{0.5 * w, 0.0}, 0.6 * h, palette::kRobotFill);
        out_->Ring(l + Vec2{0.5 * w, 0.0}, 0.6 * h, 1.5 * u_, e.color);
        break;
      case Swatch::kArrow:
        Arrow(l, 0.0, w, 1.5 * u_, e.color);
        break;
    }
  }

  std::vector<std::string> InfoLines() const {
    const Overlay& o = scene_.overlay;
    std::vector<std::string> lines;
    if (o.time_s) lines.push_back(Format("t = %.1f s", *o.time_s));
    if (o.speedup) lines.push_back(Format("speed-up %gx", *o.speedup));
    if (o.hypotheses) lines.push_back("hypotheses " + std::to_string(*o.hypotheses));
    if (o.slam_position_error_m) {
      std::string l = Format("SLAM error %.3f m", *o.slam_position_error_m);
      if (o.slam_heading_error_rad) l += Format(", %.1f deg", RadToDeg(*o.slam_heading_error_rad));
      lines.push_back(l);
    } else if (o.slam_heading_error_rad) {
      lines.push_back(Format("SLAM heading error %.1f deg", RadToDeg(*o.slam_heading_error_rad)));
    }
    if (o.odometry_position_error_m)
      lines.push_back(Format("odometry error %.3f m", *o.odometry_position_error_m));
    if (scene_.coverage) lines.push_back(Format("floor swept %.1f%%", 100.0 * scene_.coverage->fraction));
    for (const std::string& l : o.lines) lines.push_back(l);
    return lines;
  }

  // The longest "nice" length (1, 2, 5 × 10^k m) no longer than max_px.
  double ScaleBarMetres(double max_px) const {
    double best = 0.01;
    for (double decade = 0.01; decade <= 1000.0; decade *= 10.0) {
      for (double m : {1.0, 2.0, 5.0}) {
        if (Px(m * decade) <= max_px) best = m * decade;
      }
    }
    return best;
  }

  void ScaleBar(Vec2 bottom_left, double max_px) {
    const double metres = ScaleBarMetres(max_px);
    const double len = Px(metres);
    const double w = 3.0 * u_;
    const Vec2 a = bottom_left, b = bottom_left + Vec2{len, 0.0};
    out_->Line(a, b, w, palette::kText);
    out_->Line(a + Vec2{0.0, 0.5 * w}, a - Vec2{0.0, 8.0 * u_}, 1.5 * u_, palette::kText);
    out_->Line(b + Vec2{0.0, 0.5 * w}, b - Vec2{0.0, 8.0 * u_}, 1.5 * u_, palette::kText);
    const std::string label = metres >= 1.0 ? Format("%g m", metres) : Format("%g cm", metres * 100.0);
    const double s = TextScale();
    out_->Text({0.5 * (a.x + b.x) - 0.5 * DrawList::TextWidthPx(label, s),
               a.y - 10.0 * u_ - DrawList::kCapHeightUnits * s},
              label, s, palette::kText);
  }

  // The panel's static part (background, title, legend, scale bar) or its dynamic part (the
  // info lines: time, errors, hypotheses).
  void Panel(bool dynamic) {
    if (!layout_.panel) {
      if (scene_.scale_bar && !dynamic) {
        const PixelRect& m = layout_.map;
        ScaleBar({m.x0 + 16.0 * u_, m.y1 - 14.0 * u_}, 0.25 * m.width());
      }
      return;
    }
    const PixelRect& p = *layout_.panel;
    if (!dynamic) {
      out_->Rect({p.x0, p.y0}, {p.x1, p.y1}, palette::kPanel);
      out_->Line({p.x0 + 0.5 * u_, p.y0}, {p.x0 + 0.5 * u_, p.y1}, 1.0 * u_, palette::kPanelRule);
    }
    const double pad = 18.0 * u_;
    const double x = p.x0 + pad;
    double y = p.y0 + pad;
    const double s = TextScale();
    const double line_h = DrawList::kLineHeightUnits * s + 4.0 * u_;
    if (!scene_.overlay.title.empty()) {
      const double ts = 2.25 * u_;
      if (!dynamic) out_->Text({x, y}, scene_.overlay.title, ts, palette::kText);
      y += DrawList::kLineHeightUnits * ts + 8.0 * u_;
    }
    for (const std::string& l : InfoLines()) {
      if (dynamic) out_->Text({x, y}, l, s, palette::kText);
      y += line_h;
    }
    if (dynamic) return;
    if (scene_.legend) {
      const std::vector<LegendEntry> entries = LegendEntries();
      if (!entries.empty()) {
        y += 10.0 * u_;
        out_->Line({x, y}, {p.x1 - pad, y}, 1.0 * u_, palette::kPanelRule);
        y += 14.0 * u_;
        const double sw = 30.0 * u_, sh = 10.0 * u_;
        for (const LegendEntry& e : entries) {
          DrawSwatch(e, {x, y + 0.5 * DrawList::kCapHeightUnits * s}, sw, sh);
          out_->Text({x + sw + 10.0 * u_, y}, e.label, s, palette::kText);
          y += line_h;
        }
      }
    }
    if (scene_.scale_bar) ScaleBar({x, p.y1 - pad}, p.width() - 2.0 * pad);
  }

  const Scene& scene_;
  const Layout& layout_;
  const Camera& cam_;
  const double u_;
  DrawList* out_{nullptr};
};

}  // namespace

PixelEllipse EllipseInPixels(const Cov2& c, double px_per_m, double chi2) {
  // Pixel covariance: J C Jᵀ with J = diag(s, −s) (y flipped) ⇒ xy changes sign.
  const double s2 = px_per_m * px_per_m;
  const double a = s2 * c.xx, b = -s2 * c.xy, d = s2 * c.yy;
  const double mean = 0.5 * (a + d);
  const double rad = std::sqrt(0.25 * (a - d) * (a - d) + b * b);
  const double l1 = std::max(0.0, mean + rad), l2 = std::max(0.0, mean - rad);
  PixelEllipse e;
  e.semi_a_px = std::sqrt(chi2 * l1);
  e.semi_b_px = std::sqrt(chi2 * l2);
  e.angle_rad = 0.5 * std::atan2(2.0 * b, a - d);
  return e;
}

void PaintScene(const Scene& scene, const Layout& layout, DrawList* background,
                DrawList* foreground) {
  background->Clear();
  foreground->Clear();
  Painter(scene, layout).Paint(background, foreground);
}

}  // namespace irslam::render
