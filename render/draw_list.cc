#include "render/draw_list.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/angle.h"

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#endif
#include <stb/stb_easy_font.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace irslam::render {
namespace {

Vec2 Normalized(Vec2 v) {
  const double n = Norm(v);
  return n > 0.0 ? v / n : Vec2{0.0, 0.0};
}

// Turns sharper than this (cosine of half the turn below 0.5, i.e. a turn over 120°) get
// butt ends and a round join instead of a mitre: a mitre would spike out to hw / cos.
constexpr double kMinMitreCos = 0.5;
constexpr double kSimplifyTolerancePx = 0.25;

// Douglas–Peucker: drops points whose removal moves the line by less than `tolerance_px`
// (a quarter pixel is invisible under 4× MSAA). Long straight stretches of a trajectory
// collapse to their end points, which keeps a 10-minute path cheap to draw.
std::vector<Vec2> Simplify(const std::vector<Vec2>& p, double tolerance_px) {
  const std::size_t n = p.size();
  if (n < 3) return p;
  std::vector<bool> keep(n, false);
  keep[0] = keep[n - 1] = true;
  std::vector<std::pair<std::size_t, std::size_t>> stack = {{0, n - 1}};
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    const Vec2 a = p[i], d = p[j] - p[i];
    const double len = Norm(d);
    double worst = -1.0;
    std::size_t worst_k = i;
    for (std::size_t k = i + 1; k < j; ++k) {
      const double dist = len > 0.0 ? std::abs(Cross(d, p[k] - a)) / len : Distance(p[k], a);
      if (dist > worst) {
        worst = dist;
        worst_k = k;
      }
    }
    if (worst > tolerance_px) {
      keep[worst_k] = true;
      stack.push_back({i, worst_k});
      stack.push_back({worst_k, j});
    }
  }
  std::vector<Vec2> out;
  for (std::size_t k = 0; k < n; ++k) {
    if (keep[k]) out.push_back(p[k]);
  }
  return out;
}

}  // namespace

void DrawList::Clear() {
  vertices_.clear();
  batches_.clear();
  clipped_ = false;
  clip_ = {};
}

void DrawList::SetClip(const ClipRect* clip) {
  clipped_ = clip != nullptr;
  clip_ = clip ? *clip : ClipRect{};
}

bool DrawList::SameAs(const DrawList& other) const {
  static_assert(sizeof(Vertex) == 12, "Vertex must have no padding to compare bytes");
  return batches_ == other.batches_ && vertices_.size() == other.vertices_.size() &&
         (vertices_.empty() ||
          std::memcmp(vertices_.data(), other.vertices_.data(), vertices_.size() * sizeof(Vertex)) == 0);
}

void DrawList::Push(Vec2 p, Rgba color) {
  vertices_.push_back({static_cast<float>(p.x), static_cast<float>(p.y), color});
}

void DrawList::ExtendTriangleBatch(int added_vertices) {
  if (batches_.empty() || batches_.back().kind != DrawBatch::Kind::kTriangles ||
      batches_.back().clipped != clipped_ || !(batches_.back().clip == clip_)) {
    DrawBatch b;
    b.kind = DrawBatch::Kind::kTriangles;
    b.clipped = clipped_;
    b.clip = clip_;
    b.first = static_cast<int>(vertices_.size()) - added_vertices;
    b.count = 0;
    batches_.push_back(b);
  }
  batches_.back().count += added_vertices;
}

int DrawList::CircleSegments(double radius_px) {
  // About one segment per 3 px of circumference: the chord error stays under 0.1 px.
  const double n = std::ceil(2.0 * kPi * radius_px / 3.0);
  return static_cast<int>(std::clamp(n, 12.0, 96.0));
}

void DrawList::Triangle(Vec2 a, Vec2 b, Vec2 c, Rgba color) {
  Push(a, color);
  Push(b, color);
  Push(c, color);
  ExtendTriangleBatch(3);
}

void DrawList::Quad(Vec2 a, Vec2 b, Vec2 c, Vec2 d, Rgba color) {
  Push(a, color); Push(b, color); Push(c, color);
  Push(a, color); Push(c, color); Push(d, color);
  ExtendTriangleBatch(6);
}

