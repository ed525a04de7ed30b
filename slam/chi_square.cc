#include "slam/chi_square.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace irslam::slam {

namespace {

// Series for P(a, x), x < a + 1 (Numerical Recipes §6.2).
double GammaSeries(double a, double x) {
  double sum = 1.0 / a, term = sum, ap = a;
  for (int n = 0; n < 10000; ++n) {
    ap += 1.0;
    term *= x / ap;
    sum += term;
    if (std::abs(term) < std::abs(sum) * 1e-16) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Continued fraction for Q(a, x) = 1 − P(a, x), x ≥ a + 1 (modified Lentz).
double GammaContinuedFraction(double a, double x) {
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 10000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

}  // namespace

double RegularizedGammaP(double a, double x) {
  if (x <= 0.0) return 0.0;
  return x < a + 1.0 ? GammaSeries(a, x) : 1.0 - GammaContinuedFraction(a, x);
}

double ChiSquareCdf(double x, double dof) { return RegularizedGammaP(0.5 * dof, 0.5 * x); }

double NormalQuantile(double p) {
  if (!(p > 0.0 && p < 1.0)) {
    throw std::invalid_argument("NormalQuantile: p must be in (0, 1), got " + std::to_string(p));
  }
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00, 2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  const double p_low = 0.02425;
  double z = 0.0;
  if (p < p_low) {
    const double q = std::sqrt(-2.0 * std::log(p));
    z = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - p_low) {
    const double q = p - 0.5, r = q * q;
    z = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log(1.0 - p));
    z = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  // One Newton step on Φ(z) − p.
  const double e = 0.5 * std::erfc(-z / std::sqrt(2.0)) - p;
  const double pdf = std::exp(-0.5 * z * z) / std::sqrt(2.0 * 3.14159265358979323846);
  return z - e / pdf;
}

double ChiSquareQuantile(double p, double dof) {
  if (!(p > 0.0 && p < 1.0) || !(dof > 0.0)) {
    throw std::invalid_argument("ChiSquareQuantile: expected p in (0, 1) and dof > 0, got p = " +
                                std::to_string(p) + ", dof = " + std::to_string(dof));
  }
  const double z = NormalQuantile(p);
  const double h = 2.0 / (9.0 * dof);
  double x = dof * std::pow(std::max(1.0 - h + z * std::sqrt(h), 0.05), 3.0);
  const double k = 0.5 * dof;
  for (int i = 0; i < 100; ++i) {
    const double f = ChiSquareCdf(x, dof) - p;
    // pdf of χ²_k at x: x^{k−1} e^{−x/2} / (2^k Γ(k)) with k = dof/2.
    const double pdf = std::exp((k - 1.0) * std::log(x) - 0.5 * x - k * std::log(2.0) -
                                std::lgamma(k));
    double step = f / pdf;
    if (x - step <= 0.0) step = 0.5 * x;  // stay positive
    x -= step;
    if (std::abs(step) < 1e-12 * std::max(1.0, x)) break;
  }
  return x;
}

ChiSquareBand AverageNeesBand(int runs, int dof, double confidence) {
  if (runs < 1 || dof < 1 || !(confidence > 0.0 && confidence < 1.0)) {
    throw std::invalid_argument("AverageNeesBand: expected runs ≥ 1, dof ≥ 1, confidence in (0, 1)");
  }
  const double total = static_cast<double>(runs) * dof;
  return {ChiSquareQuantile(0.5 * (1.0 - confidence), total) / runs,
          ChiSquareQuantile(0.5 * (1.0 + confidence), total) / runs};
}

}  // namespace irslam::slam
