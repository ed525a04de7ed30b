// Exact per-step sums over Monte Carlo runs, from which ANEES(k), RMS errors and mean
// variances follow. The sums are integers in fixed point, so they do not depend on the order
// or grouping of the runs: shards computed on different machines merge to the figures of a
// single-machine run bit for bit (SPEC §6 consistency, issue 12 sweeps).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "apps/run_loop.h"
#include "slam/chi_square.h"

namespace irslam::app {

// A non-negative sum in fixed point, 64 integer and 64 fraction bits. Each term is rounded
// once to the 2⁻⁶⁴ grid (5.4e-20, far below any figure of a run); then adding is exact,
// associative and commutative. Terms are below kMaxTerm = 2⁴⁰ (1.1e12), so 2²³ runs cannot
// overflow the integer part; a larger term (the NEES of a diverged filter) is refused.
class ExactSum {
 public:
  static constexpr double kMaxTerm = 1099511627776.0;  // 2⁴⁰

  // Adds v; false (nothing added) unless 0 ≤ v < kMaxTerm.
  bool Add(double v);
  void Add(const ExactSum& other);
  double value() const;  // correctly rounded to the nearest double of the integer, scaled
  // "<integer part in hex>:<16 hex digits of the fraction>", e.g. "2:8000000000000000" = 2.5.
  std::string ToText() const;
  static std::optional<ExactSum> FromText(std::string_view text);
  bool operator==(const ExactSum&) const = default;

 private:
  std::uint64_t int_{0};
  std::uint64_t frac_{0};  // units of 2⁻⁶⁴
};

// What the runs of a sweep add up to at one estimator step k.
struct McStepSums {
  double time_s{0.0};
  std::int64_t runs{0};        // runs that reached step k
  std::int64_t nees_valid{0};  // ... whose pose covariance was positive definite there
  std::int64_t saturated{0};   // ... with a term ≥ ExactSum::kMaxTerm (left out of the sums)
  ExactSum nees_pose, nees_position, nees_heading;  // Σ ε(k) of the valid runs, 3, 2, 1 DOF
  ExactSum err2_x, err2_y, err2_theta;              // Σ e(k)² over the runs, m², rad²
  ExactSum var_x, var_y, var_theta;                 // Σ P_ii(k) over the runs, m², rad²
  bool operator==(const McStepSums&) const = default;
};

// The error of one run at each step, e = estimate − truth (heading wrapped), and its σ.
struct RunErrorSeries {
  std::uint64_t seed{0};
  struct Step {
    double err_x_m, err_y_m, err_theta_rad;
    double sigma_x_m, sigma_y_m, sigma_theta_rad;
    bool operator==(const Step&) const = default;
  };
  std::vector<Step> steps;
  bool operator==(const RunErrorSeries&) const = default;
};

RunErrorSeries ErrorSeries(std::uint64_t seed, const std::vector<StepRecord>& steps);
// One step of it.
RunErrorSeries::Step ErrorStep(const StepRecord& s);

// One estimator's sums over a set of runs, step by step.
class McSeries {
 public:
  // Adds one run's estimated poses against truth. Throws std::runtime_error when its step
  // times disagree with the runs already added (runs of one sweep share the time grid).
  void AddRun(const std::vector<StepRecord>& steps);
  // The same for a run's steps first, first + 1, … as they come (a run that streams its
  // steps): the run's earlier steps must have been added.
  void AddSteps(std::size_t first, const std::vector<StepRecord>& steps);
  // Adds the sums of another set of runs (a shard). Same time-grid check.
  void Add(const McSeries& other);
  const std::vector<McStepSums>& steps() const { return steps_; }
  std::vector<McStepSums>& mutable_steps() { return steps_; }
  bool operator==(const McSeries&) const = default;

 private:
  std::vector<McStepSums> steps_;
};

// Which NEES of the pose: the whole pose (3 DOF), its position (2 DOF) or heading (1 DOF).
enum class NeesPart { kPose, kPosition, kHeading };
int DegreesOfFreedom(NeesPart part);

// ANEES(k) over `runs` runs: NaN where some run did not reach step k or its NEES is undefined
// there (singular covariance), +∞ where a run's NEES saturated.
double AneesAt(const McStepSums& s, NeesPart part, std::int64_t runs);

struct AneesSummary {
  double mean{0.0};              // time average of ANEES(k) over the steps it is defined at
  double in_band_fraction{0.0};  // share of those steps with ANEES(k) inside the band
  slam::ChiSquareBand band;      // two-sided 95 % band of χ²_{dof·N}/N
  std::int64_t steps{0};             // steps averaged (from skip_steps on, ANEES defined)
  std::int64_t steps_undefined{0};   // steps left out: NEES undefined in some run
  std::int64_t steps_saturated{0};   // counted outside the band, left out of the mean
};

AneesSummary SummariseAnees(const McSeries& series, NeesPart part, std::int64_t runs,
                            std::size_t skip_steps);

// Text forms for shard files (one line per step; round-trip exact).
std::string SeriesToCsv(const McSeries& series);
// Throws std::runtime_error naming `where` and the line for a malformed file.
McSeries SeriesFromCsv(const std::string& text, const std::string& where);
std::string ErrorSeriesToCsv(const RunErrorSeries& series);
RunErrorSeries ErrorSeriesFromCsv(const std::string& text, std::uint64_t seed,
                                  const std::string& where);

// Shortest text that reads back as exactly `v` ("nan", "inf", "-inf" for non-finite values).
std::string ExactNumber(double v);
// Parses ExactNumber's text (and any decimal number); nullopt when `text` is not one.
std::optional<double> ParseNumber(std::string_view text);

}  // namespace irslam::app
