#pragma once
/// @file
/// Stability of zero-order-hold control (SimulationOptions::control_period, docs/scenario.md
/// "Sampled control"), from a linearization (linearization.hpp) (docs/analysis.md §4).
///
/// The controller is sampled every T and its torque held: τ(t) = τ(t_k, x_k) on [t_k, t_k + T).
/// With the plant linearized with the torque as input, ẋ = A_p x + B τ, and the controller as
/// the static map of the sampled state, τ_k = K x_k (frozen at the linearization's instant),
///
///   x_{k+1} = (Φ + Γ K) x_k,   Φ = e^{A_p T},   Γ = ∫₀ᵀ e^{A_p s} ds B                   (S1)
///
/// and the sampled-data loop is stable when the spectral radius ρ(Φ + Γ K) < 1. Φ and Γ come
/// from one matrix exponential [Van Loan 1978]: exp([A_p B; 0 0] T) = [Φ Γ; 0 I].
///
/// Gains: each scheme's torque is g(q) plus terms linear in (K_P, K_D) (docs/model.md §6), so
/// scaling both gains by s gives K(s) = K_g + s (K − K_g), K_g = ∂g/∂x the Jacobian of the
/// gravity compensation alone (the `gravity` controller).                                  (S2)

#include <Eigen/Core>

#include "coop/analysis/linearization.hpp"

namespace coop {

/// Φ and Γ of (S1).
struct ZeroOrderHold {
  double period = 0.0;
  Eigen::MatrixXd Phi;    ///< 2nq × 2nq
  Eigen::MatrixXd Gamma;  ///< 2nq × nq
};

/// Discretizes ẋ = A_p x + B τ for the hold period T > 0 (S1).
ZeroOrderHold discretize_zero_order_hold(const Eigen::MatrixXd& A_p, const Eigen::MatrixXd& B,
                                         double period);

/// ρ(Φ + Γ K) of (S1).
double spectral_radius(const ZeroOrderHold& zoh, const Eigen::MatrixXd& K);

/// K(s) of (S2).
Eigen::MatrixXd scaled_controller_jacobian(const Eigen::MatrixXd& K, const Eigen::MatrixXd& K_g,
                                           double scale);

struct PeriodSearchOptions {
  double min_period = 1e-7;     ///< smallest period tried [s]
  double max_period = 1.0;      ///< largest period tried [s]
  double scan_factor = 1.25;    ///< geometric scan from min_period
  double relative_tolerance = 1e-6;  ///< bisection of the bracket
};

/// The largest T such that ρ(Φ(T') + Γ(T') K) < 1 for all T' up to T, over several
/// linearizations at once (the minimum over them): a geometric scan from min_period, then
/// bisection of the first bracket. 0 when already unstable at min_period; +∞ when stable up to
/// max_period.
double largest_stable_period(const std::vector<const Linearization*>& points,
                             const std::vector<Eigen::MatrixXd>& K,
                             const PeriodSearchOptions& options = {});

/// The gain scale for a hold period T over several linearizations (K_g of each point, S2).
struct GainScaleForPeriod {
  double period = 0.0;
  double spectral_radius = 0.0;      ///< max over the points of ρ at scale 1
  double max_scale = 0.0;            ///< largest s ≤ 1 with ρ < 1 at every point (bisection)
  /// The suggested scale: 1 when the gains of scale 1 are stable at T, else max_scale / 2 (a
  /// gain margin of 2, 6 dB, to the stability boundary).
  double scale = 0.0;
  double spectral_radius_at_scale = 0.0;  ///< max ρ at `scale`
};

/// Finds max_scale by bisection on s ∈ (0, 1] (to a relative 10⁻⁹), and scale = max_scale/2,
/// or 1 when scale 1 is stable. max_scale = 0 when no s ∈ (0, 1] is found stable.
GainScaleForPeriod gain_scale_for_period(const std::vector<const Linearization*>& points,
                                         const std::vector<Eigen::MatrixXd>& K_g, double period);

}  // namespace coop