void DrawList::Rect(Vec2 tl, Vec2 br, Rgba color) {
  Quad(tl, {br.x, tl.y}, br, {tl.x, br.y}, color);
}

void DrawList::FillConvex(const std::vector<Vec2>& polygon, Rgba color) {
  for (std::size_t i = 1; i + 1 < polygon.size(); ++i) {
    Triangle(polygon[0], polygon[i], polygon[i + 1], color);
  }
}

void DrawList::Line(Vec2 a, Vec2 b, double width_px, Rgba color) {
  const Vec2 d = b - a;
  if (Norm(d) <= 0.0) return;
  const Vec2 n = Perp(Normalized(d)) * (0.5 * width_px);
  Quad(a + n, b + n, b - n, a - n, color);
}

void DrawList::Polyline(const std::vector<Vec2>& points, double width_px, Rgba color,
                        bool closed, double min_step_px) {
  std::vector<Vec2> p;
  p.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec2 q = points[i];
    if (!std::isfinite(q.x) || !std::isfinite(q.y)) continue;
    if (p.empty() || Distance(q, p.back()) >= std::max(min_step_px, 1e-9)) {
      p.push_back(q);
    } else if (i + 1 == points.size() && p.size() > 1) {
      p.back() = q;  // keep the true end point
    }
  }
  if (closed && p.size() > 2 && Distance(p.front(), p.back()) < std::max(min_step_px, 1e-9)) {
    p.pop_back();
  }
  if (!closed) p = Simplify(p, kSimplifyTolerancePx);
  const int n = static_cast<int>(p.size());
  if (n < 2) return;
  const int segments = closed ? n : n - 1;
  const double hw = 0.5 * width_px;
  std::vector<Vec2> normal(segments);
  for (int i = 0; i < segments; ++i) normal[i] = Perp(Normalized(p[(i + 1) % n] - p[i]));

  // Offset at vertex j for the segment leaving (leaving = true) or arriving at it.
  std::vector<Vec2> mitre(n);
  std::vector<bool> sharp(n, false);
  for (int j = 0; j < n; ++j) {
    const bool interior = closed || (j > 0 && j < n - 1);
    if (!interior) continue;
    const Vec2 n_in = normal[(j - 1 + segments) % segments];
    const Vec2 n_out = normal[j % segments];
    const Vec2 m = Normalized(n_in + n_out);
    const double c = Dot(m, n_out);
    if (c < kMinMitreCos) {
      sharp[j] = true;
    } else {
      mitre[j] = m * (hw / c);
    }
  }
  for (int i = 0; i < segments; ++i) {
    const int j0 = i, j1 = (i + 1) % n;
    const bool mitred0 = (closed || j0 > 0) && !sharp[j0];
    const bool mitred1 = (closed || j1 < n - 1) && !sharp[j1];
    const Vec2 s = mitred0 ? mitre[j0] : normal[i] * hw;
    const Vec2 e = mitred1 ? mitre[j1] : normal[i] * hw;
    Quad(p[j0] + s, p[j1] + e, p[j1] - e, p[j0] - s, color);
  }
  for (int j = 0; j < n; ++j) {
    if (sharp[j]) Disc(p[j], hw, color);
  }
}

void DrawList::DashedLine(Vec2 a, Vec2 b, double width_px, double dash_px, double gap_px,
                          Rgba color) {
  const double len = Distance(a, b);
  if (len <= 0.0 || dash_px <= 0.0) return;
  const Vec2 u = (b - a) / len;
  for (double s = 0.0; s < len; s += dash_px + gap_px) {
    Line(a + u * s, a + u * std::min(len, s + dash_px), width_px, color);
  }
}

void DrawList::Disc(Vec2 c, double r, Rgba color) {
  if (r <= 0.0) return;
  const int n = CircleSegments(r);
  Vec2 prev = c + Vec2{r, 0.0};
  for (int k = 1; k <= n; ++k) {
    const double a = 2.0 * kPi * k / n;
    const Vec2 q = c + Vec2{r * std::cos(a), r * std::sin(a)};
    Triangle(c, prev, q, color);
    prev = q;
  }
}

