// Central finite differences for checking analytic Jacobians in the slam tests.
#pragma once

#include <functional>

#include <Eigen/Core>

namespace irslam::slam::testing {

// ∂f/∂x at x by central differences with step h: (f(x + h e_i) − f(x − h e_i)) / 2h.
inline Eigen::MatrixXd NumericJacobian(
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x,
    double h = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  for (int i = 0; i < x.size(); ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    J.col(i) = (f(xp) - f(xm)) / (2.0 * h);
  }
  return J;
}

}  // namespace irslam::slam::testing
