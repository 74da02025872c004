#pragma once
/// @file
/// The simulated plant: the arms of a SystemModel (rigid links, viscous and Coulomb joint
/// friction) closed through its object (docs/model.md §2–§3), the system as it is. State
/// x = (q; q̇) stacked over the arms.

#include "coop/cooperative/system_model.hpp"

namespace coop {

/// Regularization speed of Coulomb friction: τ_c = −F_c tanh(q̇ / v_c) (docs/model.md §2).
inline constexpr double kCoulombSpeed = 1e-3;  ///< v_c [rad/s or m/s]

/// τ_f = D q̇ + F_c tanh(q̇ / v_c) of one arm's joints (viscous and regularized Coulomb friction).
/// @note Real-time safe.
JointVector joint_friction(const ChainModel<Planar>& arm,
                           const Eigen::Ref<const Eigen::VectorXd>& dq);

/// ẋ = f(x, τ): each arm's forward dynamics with the object's wrench at its tip,
///   M q̈ + c + g + D q̇ + F_c tanh(q̇/v_c) = τ − J_tipᵀ h           (docs/model.md §2)
/// @param[in] x size 2·nq; tau size nq; @param[out] dx size 2·nq
/// @pre model.finalize(). @note Real-time safe.
void plant_derivative(const SystemModel& model, SystemData& data,
                      const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& tau, Eigen::Ref<Eigen::VectorXd> dx);

/// Tip poses (data.x_tip) and the object's wrenches (data.wrenches) at x
/// (no dynamics). @note Real-time safe.
void plant_kinematics(const SystemModel& model, SystemData& data,
                      const Eigen::Ref<const Eigen::VectorXd>& x);

/// Total mechanical energy: kinetic + elastic (+ gravitational if include_gravity).
double plant_energy(const SystemModel& model, SystemData& data,
                    const Eigen::Ref<const Eigen::VectorXd>& x, bool include_gravity);

}  // namespace coop