void DrawList::Ring(Vec2 c, double r, double width_px, Rgba color) {
  const double ri = std::max(0.0, r - 0.5 * width_px), ro = r + 0.5 * width_px;
  const int n = CircleSegments(ro);
  for (int k = 0; k < n; ++k) {
    const double a0 = 2.0 * kPi * k / n, a1 = 2.0 * kPi * (k + 1) / n;
    const Vec2 u0{std::cos(a0), std::sin(a0)}, u1{std::cos(a1), std::sin(a1)};
    Quad(c + u0 * ro, c + u1 * ro, c + u1 * ri, c + u0 * ri, color);
  }
}

void DrawList::EllipseOutline(Vec2 c, double a, double b, double angle_rad, double width_px,
                              Rgba color) {
  if (!(a > 0.0) || !(b >= 0.0)) return;
  const int n = CircleSegments(a);
  const Vec2 ua = UnitVector(angle_rad), ub = Perp(ua);
  std::vector<Vec2> pts;
  pts.reserve(n);
  for (int k = 0; k < n; ++k) {
    const double t = 2.0 * kPi * k / n;
    pts.push_back(c + ua * (a * std::cos(t)) + ub * (b * std::sin(t)));
  }
  Polyline(pts, width_px, color, /*closed=*/true, /*min_step_px=*/0.0);
}

void DrawList::FillPolygon(const std::vector<const std::vector<Vec2>*>& rings, Rgba color) {
  DrawBatch batch;
  batch.kind = DrawBatch::Kind::kStencilFill;
  batch.clipped = clipped_;
  batch.clip = clip_;
  batch.first = static_cast<int>(vertices_.size());
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const std::vector<Vec2>* ring : rings) {
    const std::vector<Vec2>& r = *ring;
    for (std::size_t i = 1; i + 1 < r.size(); ++i) {
      Push(r[0], color);
      Push(r[i], color);
      Push(r[i + 1], color);
    }
    for (Vec2 q : r) {
      x0 = std::min(x0, q.x); y0 = std::min(y0, q.y);
      x1 = std::max(x1, q.x); y1 = std::max(y1, q.y);
    }
  }
  batch.count = static_cast<int>(vertices_.size()) - batch.first;
  if (batch.count == 0) return;
  batch.cover_first = static_cast<int>(vertices_.size());
  const Vec2 a{x0 - 1, y0 - 1}, b{x1 + 1, y0 - 1}, c{x1 + 1, y1 + 1}, d{x0 - 1, y1 + 1};
  Push(a, color); Push(b, color); Push(c, color);
  Push(a, color); Push(c, color); Push(d, color);
  batch.cover_count = 6;
  batches_.push_back(batch);
}

void DrawList::Text(Vec2 top_left, const std::string& text, double scale, Rgba color) {
  if (text.empty()) return;
  std::vector<char> str(text.begin(), text.end());
  str.push_back('\0');
  // Each glyph is at most a few dozen quads of 64 bytes; 1 KiB per character is ample.
  std::vector<char> buffer(1024 * (text.size() + 1));
  const int quads = stb_easy_font_print(0.0f, 0.0f, str.data(), nullptr, buffer.data(),
                                        static_cast<int>(buffer.size()));
  struct EasyVertex { float x, y, z; unsigned char c[4]; };
  static_assert(sizeof(EasyVertex) == 16);
  for (int q = 0; q < quads; ++q) {
    Vec2 v[4];
    for (int k = 0; k < 4; ++k) {
      EasyVertex ev;
      std::memcpy(&ev, buffer.data() + (4 * q + k) * sizeof(EasyVertex), sizeof ev);
      v[k] = top_left + Vec2{ev.x * scale, ev.y * scale};
    }
    Quad(v[0], v[1], v[2], v[3], color);
  }
}

double DrawList::TextWidthPx(const std::string& text, double scale) {
  std::vector<char> str(text.begin(), text.end());
  str.push_back('\0');
  return stb_easy_font_width(str.data()) * scale;
}

}  // namespace irslam::render
