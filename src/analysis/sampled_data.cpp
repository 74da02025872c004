#include "coop/analysis/sampled_data.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

namespace coop {

ZeroOrderHold discretize_zero_order_hold(const Eigen::MatrixXd& A_p, const Eigen::MatrixXd& B,
                                         double period) {
  if (!(period > 0.0)) throw std::invalid_argument("discretize_zero_order_hold: period must be > 0");
  const Eigen::Index n = A_p.rows();
  const Eigen::Index m = B.cols();
  // (S1) [Van Loan 1978]: exp([A_p B; 0 0] T) = [Φ Γ; 0 I]
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = A_p * period;
  M.topRightCorner(n, m) = B * period;
  const Eigen::MatrixXd E = M.exp();
  ZeroOrderHold zoh;
  zoh.period = period;
  zoh.Phi = E.topLeftCorner(n, n);
  zoh.Gamma = E.topRightCorner(n, m);
  return zoh;
}

double spectral_radius(const ZeroOrderHold& zoh, const Eigen::MatrixXd& K) {
  // (S1): ρ(Φ + Γ K)
  const Eigen::MatrixXd F = zoh.Phi + zoh.Gamma * K;
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(F, false);
  return solver.eigenvalues().cwiseAbs().maxCoeff();
}

Eigen::MatrixXd scaled_controller_jacobian(const Eigen::MatrixXd& K, const Eigen::MatrixXd& K_g,
                                           double scale) {
  // (S2): K(s) = K_g + s (K − K_g)
  return K_g + scale * (K - K_g);
}

namespace {

double worst_radius(const std::vector<const Linearization*>& points,
                    const std::vector<Eigen::MatrixXd>& K, double period) {
  double rho = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const ZeroOrderHold zoh = discretize_zero_order_hold(points[i]->A_p, points[i]->B, period);
    const double r = spectral_radius(zoh, K[i]);
    rho = std::isfinite(r) ? std::max(rho, r) : std::numeric_limits<double>::infinity();
  }
  return rho;
}

}  // namespace

double largest_stable_period(const std::vector<const Linearization*>& points,
                             const std::vector<Eigen::MatrixXd>& K,
                             const PeriodSearchOptions& options) {
  double lo = options.min_period;
  if (!(worst_radius(points, K, lo) < 1.0)) return 0.0;
  double hi = 0.0;
  for (double T = lo * options.scan_factor; T <= options.max_period; T *= options.scan_factor) {
    if (!(worst_radius(points, K, T) < 1.0)) {
      hi = T;
      break;
    }
    lo = T;
  }
  if (hi == 0.0) return std::numeric_limits<double>::infinity();
  while (hi - lo > options.relative_tolerance * hi) {
    const double mid = 0.5 * (lo + hi);
    (worst_radius(points, K, mid) < 1.0 ? lo : hi) = mid;
  }
  return lo;
}

GainScaleForPeriod gain_scale_for_period(const std::vector<const Linearization*>& points,
                                         const std::vector<Eigen::MatrixXd>& K_g, double period) {
  std::vector<ZeroOrderHold> holds;
  for (const Linearization* p : points) {
    holds.push_back(discretize_zero_order_hold(p->A_p, p->B, period));
  }
  auto radius = [&](double s) {
    double rho = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double r =
          spectral_radius(holds[i], scaled_controller_jacobian(points[i]->K, K_g[i], s));
      rho = std::isfinite(r) ? std::max(rho, r) : std::numeric_limits<double>::infinity();
    }
    return rho;
  };
  GainScaleForPeriod out;
  out.period = period;
  out.spectral_radius = radius(1.0);
  if (out.spectral_radius < 1.0) {
    out.max_scale = 1.0;
  } else {
    double lo = 0.0;
    double hi = 1.0;
    while (hi - lo > 1e-9 * hi) {
      const double mid = 0.5 * (lo + hi);
      (radius(mid) < 1.0 ? lo : hi) = mid;
    }
    out.max_scale = lo;
  }
  out.scale = out.max_scale < 1.0 ? 0.5 * out.max_scale : 1.0;
  out.spectral_radius_at_scale = out.scale > 0.0 ? radius(out.scale) : out.spectral_radius;
  return out;
}

}  // namespace coop
