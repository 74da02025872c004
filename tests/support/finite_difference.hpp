#pragma once
// Central finite differences for tests: J_k = (f(x + h e_k) − f(x − h e_k)) / 2h.

#include <Eigen/Core>

namespace coop::test {

/// Jacobian of f: ℝⁿ → ℝᵐ at x by central differences with step h; f returns an Eigen vector.
template <typename F>
Eigen::MatrixXd central_difference(F&& f, const Eigen::VectorXd& x, double h) {
  Eigen::MatrixXd J;
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    Eigen::VectorXd xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    const Eigen::VectorXd d = (Eigen::VectorXd(f(xp)) - Eigen::VectorXd(f(xm))) / (2.0 * h);
    if (k == 0) J.resize(d.size(), x.size());
    J.col(k) = d;
  }
  return J;
}

/// Gradient of a scalar f: ℝⁿ → ℝ at x by central differences with step h.
template <typename F>
Eigen::VectorXd central_gradient(F&& f, const Eigen::VectorXd& x, double h) {
  Eigen::VectorXd g(x.size());
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    Eigen::VectorXd xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    g[k] = (f(xp) - f(xm)) / (2.0 * h);
  }
  return g;
}

}  // namespace coop::test
