#pragma once
/// @file
/// The simulated plant: the arms of a SystemModelTpl<S> (rigid links, viscous and Coulomb joint
/// friction) closed through its object (docs/model.md §2–§3.1), the system as it is, in the
/// plane or in space. State x = (q; q̇) stacked over the arms, then, for a rigid object, its
/// pose (p_o, orientation) and body twist (SystemModelTpl::object_state_offset()).

#include "coop/cooperative/system_model.hpp"

namespace coop {

/// Regularization speed of Coulomb friction: τ_c = −F_c tanh(q̇ / v_c) (docs/model.md §2).
inline constexpr double kCoulombSpeed = 1e-3;  ///< v_c [rad/s or m/s]

/// τ_f = D q̇ + F_c tanh(q̇ / v_c) of one arm's joints (viscous and regularized Coulomb friction).
/// @note Real-time safe.
template <class S>
JointVector joint_friction(const ChainModel<S>& arm, const Eigen::Ref<const Eigen::VectorXd>& dq);

/// τ_stop of one arm's joints at the stops of its position limits (docs/model.md §2.1), zero
/// inside the limits: with δ = q − upper (or lower − q) > 0, τ_stop = −max(0, k δ (1 + c q̇))
/// at an upper limit and +max(0, k δ (1 − c q̇)) at a lower one. Zero when stops are disabled.
/// @note Real-time safe.
template <class S>
JointVector joint_stop_torque(const ChainModel<S>& arm, const JointStops& stops,
                              const Eigen::Ref<const Eigen::VectorXd>& q,
                              const Eigen::Ref<const Eigen::VectorXd>& dq);

/// ½ k Σ δ² of one arm's joints beyond their limits: the stops' stored energy [J].
template <class S>
double joint_stop_energy(const ChainModel<S>& arm, const JointStops& stops,
                         const Eigen::Ref<const Eigen::VectorXd>& q);

/// ẋ = f(x, τ): each arm's forward dynamics with the object's wrench at its tip,
///   M q̈ + c + g + D q̇ + F_c tanh(q̇/v_c) = τ + τ_stop − J_tipᵀ h   (docs/model.md §2, §2.1)
/// Planar arms by CRBA + Cholesky (forward_dynamics()), spatial arms by the articulated-body
/// algorithm (forward_dynamics_aba(), faster from about four joints on, docs/performance.md).
/// The rigid object (§3.2): ċ_O from its body twist, M_O V̇_O = F_O − V_O ×_f (M_O V_O).
/// @param[in] x, @param[out] dx size model.state_size(); tau size nq
/// @pre model.finalize(). @note Real-time safe.
template <class S>
void plant_derivative(const SystemModelTpl<S>& model, SystemDataTpl<S>& data,
                      const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& tau, Eigen::Ref<Eigen::VectorXd> dx);

/// ẋ from the kinematics and wrenches that data holds for x: plant_derivative() without its
/// plant_kinematics(). @pre data holds plant_kinematics(model, data, x), and nothing has
/// changed it since (the dynamics read it and leave it as it is). @note Real-time safe.
template <class S>
void plant_dynamics(const SystemModelTpl<S>& model, SystemDataTpl<S>& data,
                    const Eigen::Ref<const Eigen::VectorXd>& x,
                    const Eigen::Ref<const Eigen::VectorXd>& tau, Eigen::Ref<Eigen::VectorXd> dx);

/// Tip poses and the hands' wrenches on the object (data.hand_wrenches; the elastic object's
/// also in data.wrenches; the rigid object's pose, twist and total wrench in data.X_WO, V_O,
/// F_O) at x (no dynamics).
/// @note Real-time safe.
template <class S>
void plant_kinematics(const SystemModelTpl<S>& model, SystemDataTpl<S>& data,
                      const Eigen::Ref<const Eigen::VectorXd>& x);

/// plant_kinematics() from the tip kinematics that data holds for x's joints: the hands' wrenches
/// alone. @pre data holds compute_tip_kinematics(model, data, x.head(model.nq())).
/// @note Real-time safe.
template <class S>
void plant_wrenches(const SystemModelTpl<S>& model, SystemDataTpl<S>& data,
                    const Eigen::Ref<const Eigen::VectorXd>& x);

/// Total mechanical energy: kinetic (arms and rigid object) + elastic (object or grasp springs)
/// (+ gravitational if include_gravity).
template <class S>
double plant_energy(const SystemModelTpl<S>& model, SystemDataTpl<S>& data,
                    const Eigen::Ref<const Eigen::VectorXd>& x, bool include_gravity);

}  // namespace coop
