// Exact per-step sums of Monte Carlo runs (apps/mc_sums.h): the same figures whatever the
// order or grouping of the runs, and ANEES(k) as the hand-computed mean of the runs' NEES.
#include "apps/mc_sums.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "slam/chi_square.h"

namespace irslam::app {
namespace {

TEST(ExactSumTest, AddsExactlyInAnyOrderAndGrouping) {
  // 1000 values over eleven decades: double summation depends on the order, these sums do not.
  std::mt19937_64 engine(7);
  std::vector<double> v;
  for (int i = 0; i < 1000; ++i) {
    v.push_back(std::ldexp(static_cast<double>(engine() >> 11), -53) * std::pow(10.0, i % 11 - 6));
  }
  ExactSum forward, backward, grouped[4], merged;
  for (double x : v) ASSERT_TRUE(forward.Add(x));
  for (auto it = v.rbegin(); it != v.rend(); ++it) backward.Add(*it);
  for (std::size_t i = 0; i < v.size(); ++i) grouped[i * 4 / v.size()].Add(v[i]);
  for (int g = 3; g >= 0; --g) merged.Add(grouped[g]);
  EXPECT_EQ(forward, backward);
  EXPECT_EQ(forward, merged);
  // And it is the sum: against a long-double Kahan sum (independent), to double precision.
  long double kahan = 0.0L, c = 0.0L;
  for (double x : v) {
    const long double y = x - c, t = kahan + y;
    c = (t - kahan) - y;
    kahan = t;
  }
  EXPECT_NEAR(forward.value(), static_cast<double>(kahan), 1e-15 * static_cast<double>(kahan));
}

TEST(ExactSumTest, HoldsHalvesExactlyAndReadsBackItsText) {
  ExactSum s;
  for (int i = 0; i < 3; ++i) s.Add(0.5);
  s.Add(1024.25);
  EXPECT_EQ(s.value(), 1025.75);  // 3·0.5 + 1024.25, exactly representable
  EXPECT_EQ(s.ToText(), "401:c000000000000000");  // 0x401 = 1025, 0xc0… = 0.75
  const std::optional<ExactSum> back = ExactSum::FromText(s.ToText());
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(*back, s);
  EXPECT_FALSE(ExactSum::FromText("401:c0").has_value());
  EXPECT_FALSE(ExactSum::FromText("x:c000000000000000").has_value());
}

// The fraction keeps its 16 hex digits with leading zeros; the integer part has none.
TEST(ExactSumTest, TextPadsTheFractionAndNotTheIntegerPart) {
  ExactSum zero;
  EXPECT_EQ(zero.ToText(), "0:0000000000000000");
  ExactSum tiny;
  tiny.Add(std::ldexp(1.0, -60));  // 2⁻⁶⁰ = 0x10 · 2⁻⁶⁴
  EXPECT_EQ(tiny.ToText(), "0:0000000000000010");
  ExactSum big;
  big.Add(std::ldexp(1.0, 39));  // below kMaxTerm = 2⁴⁰
  big.Add(std::ldexp(3.0, -64));
  EXPECT_EQ(big.ToText(), "8000000000:0000000000000003");
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1e6);
  for (int i = 0; i < 1000; ++i) {
    ExactSum s;
    for (int k = 0; k < 5; ++k) s.Add(u(rng));
    const std::string text = s.ToText();
    EXPECT_EQ(text.size() - text.find(':'), 17u) << text;
    EXPECT_EQ(ExactSum::FromText(text), s) << text;
  }
}

TEST(ExactSumTest, RefusesNegativeNonFiniteAndTooLargeTerms) {
  ExactSum s;
  EXPECT_FALSE(s.Add(-1e-9));
  EXPECT_FALSE(s.Add(std::nan("")));
  EXPECT_FALSE(s.Add(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(s.Add(ExactSum::kMaxTerm));
  EXPECT_TRUE(s.Add(std::nextafter(ExactSum::kMaxTerm, 0.0)));
  EXPECT_EQ(ExactSum().value(), 0.0);
}

// A step whose pose error is (a·σx, b·σy, c·σθ) under a diagonal covariance has NEES a²+b²+c²
// (pose), a²+b² (position), c² (heading).
StepRecord Step(double t, double a, double b, double c) {
  const double sx = 0.02, sy = 0.01, st = 0.005;
  StepRecord s;
  s.time_s = t;
  s.truth = Pose2{1.0, 2.0, 0.3};
  s.estimate = Pose2{1.0 + a * sx, 2.0 + b * sy, 0.3 + c * st};
  s.estimate_cov = {sx * sx, 0.0, 0.0, sy * sy, 0.0, st * st};
  return s;
}

TEST(McSeriesTest, AneesIsTheMeanOfTheRunsNeesAtEachStep) {
  McSeries series;
  series.AddRun({Step(0.01, 1, 0, 0), Step(0.02, 1, 1, 1)});
  series.AddRun({Step(0.01, 0, 2, 0), Step(0.02, 0, 0, 2)});
  series.AddRun({Step(0.01, 0, 0, 3), Step(0.02, 2, 2, 0)});
  ASSERT_EQ(series.steps().size(), 2u);
  // Step 0: pose NEES 1, 4, 9 → 14/3; position 1, 4, 0 → 5/3; heading 0, 0, 9 → 3.
  EXPECT_NEAR(AneesAt(series.steps()[0], NeesPart::kPose, 3), 14.0 / 3.0, 1e-12);
  EXPECT_NEAR(AneesAt(series.steps()[0], NeesPart::kPosition, 3), 5.0 / 3.0, 1e-12);
  EXPECT_NEAR(AneesAt(series.steps()[0], NeesPart::kHeading, 3), 3.0, 1e-12);
  // Step 1: pose 3, 4, 8 → 5.
  EXPECT_NEAR(AneesAt(series.steps()[1], NeesPart::kPose, 3), 5.0, 1e-12);
  // RMS x error at step 1: errors 0.02, 0, 0.04 m → √((4e-4 + 16e-4)/3).
  EXPECT_NEAR(std::sqrt(series.steps()[1].err2_x.value() / 3), std::sqrt(20e-4 / 3), 1e-15);

  const AneesSummary s = SummariseAnees(series, NeesPart::kPose, 3, 0);
  EXPECT_NEAR(s.mean, (14.0 / 3.0 + 5.0) / 2.0, 1e-12);
  EXPECT_EQ(s.steps, 2);
  const slam::ChiSquareBand band = slam::AverageNeesBand(3, 3);
  EXPECT_EQ(s.band.lower, band.lower);
  EXPECT_DOUBLE_EQ(s.in_band_fraction, (band.Contains(14.0 / 3.0) + band.Contains(5.0)) / 2.0);
}

TEST(McSeriesTest, SingularCovarianceLeavesTheStepOutAndHugeNeesSaturates) {
  McSeries series;
  StepRecord singular = Step(0.01, 1, 0, 0);
  singular.estimate_cov = {};  // the exactly known start pose: NEES undefined
  StepRecord diverged = Step(0.02, 1e7, 0, 0);  // NEES 1e14 ≥ 2⁴⁰
  series.AddRun({singular, Step(0.02, 1, 0, 0), Step(0.03, 1, 0, 0)});
  series.AddRun({Step(0.01, 1, 0, 0), diverged, Step(0.03, 0, 1, 0)});
  EXPECT_TRUE(std::isnan(AneesAt(series.steps()[0], NeesPart::kPose, 2)));
  EXPECT_TRUE(std::isinf(AneesAt(series.steps()[1], NeesPart::kPose, 2)));
  EXPECT_NEAR(AneesAt(series.steps()[2], NeesPart::kPose, 2), 1.0, 1e-12);
  const AneesSummary s = SummariseAnees(series, NeesPart::kPose, 2, 0);
  EXPECT_EQ(s.steps_undefined, 1);
  EXPECT_EQ(s.steps_saturated, 1);
  EXPECT_EQ(s.steps, 2);  // the saturated step counts, outside the band
  EXPECT_NEAR(s.mean, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.in_band_fraction, slam::AverageNeesBand(2, 3).Contains(1.0) ? 0.5 : 0.0);
}

TEST(McSeriesTest, ShardSumsAddUpToTheWholeAndSurviveTheirText) {
  std::vector<std::vector<StepRecord>> runs;
  for (int r = 0; r < 8; ++r) {
    runs.push_back({Step(0.01, 0.1 * r, -0.3, 0.7), Step(0.02, 1.0 / (r + 1), 0.2 * r, -0.1)});
  }
  McSeries whole, a, b;
  for (int r = 0; r < 8; ++r) whole.AddRun(runs[r]);
  for (int r = 7; r >= 0; --r) (r % 3 == 0 ? a : b).AddRun(runs[r]);
  McSeries merged = SeriesFromCsv(SeriesToCsv(b), "b.csv");
  merged.Add(SeriesFromCsv(SeriesToCsv(a), "a.csv"));
  EXPECT_EQ(merged, whole);
  EXPECT_EQ(SeriesToCsv(merged), SeriesToCsv(whole));
}

// Runs that stream their steps (irslam mc on threads) add them in batches, interleaved with
// other runs' batches: the sums are those of whole runs added one after another.
TEST(McSeriesTest, InterleavedBatchesOfStreamedRunsSumToTheWholeRuns) {
  std::vector<std::vector<StepRecord>> runs(3);
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 7; ++k) runs[r].push_back(Step(0.01 * (k + 1), 0.3 * r - 0.1 * k, 0.2 * k, 0.5 - r));
  }
  McSeries whole, streamed;
  for (const auto& run : runs) whole.AddRun(run);
  auto batch = [&](int r, std::size_t first, std::size_t n) {
    streamed.AddSteps(first, std::vector<StepRecord>(runs[r].begin() + first, runs[r].begin() + first + n));
  };
  batch(1, 0, 3);
  batch(0, 0, 2);
  batch(1, 3, 4);
  batch(2, 0, 7);
  batch(0, 2, 5);
  EXPECT_EQ(streamed, whole);
  // A batch whose earlier steps were never added is a fault of the caller.
  McSeries gap;
  EXPECT_THROW(gap.AddSteps(1, {Step(0.02, 0, 0, 0)}), std::logic_error);
}

TEST(McSeriesTest, RunsOnDifferentTimeGridsAreRefused) {
  McSeries series;
  series.AddRun({Step(0.01, 0, 0, 0)});
  EXPECT_THROW(series.AddRun({Step(0.02, 0, 0, 0)}), std::runtime_error);
}

TEST(McSeriesTest, MalformedSumsFileNamesTheLine) {
  try {
    SeriesFromCsv(SeriesToCsv(McSeries()) + "0,0.01,1,1,0,zz\n", "shard/sums_fej.csv");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("shard/sums_fej.csv: line 2"), std::string::npos) << e.what();
  }
}

TEST(ExactNumberTest, ShortestTextReadsBackExactly) {
  for (double v : {0.1, 1.0 / 3.0, 6.02214076e23, -2.5e-300, 0.0}) {
    const std::optional<double> back = ParseNumber(ExactNumber(v));
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(*back, v) << ExactNumber(v);
  }
  EXPECT_EQ(ExactNumber(0.1), "0.1");
  EXPECT_FALSE(ParseNumber("1.5x").has_value());
  EXPECT_FALSE(ParseNumber("").has_value());
}

}  // namespace
}  // namespace irslam::app
