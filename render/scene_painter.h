// Turns a Scene into a DrawList for a given Layout: the picture's content and style.
//
// Two lists, drawn in this order. Background (what stays the same from frame to frame of a
// run, so the renderer can reuse it): floor patches, metre grid, solids, the true map
// overlay, start pose, and the side panel's background, title, legend and scale bar.
// Foreground: estimated-wall bands, trajectories, the estimated map with its covariance
// ellipses, robot, IR beams, estimated pose, and the panel's info lines (time, errors,
// hypotheses). Map layers are clipped to the map viewport. Sizes are in design pixels
// (Layout::unit) so a frame looks the same at any resolution. Pure CPU, deterministic: the
// same Scene and Layout give the same vertices.
#pragma once

#include "render/draw_list.h"
#include "render/layout.h"
#include "render/scene.h"

namespace irslam::render {

// χ² quantiles behind the drawn confidence regions.
inline constexpr double kChi2TwoDof95 = 5.991;  // χ²₂(0.95): 95 % ellipse, k = 2.45
inline constexpr double kZ95 = 1.960;           // √χ²₁(0.95): 95 % band of a scalar

void PaintScene(const Scene& scene, const Layout& layout, DrawList* background,
                DrawList* foreground);

// The 95 % ellipse of a world-frame covariance, in pixels: semi-axes and the angle of the
// first axis in pixel coordinates (y down). Negative eigenvalues are clamped to zero.
struct PixelEllipse {
  double semi_a_px{0.0};
  double semi_b_px{0.0};
  double angle_rad{0.0};
};
PixelEllipse EllipseInPixels(const Cov2& cov_world_m2, double px_per_m, double chi2);

}  // namespace irslam::render
