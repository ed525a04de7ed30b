// core/number_text.h against printf itself: the same bytes for every kind of double.
#include "core/number_text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace irslam {
namespace {

std::string Printf(const char* spec, int precision, double v) {
  char buf[512];
  std::snprintf(buf, sizeof buf, spec, precision, v);
  return buf;
}

std::vector<double> Doubles() {
  std::vector<double> v = {0.0, -0.0, 0.5, -0.5, 1.0, 0.0000005, 0.0000015, 0.0000025,
                           2.5e-7, 1e-300, -1e-320, 123456.7890125, 1e22, 1e300, -1e300,
                           std::numeric_limits<double>::max(), std::numeric_limits<double>::min(),
                           std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN(),
                           -std::numeric_limits<double>::quiet_NaN(), M_PI, -M_PI / 2};
  // Ties of decimal rounding (x.5 in the last place) and values from the runs' ranges.
  for (int i = 0; i < 2000; ++i) v.push_back(std::ldexp(static_cast<double>(i) + 0.5, -20));
  std::mt19937_64 rng(20261216);
  std::uniform_int_distribution<std::uint64_t> bits;
  std::uniform_real_distribution<double> pose(-20.0, 20.0), exponent(-12.0, 12.0);
  for (int i = 0; i < 20000; ++i) {
    v.push_back(pose(rng));
    v.push_back(std::pow(10.0, exponent(rng)) * (i % 2 ? 1 : -1));
    const std::uint64_t b = bits(rng);
    double d;
    std::memcpy(&d, &b, sizeof d);  // any bit pattern: huge, tiny, subnormal, NaN
    v.push_back(d);
  }
  return v;
}

TEST(NumberTextTest, FixedScientificAndGeneralAreThePrintfBytes) {
  int checked = 0;
  for (const double d : Doubles()) {
    for (const int precision : {0, 1, 6, 7, 9, 17}) {
      std::string f, e, g;
      AppendFixed(f, d, precision);
      AppendScientific(e, d, precision);
      AppendGeneral(g, d, precision);
      ASSERT_EQ(f, Printf("%.*f", precision, d)) << precision;
      ASSERT_EQ(e, Printf("%.*e", precision, d)) << precision;
      ASSERT_EQ(g, Printf("%.*g", precision, d)) << precision;
      ++checked;
    }
  }
  EXPECT_GT(checked, 300000);
}

TEST(NumberTextTest, AppendsToWhatIsThere) {
  std::string line = "t,";
  AppendFixed(line, 0.01, 6);
  line += ',';
  AppendScientific(line, 4e-4, 6);
  EXPECT_EQ(line, "t,0.010000,4.000000e-04");
}

}  // namespace
}  // namespace irslam
