#pragma once
/// @file
/// coop 0.1's hand-written planar arm algorithms, kept out of the library as an independent
/// reference for the chain algorithms (tests, benchmarks).
/// Forward kinematics and geometric Jacobian of a planar revolute arm.

#include "planar_arm/arm_data.hpp"

namespace coop {

/// Joint positions o_k, link angles θ_k and tip pose x = (p, φ), all in the world frame:
///   θ_k = θ_base + Σ_{j≤k} q_j,   o_{k+1} = o_k + ℓ_k (cos θ_k, sin θ_k),   p = o_{n+1}, φ = θ_n.
/// docs/model.md §1: angles are not wrapped.
/// @param[in] q joint angles, size nq [rad]
/// @return data.x_tip
/// @note Real-time safe: no allocation, no throw.
const Vector3& forward_kinematics(const ArmModel& model, ArmData& data,
                                  const Eigen::Ref<const Eigen::VectorXd>& q);

/// Geometric Jacobian of the tip pose, J = ∂(p, φ)/∂q, columns
///   J_k = (−(p_y − o_ky), p_x − o_kx, 1).
/// @pre forward_kinematics(model, data, q) was called with the same q.
/// @return data.J (3 × nq)
/// @note Real-time safe.
const PlanarJacobian& compute_jacobian(const ArmModel& model, ArmData& data);

/// Location of a point fixed in the hand frame at offset s (hand frame), with the hand angle:
///   x_s = (p + R(φ) s, φ).
/// @pre forward_kinematics() was called.
Vector3 hand_point_pose(const ArmData& data, const Vector2& s);

/// Jacobian of hand_point_pose(): J_s = [J_p + R'(φ) s J_φ ; J_φ] (docs/model.md §4).
/// @pre compute_jacobian() was called.
/// @param[out] J_s 3 × nq
void hand_point_jacobian(const ArmData& data, const Vector2& s, PlanarJacobian& J_s);

/// The reference algorithms on the link description of a straight-link chain (to_arm_model()).
inline const Vector3& forward_kinematics(const ChainModel<Planar>& chain, ArmData& data,
                                         const Eigen::Ref<const Eigen::VectorXd>& q) {
  return forward_kinematics(to_arm_model(chain), data, q);
}
inline const PlanarJacobian& compute_jacobian(const ChainModel<Planar>& chain, ArmData& data) {
  return compute_jacobian(to_arm_model(chain), data);
}

}  // namespace coop
