// The physically meaningful range of every number a world holds (SPEC §3 units), and the
// size limits that bound what any world can cost to load, validate and simulate.
//
// The loader refuses values outside these ranges where they enter (exit status 2 with the
// file, the JSON path and the range), so the engine's Box2D (single-precision floats,
// assertions on degenerate shapes) and the allocators never see an absurd value.
#pragma once

#include <cstddef>

namespace irslam::worlds {

// A closed interval [lo, hi] of one quantity, in the unit its name gives.
struct Limit {
  double lo;
  double hi;
};

// --- Geometry (metres). ---------------------------------------------------------------
// |x|, |y| of every point: a building floor fits in 2 km × 2 km, and Box2D's float
// coordinates still resolve 0.06 mm at 1 km.
inline constexpr double kMaxCoordinate_m = 1000.0;
// Wall segments and polygon edges are at least 1 cm long: Box2D welds polygon vertices
// closer than 2.5 mm (half its linear slop) and asserts on what is left.
inline constexpr double kMinEdge_m = 0.01;
inline constexpr Limit kWallThickness_m{0.01, 2.0};
// Circles (clutter: table and chair legs, 1–3 cm) from 5 mm, Box2D's linear slop.
inline constexpr Limit kCircleRadius_m{0.005, 100.0};
inline constexpr Limit kFriction{0.0, 2.0};  // Coulomb μ: ice 0.05, rubber on concrete 1.0
inline constexpr double kMaxAngle_deg = 360.0;  // |heading_deg|: finite, one turn either way

// Counts: validation is O(n²) in a polyline's points (self-intersection), the true map's
// polygon union O(n log n) in all of them. A real apartment has under 200 wall points.
inline constexpr std::size_t kMaxPolylinePoints = 1000;  // per wall, obstacle or patch
inline constexpr std::size_t kMaxWorldPoints = 10000;    // walls, obstacles and patches together
inline constexpr std::size_t kMaxWalls = 1000;
inline constexpr std::size_t kMaxObstacles = 1000;
inline constexpr std::size_t kMaxPatches = 100;
inline constexpr std::size_t kMaxNameBytes = 200;
inline constexpr std::size_t kMaxDescriptionBytes = 10000;

// --- Robot (SPEC §4; the default is a 0.17 m, 3 kg consumer vacuum cleaner). -------------
inline constexpr Limit kRobotRadius_m{0.02, 1.0};        // a 4 cm micro-robot to a 2 m cleaner
inline constexpr Limit kRobotMass_kg{0.01, 100.0};       // 10 g to 100 kg
inline constexpr Limit kWheelBase_m{0.01, 2.0};          // and at most the body's diameter
inline constexpr Limit kWheelRadius_m{0.005, 0.5};
inline constexpr Limit kEncoderCountsPerRev{1.0, 1.0e6};  // SPEC's 508.8 includes the gearbox
inline constexpr Limit kRobotSpeed_m_s{0.01, 5.0};       // max_speed and cruise_speed
inline constexpr Limit kMotorTorque_n_m{1.0e-4, 100.0};
inline constexpr Limit kWheelInertia_kg_m2{1.0e-8, 1.0};
inline constexpr Limit kCasterWeightFraction{0.0, 0.9};  // the wheels carry at least 10 %
// Rates: the encoder rate divides the physics rate (50–2000 Hz, `--physics-rate`) and the
// sensor rate divides the encoder rate, each a whole number of times.
inline constexpr Limit kEncoderRate_hz{10.0, 1000.0};
inline constexpr Limit kSensorRate_hz{1.0, 200.0};

// --- IR sensors (SPEC §4; Sharp GP2Y0A21 class: 0.1–0.8 m). ------------------------------
inline constexpr std::size_t kMaxSensors = 16;
inline constexpr Limit kSensorRange_m{0.01, 10.0};  // min_range and max_range
inline constexpr Limit kNoiseRel{0.0, 1.0};
inline constexpr Limit kDropout{0.0, 1.0};
inline constexpr int kMaxFanRays = 64;
inline constexpr Limit kFanAperture_deg{0.0, 90.0};

}  // namespace irslam::worlds
