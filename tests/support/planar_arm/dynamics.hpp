#pragma once
/// @file
/// coop 0.1's hand-written planar arm algorithms, kept out of the library as an independent
/// reference for the chain algorithms (tests, benchmarks).
/// Rigid-body dynamics of a planar revolute arm:
///   M(q) q̈ + c(q, q̇) + g(q) + D q̇ = τ − J(q)ᵀ h                         (docs/model.md §2)
/// with h the wrench the tip exerts on the environment (world frame).
///
/// rnea() is the recursive Newton–Euler algorithm written with planar vectors in the world frame;
/// compute_mass_matrix() is the composite-rigid-body algorithm with 3-D planar (Featherstone)
/// inertias about the world origin. A spatial arm instantiates the same two recursions with 6-D
/// motion and force vectors.

#include "planar_arm/arm_data.hpp"

namespace coop {

/// Inverse dynamics τ = M q̈ + c + g + Jᵀ h (no friction), gravity vector `gravity` (world).
/// @param[in] h_tip wrench (f_x, f_y, m) exerted by the tip on the environment
/// @return data.tau
/// @note Real-time safe. Calls forward_kinematics() internally.
const JointVector& rnea(const ArmModel& model, ArmData& data,
                        const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& dq,
                        const Eigen::Ref<const Eigen::VectorXd>& ddq, const Vector2& gravity,
                        const Vector3& h_tip = Vector3::Zero());

/// rnea() at the configuration of the last forward_kinematics() call (no kinematics recomputed).
/// @pre forward_kinematics(model, data, q) was called.
const JointVector& rnea_from_kinematics(const ArmModel& model, ArmData& data,
                                        const Eigen::Ref<const Eigen::VectorXd>& dq,
                                        const Eigen::Ref<const Eigen::VectorXd>& ddq,
                                        const Vector2& gravity,
                                        const Vector3& h_tip = Vector3::Zero());

/// g(q): joint torques balancing gravity,
///   g_k = −(Σ_{j≥k} m_j (c_j − o_k)) × g.
/// @return data.g
const JointVector& compute_gravity(const ArmModel& model, ArmData& data,
                                   const Eigen::Ref<const Eigen::VectorXd>& q,
                                   const Vector2& gravity);

/// compute_gravity() at the configuration of the last forward_kinematics() call.
/// @pre forward_kinematics(model, data, q) was called.
const JointVector& compute_gravity_from_kinematics(const ArmModel& model, ArmData& data,
                                                   const Vector2& gravity);

/// b = c(q, q̇) + g(q). @return data.b
const JointVector& compute_bias(const ArmModel& model, ArmData& data,
                                const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::VectorXd>& dq,
                                const Vector2& gravity);

/// Joint-space inertia M(q) by the composite-rigid-body algorithm:
///   M_ij = S_iᵀ I^c_{max(i,j)} S_j,  I^c_k = Σ_{j≥k} I_j,
/// with the joint motion subspace at the world origin S_k = (o_ky, −o_kx, 1) in (v_x, v_y, ω)
/// order and the planar inertia of body j about the origin
///   I_j = [m 0 −m c_y; 0 m m c_x; −m c_y m c_x I_c + m|c|²].
/// @pre forward_kinematics(model, data, q) was called.
/// @return data.M (symmetric positive definite)
const JointMatrix& compute_mass_matrix(const ArmModel& model, ArmData& data);

/// Forward dynamics q̈ = M⁻¹(τ − c − g − D q̇ − Jᵀ h).
/// @return data.ddq
/// @note Real-time safe. Fills data.x_tip, data.M and data.tau = c + g + Jᵀh as side results.
const JointVector& forward_dynamics(const ArmModel& model, ArmData& data,
                                    const Eigen::Ref<const Eigen::VectorXd>& q,
                                    const Eigen::Ref<const Eigen::VectorXd>& dq,
                                    const Eigen::Ref<const Eigen::VectorXd>& tau,
                                    const Vector2& gravity,
                                    const Vector3& h_tip = Vector3::Zero());

/// forward_dynamics() at the configuration of the last forward_kinematics() call.
/// @pre forward_kinematics(model, data, q) was called.
const JointVector& forward_dynamics_from_kinematics(const ArmModel& model, ArmData& data,
                                                    const Eigen::Ref<const Eigen::VectorXd>& dq,
                                                    const Eigen::Ref<const Eigen::VectorXd>& tau,
                                                    const Vector2& gravity,
                                                    const Vector3& h_tip = Vector3::Zero());

/// Kinetic energy ½ q̇ᵀ M q̇. @pre compute_mass_matrix() was called at q.
double kinetic_energy(const ArmData& data, const Eigen::Ref<const Eigen::VectorXd>& dq);

/// Gravitational potential energy −Σ m_k gᵀ c_k. @pre forward_kinematics() was called.
double potential_energy(const ArmModel& model, const ArmData& data, const Vector2& gravity);

/// The reference algorithms on the link description of a straight-link chain (to_arm_model()).
inline const JointVector& compute_gravity(const ChainModel<Planar>& chain, ArmData& data,
                                          const Eigen::Ref<const Eigen::VectorXd>& q,
                                          const Vector2& gravity) {
  return compute_gravity(to_arm_model(chain), data, q, gravity);
}
inline const JointVector& compute_gravity_from_kinematics(const ChainModel<Planar>& chain,
                                                          ArmData& data, const Vector2& gravity) {
  return compute_gravity_from_kinematics(to_arm_model(chain), data, gravity);
}
inline const JointMatrix& compute_mass_matrix(const ChainModel<Planar>& chain, ArmData& data) {
  return compute_mass_matrix(to_arm_model(chain), data);
}
inline double potential_energy(const ChainModel<Planar>& chain, const ArmData& data,
                               const Vector2& gravity) {
  return potential_energy(to_arm_model(chain), data, gravity);
}

}  // namespace coop
