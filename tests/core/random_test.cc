#include "core/random.h"

#include <gtest/gtest.h>

#include <cmath>

namespace irslam {
namespace {

TEST(RandomStreamTest, SameSeedAndNameGiveSameSequence) {
  RandomStream a(7, "sensor"), b(7, "sensor");
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.NextU64(), b.NextU64());
}

TEST(RandomStreamTest, ConsumersAreIndependentStreams) {
  RandomStream a(7, "sensor"), b(7, "controller"), c(8, "sensor");
  EXPECT_NE(a.NextU64(), b.NextU64());
  RandomStream a2(7, "sensor");
  EXPECT_NE(a2.NextU64(), c.NextU64());
}

// Mean 0 and σ 1 within a 4-sigma band of the sampling error for n = 200,000.
TEST(RandomStreamTest, GaussianHasUnitVarianceAndZeroMean) {
  RandomStream r(1, "gauss");
  const int n = 200000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double g = r.Gaussian();
    sum += g;
    sum2 += g * g;
  }
  const double mean = sum / n;
  const double var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 4.0 / std::sqrt(n));
  EXPECT_NEAR(var, 1.0, 4.0 * std::sqrt(2.0 / n));
}

}  // namespace
}  // namespace irslam
