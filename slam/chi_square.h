// Chi-square distribution helpers for consistency checks: CDF, inverse CDF, and the
// two-sided band that an average of N independent χ²_d NEES values should fall in.
//
//   P(χ²_k ≤ x) = P(k/2, x/2)   (regularised lower incomplete gamma)
//   quantile: Wilson–Hilferty start x₀ = k (1 − 2/(9k) + z √(2/(9k)))³, then Newton on the CDF.
//   ANEES band of N runs, d DOF, confidence c: [q((1−c)/2; dN)/N, q((1+c)/2; dN)/N]
//   (for N = 50, d = 3, c = 0.95: [2.36, 3.72]).
#pragma once

namespace irslam::slam {

// Regularised lower incomplete gamma P(a, x), a > 0, x ≥ 0.
double RegularizedGammaP(double a, double x);
double ChiSquareCdf(double x, double dof);
// Inverse CDF; p in (0, 1), dof > 0. Throws std::invalid_argument outside.
double ChiSquareQuantile(double p, double dof);
// Standard normal quantile (Acklam's rational approximation refined by one Newton step).
double NormalQuantile(double p);

struct ChiSquareBand {
  double lower{0.0};
  double upper{0.0};
  bool Contains(double v) const { return v >= lower && v <= upper; }
};

// Band of the average of `runs` independent χ²_dof values.
ChiSquareBand AverageNeesBand(int runs, int dof, double confidence = 0.95);

}  // namespace irslam::slam
