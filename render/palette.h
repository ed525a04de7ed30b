// The colours every irslam picture uses: the Okabe–Ito colour-blind-safe palette plus greys.
//
// Okabe & Ito (2008), "Color Universal Design": the eight colours stay distinguishable
// under protanopia, deuteranopia and tritanopia. Roles are fixed so that a colour means the
// same thing in every frame, preview and legend.
#pragma once

#include <cstdint>

namespace irslam::render {

struct Rgba {
  std::uint8_t r{0}, g{0}, b{0}, a{255};
  constexpr bool operator==(const Rgba&) const = default;
  constexpr Rgba WithAlpha(std::uint8_t alpha) const { return {r, g, b, alpha}; }
};

namespace okabe_ito {
inline constexpr Rgba kBlack{0, 0, 0, 255};
inline constexpr Rgba kOrange{230, 159, 0, 255};
inline constexpr Rgba kSkyBlue{86, 180, 233, 255};
inline constexpr Rgba kBluishGreen{0, 158, 115, 255};
inline constexpr Rgba kYellow{240, 228, 66, 255};
inline constexpr Rgba kBlue{0, 114, 178, 255};
inline constexpr Rgba kVermillion{213, 94, 0, 255};
inline constexpr Rgba kReddishPurple{204, 121, 167, 255};
}  // namespace okabe_ito

// Roles (what each colour means in a picture).
namespace palette {
inline constexpr Rgba kBackground{255, 255, 255, 255};  // free floor at default friction
inline constexpr Rgba kPanel{247, 247, 247, 255};       // side panel behind text and legend
inline constexpr Rgba kPanelRule{200, 200, 200, 255};
inline constexpr Rgba kSolid{112, 112, 112, 255};       // walls and obstacles (filled)
inline constexpr Rgba kGrid{225, 225, 225, 255};        // metre grid
inline constexpr Rgba kText{20, 20, 20, 255};
inline constexpr Rgba kTrueWall = okabe_ito::kBlack;    // oriented true-map overlay
inline constexpr Rgba kTruePath = okabe_ito::kBlack;
inline constexpr Rgba kDeadReckoning = okabe_ito::kVermillion;
inline constexpr Rgba kEstimate = okabe_ito::kBlue;     // estimated path, pose, walls
inline constexpr Rgba kConcave = okabe_ito::kOrange;    // concave (inside) corners
inline constexpr Rgba kConvex = okabe_ito::kReddishPurple;  // convex (protruding) corners
inline constexpr Rgba kBeam = okabe_ito::kBluishGreen;  // IR beams and their hit points
inline constexpr Rgba kSlippery = okabe_ito::kSkyBlue;  // floor with μ below the default
inline constexpr Rgba kGrippy = okabe_ito::kYellow;     // floor with μ above the default
inline constexpr Rgba kSweptFloor = okabe_ito::kBluishGreen.WithAlpha(70);   // coverage overlay
inline constexpr Rgba kMissedFloor = okabe_ito::kVermillion.WithAlpha(50);   // reachable, not swept
inline constexpr Rgba kRobotFill{215, 215, 215, 255};  // the robot's body
inline constexpr Rgba kRobotOutline = okabe_ito::kBlack;
}  // namespace palette

}  // namespace irslam::render
