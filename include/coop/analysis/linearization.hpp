#pragma once
/// @file
/// Linearization of the closed loop ẋ = f(t, x) = f_p(x, τ(t, x)) that the simulator integrates
/// (plant_derivative() driven by Controller::update(), docs/model.md §2, §6), x = (q; q̇):
///
///   A_p = ∂f_p/∂x |_τ      B = ∂f_p/∂τ      K = ∂τ/∂x      A = ∂f/∂x = A_p + B K     (L1)
///
/// (docs/analysis.md §2). The plant and the controllers have no analytic derivatives, so each
/// Jacobian is a central difference, column j with the step δ_j = δ · max(1, |x_j|):
/// truncation error O(δ²), round-off O(ε/δ); with the default δ = 10⁻⁶ the measured relative
/// error of A on a system with a known Jacobian is below 10⁻⁷ (tests/analysis/test_linearization.cpp).
/// The plant is affine in τ, so B is exact up to round-off for any step.

#include <Eigen/Core>

#include "coop/control/controller.hpp"
#include "coop/cooperative/system_model.hpp"

namespace coop {

struct LinearizationOptions {
  double relative_step = 1e-6;  ///< δ of the central differences
};

/// The Jacobians (L1) at one operating point.
struct Linearization {
  double t = 0.0;       ///< instant [s]
  Eigen::VectorXd x;    ///< operating point (q; q̇), size 2·nq
  Eigen::VectorXd tau;  ///< τ(t, x), size nq
  Eigen::MatrixXd A;    ///< closed loop ∂f/∂x, 2nq × 2nq
  Eigen::MatrixXd A_p;  ///< plant ∂f_p/∂x at constant τ, 2nq × 2nq
  Eigen::MatrixXd B;    ///< plant ∂f_p/∂τ, 2nq × nq
  Eigen::MatrixXd K;    ///< controller ∂τ/∂x, nq × 2nq
};

/// Jacobians (L1) of the closed loop of `plant` and `controller` at (t, x).
/// @param[in] x size 2·plant.nq()
/// @pre plant.finalize(); controller configured for the same arms.
/// @throws std::invalid_argument on a wrong size.
Linearization linearize(const SystemModel& plant, Controller& controller, double t,
                        const Eigen::VectorXd& x, const LinearizationOptions& options = {});

/// ∂τ/∂x of `controller` alone at (t, x), by the same central differences (nq × 2nq).
Eigen::MatrixXd controller_jacobian(Controller& controller, int nq, double t,
                                    const Eigen::VectorXd& x,
                                    const LinearizationOptions& options = {});

/// ẋ = f(t, x) of the closed loop, as Simulator evaluates it with continuous control.
Eigen::VectorXd closed_loop_derivative(const SystemModel& plant, SystemData& data,
                                       Controller& controller, double t,
                                       const Eigen::VectorXd& x);

}  // namespace coop
