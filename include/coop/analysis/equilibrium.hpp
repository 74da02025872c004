#pragma once
/// @file
/// The closed loop at rest: q̇ = 0 and q̈ = 0 at a constant reference, i.e. the controller's
/// torque balances gravity and the object's reaction (docs/model.md §2, friction vanishes at
/// rest):
///
///   r(q) = τ(t, q, 0) − g(q) − J(q)ᵀ h(q) = M(q) q̈(q, 0) = 0                            (E1)
///
/// For the joint-space scheme this is K_P (q̄ − q) = J(q)ᵀ h(q) (docs/model.md §9), the
/// internal-force bias; for the object-space schemes, whose relative proportional gains are
/// zero, (E1) holds only with the object at its rest shape, so h(q) = 0 (the recovery).
/// Solved by Newton's method on q̈(q, 0) with the Jacobian ∂q̈/∂q, the lower-left block of the
/// closed-loop linearization A (linearization.hpp) (docs/analysis.md §1).

#include <Eigen/Core>

#include "coop/analysis/linearization.hpp"
#include "coop/control/controller.hpp"
#include "coop/cooperative/system_model.hpp"

namespace coop {

struct EquilibriumOptions {
  int max_iterations = 50;
  double step_tolerance = 1e-13;  ///< converged when |Δq|∞ ≤ this [rad]
  LinearizationOptions linearization;
};

/// The wrenches `coop run` records (docs/model.md §8, docs/output.md), at one configuration.
struct ObjectWrenchReport {
  Vector3 h_r = Vector3::Zero();         ///< internal wrench ½(h_2s − h_1s), tension positive
  Vector3 h_a = Vector3::Zero();         ///< absolute wrench h_1s + h_2s
  Vector3 h_r_object = Vector3::Zero();  ///< h_r in the object frame (R(φ_o)ᵀ f_r, m_r)
};

struct Equilibrium {
  Eigen::VectorXd q;        ///< joint positions at rest, size nq
  Eigen::VectorXd tau;      ///< τ(t, q, 0)
  double residual = 0.0;    ///< |r(q)|∞ of (E1) at the solution [N·m]
  double step = 0.0;        ///< |Δq|∞ of the last Newton step [rad]
  int iterations = 0;
  bool converged = false;
  ObjectWrenchReport wrenches;  ///< zero without an elastic object
};

/// Newton's method on (E1) from q_start at the reference of time t.
/// @pre plant.finalize(); controller configured for the same arms.
Equilibrium solve_equilibrium(const SystemModel& plant, Controller& controller, double t,
                              const Eigen::VectorXd& q_start,
                              const EquilibriumOptions& options = {});

/// h_r, h_a and h_r in the object frame at q (docs/model.md §8): the contact wrenches moved to
/// the actual object centre, the plant's sticks. Zero unless two arms hold an elastic object.
ObjectWrenchReport object_wrench_report(const SystemModel& plant, SystemData& data,
                                        const Eigen::VectorXd& q);

/// r(q) of (E1), size nq, computed as M(q) q̈(q, 0).
Eigen::VectorXd equilibrium_residual(const SystemModel& plant, SystemData& data,
                                     Controller& controller, double t, const Eigen::VectorXd& q);

}  // namespace coop
