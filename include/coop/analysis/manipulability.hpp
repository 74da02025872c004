#pragma once
/// @file
/// Manipulability of two arms holding one object, in object space, after
/// [Chiacchio et al. 1991] (the paper's ref. [10]) (docs/analysis.md §5).
///
/// The task Jacobian of Eqs. (10)–(14) (task_jacobian()) splits into the absolute rows
/// J_a = ∂(p_a, φ_a)/∂q and the relative rows J_r = ∂(p_r, φ_r1, φ_r2)/∂q. A tight grasp keeps
/// the relative variables constant, so the joint velocities that move the object are
/// q̇ = N z, N an orthonormal basis of ker J_r. The object's velocity is then v_a = J_c z with
///
///   J_c = J_a N   (3 × (nq − 3))                                                        (M1)
///
/// and the unit ball |q̇| ≤ 1 maps to the velocity ellipsoid {J_c z : |z| ≤ 1}: semi-axes σ_k u_k
/// (the SVD J_c = Σ σ_k u_k v_kᵀ). Its kineto-static dual, the object wrenches h_a whose joint
/// torques τ = J_cᵀ h_a have |τ| ≤ 1, is the force ellipsoid h_aᵀ J_c J_cᵀ h_a ≤ 1: the same axes,
/// semi-axes 1/σ_k. The units are mixed (m/s and rad/s, N and N·m), so σ_min and the condition
/// number σ_max/σ_min depend on the length unit (metres here).
///
/// For drawing in the plane of motion, the position block E = [J_c J_cᵀ]_{xy} (2 × 2): the
/// projection of the velocity ellipsoid onto (ṗ_x, ṗ_y) is {v : vᵀ E⁻¹ v ≤ 1} (semi-axes
/// √eig E) and the section of the force ellipsoid by m = 0 is {f : fᵀ E f ≤ 1} (semi-axes
/// 1/√eig E), both along the eigenvectors of E.

#include <Eigen/Core>

#include "coop/cooperative/system_model.hpp"

namespace coop {

/// An ellipse in the plane: semi-axes a ≥ b along the angle of the major axis.
struct Ellipse {
  double major = 0.0;  ///< a
  double minor = 0.0;  ///< b
  double angle = 0.0;  ///< of the major axis, from the x axis, in (−π/2, π/2] [rad]
};

struct Manipulability {
  Vector2 p_a = Vector2::Zero();      ///< absolute position Eq. (10) [m]
  Vector3 singular_values = Vector3::Zero();  ///< σ_1 ≥ σ_2 ≥ σ_3 of J_c (M1)
  Matrix3 axes = Matrix3::Zero();     ///< u_1, u_2, u_3 as columns (object space (p_x, p_y, φ))
  double sigma_min = 0.0;             ///< σ_3 of J_c
  double condition = 0.0;             ///< σ_1 / σ_3 of J_c (+∞ at a singularity)
  double volume = 0.0;                ///< σ_1 σ_2 σ_3 = √det(J_c J_cᵀ)
  double task_sigma_min = 0.0;        ///< σ_min of the whole 6 × nq task Jacobian
  double task_condition = 0.0;        ///< its σ_max / σ_min
  Ellipse velocity;                   ///< position part of the velocity ellipsoid [m/s]
  Ellipse force;                      ///< m = 0 section of the force ellipsoid [N]
};

/// Manipulability at the joint positions q (size model.nq()), for two arms.
/// @throws std::invalid_argument unless model has two arms and nq ≥ 4.
Manipulability compute_manipulability(const SystemModel& model, SystemData& data,
                                      const Eigen::VectorXd& q);

}  // namespace coop
