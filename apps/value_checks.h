// Checks a number given on the command line or in a configuration file against the
// physically meaningful range of the quantity it stands for.
//
// Numbers are read as decimal text only: "1.5", "-2", "1e-3"; never hex ("0x10"), octal
// ("010" is ten), "nan" or "inf". Integers never wrap: "-1" or 2^64 for an unsigned seed is
// refused, not turned into 18446744073709551615. Messages print human numbers:
//   --fps: expected video frames per second in [1, 120], got nan
// The checks are plain functions (for values read from JSON) and CLI11 validators built on
// them (for options), so that the command line and a run configuration file refuse the
// same values with the same words.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace irslam::app {

// The valid values of one quantity: [lo, hi], or (lo, hi] when lo_open. `what` names the
// quantity with its unit, as the message should say it ("simulated seconds").
struct Bounds {
  double lo{0.0};
  double hi{0.0};
  const char* what{""};
  bool lo_open{false};
};

// Integer quantities: [lo, hi].
struct IntegerBounds {
  std::int64_t lo{0};
  std::int64_t hi{0};
  const char* what{""};
};

// The ranges of the run options (SPEC units). Shared by the CLI and run configuration files.
// Simulated time: up to one day (a vacuum robot's battery lasts 1–3 h; a day of
// trajectory.csv at 100 Hz is 8.6 M rows, about 1.7 GB).
inline constexpr Bounds kDurationBounds{0.1, 86400.0, "simulated seconds"};
inline constexpr Bounds kPhysicsRateBounds{50.0, 2000.0, "physics steps per second"};
inline constexpr Bounds kFollowDistanceBounds{0.12, 0.6, "wall-following distance in metres"};
inline constexpr Bounds kEdgeDistanceBounds{0.1, 0.6, "edge-cleaning distance in metres"};
inline constexpr Bounds kSpeedBounds{0.02, 0.3, "cruise speed in m/s"};
// Relative σ of each wheel's true radius: up to 5 % (a worn or mismatched tyre).
inline constexpr Bounds kWheelToleranceBounds{0.0, 0.05, "relative wheel radius sigma"};
// The estimator's wheel base over the world's (the calibrated one is 1.00057): ±10 %.
inline constexpr Bounds kWheelBaseScaleBounds{0.9, 1.1, "wheel base over the world's"};
// While the bumper is pressed: σ of one scale error per contact episode, up to 10× the counts.
inline constexpr Bounds kContactSlipBounds{0.0, 10.0, "relative sigma of the counts while the bumper is pressed"};
// Correlation of the two wheels' contact slip: 0 independent, 1 both slip together.
inline constexpr Bounds kContactSlipCorrelationBounds{0.0, 1.0, "correlation of the two wheels' contact slip"};
// σ_u = a_u·|u| + b_u (counts): a_u up to 100 % of the count, b_u up to 100 counts.
inline constexpr Bounds kOdometryNoiseABounds{0.0, 1.0, "odometry noise a_u (sigma per count)"};
inline constexpr Bounds kOdometryNoiseBBounds{0.0, 100.0, "odometry noise b_u in counts"};
inline constexpr Bounds kFpsBounds{1.0, 120.0, "video frames per second"};
inline constexpr Bounds kSpeedupBounds{0.1, 1000.0, "simulated seconds per video second"};
inline constexpr IntegerBounds kWidthBounds{64, 7680, "frame width in pixels"};
inline constexpr IntegerBounds kHeightBounds{64, 4320, "frame height in pixels"};
inline constexpr IntegerBounds kRunsBounds{1, 100000, "number of runs"};
inline constexpr IntegerBounds kThreadsBounds{0, 256, "worker threads (0 = all cores)"};

// "1.5", "86400", "1e-09", "1.8e+308", "nan": at most 6 significant digits.
std::string HumanNumber(double v);
// "[1, 120]" or "(0, 86400]".
std::string RangeText(const Bounds& bounds);

// nullopt when v is finite and inside `bounds`, else "expected <what> in [lo, hi], got <v>".
std::optional<std::string> CheckNumber(double v, const Bounds& bounds);
std::optional<std::string> CheckInteger(std::int64_t v, const IntegerBounds& bounds);

// Decimal text → number, or nullopt: an optional sign, digits with an optional fraction,
// an optional exponent; nothing else (no spaces, hex, nan, inf). Overflow gives ±inf.
std::optional<double> ParseDecimalNumber(std::string_view text);
// Decimal integer text (an optional sign, then digits; leading zeros are decimal) → value,
// or nullopt when it is not such text or does not fit.
std::optional<std::int64_t> ParseDecimalInteger(std::string_view text);
std::optional<std::uint64_t> ParseDecimalUnsigned(std::string_view text);

// CLI11 validators for options. Each checks the text, refuses it with the message above,
// and hands CLI11 a canonical decimal spelling (so that "010" reaches it as 10, never as
// octal 8).
CLI::Validator NumberIn(const Bounds& bounds);
CLI::Validator IntegerIn(const IntegerBounds& bounds);
// Any unsigned 64-bit integer, in decimal: a seed.
CLI::Validator SeedNumber();

}  // namespace irslam::app
