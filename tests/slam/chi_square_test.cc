// Specifies slam/chi_square.h against tabulated chi-square values and SPEC §6's bands.
#include "slam/chi_square.h"

#include <cmath>

#include <gtest/gtest.h>

namespace irslam::slam {
namespace {

TEST(ChiSquareTest, QuantilesMatchTables) {
  EXPECT_NEAR(ChiSquareQuantile(0.99, 1), 6.6349, 1e-3);   // one-beam gate
  EXPECT_NEAR(ChiSquareQuantile(0.99, 2), 9.2103, 1e-3);   // two-beam gate
  EXPECT_NEAR(ChiSquareQuantile(0.999, 1), 10.828, 1e-3);  // oracle gate
  EXPECT_NEAR(ChiSquareQuantile(0.99, 10), 23.209, 1e-3);  // branch health, m = 10
  EXPECT_NEAR(ChiSquareQuantile(0.025, 150), 117.98, 0.01);
  EXPECT_NEAR(ChiSquareQuantile(0.975, 150), 185.80, 0.01);
  EXPECT_NEAR(ChiSquareQuantile(0.5, 2), 2.0 * std::log(2.0), 1e-9);  // χ²₂ is exponential
}

TEST(ChiSquareTest, QuantileInvertsTheCdf) {
  for (double dof : {1.0, 2.0, 3.0, 7.0, 150.0, 3000.0}) {
    for (double p : {0.001, 0.025, 0.3, 0.5, 0.975, 0.999}) {
      EXPECT_NEAR(ChiSquareCdf(ChiSquareQuantile(p, dof), dof), p, 1e-9) << dof << " " << p;
    }
  }
}

TEST(ChiSquareTest, AneesBandsForFiftyRunsMatchSpec) {
  const ChiSquareBand pose = AverageNeesBand(50, 3);
  EXPECT_NEAR(pose.lower, 2.36, 0.005);
  EXPECT_NEAR(pose.upper, 3.72, 0.005);
  const ChiSquareBand position = AverageNeesBand(50, 2);
  EXPECT_NEAR(position.lower, 1.48, 0.005);
  EXPECT_NEAR(position.upper, 2.59, 0.005);
  const ChiSquareBand heading = AverageNeesBand(50, 1);
  EXPECT_NEAR(heading.lower, 0.65, 0.005);
  EXPECT_NEAR(heading.upper, 1.43, 0.005);
  const ChiSquareBand nis = AverageNeesBand(1000, 1);  // time-averaged NIS of 1000 beams
  EXPECT_NEAR(nis.lower, 0.914, 0.0015);
  EXPECT_NEAR(nis.upper, 1.090, 0.0015);
}

TEST(ChiSquareTest, RejectsInvalidArguments) {
  EXPECT_THROW(ChiSquareQuantile(1.0, 3), std::invalid_argument);
  EXPECT_THROW(ChiSquareQuantile(0.5, 0), std::invalid_argument);
  EXPECT_THROW(AverageNeesBand(0, 3), std::invalid_argument);
}

}  // namespace
}  // namespace irslam::slam
