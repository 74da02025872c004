#pragma once
/// @file
/// The hand-written planar arm algorithms of coop 0.1, kept as an independent reference for the
/// chain algorithms (arm/chain_algorithms.hpp) in tests and benchmarks: workspace of one arm.

#include <vector>

#include "coop/arm/arm_model.hpp"

namespace coop {

inline std::vector<ArmModel> to_arm_models(const std::vector<ChainModel<Planar>>& chains) {
  std::vector<ArmModel> out;
  for (const ChainModel<Planar>& c : chains) out.push_back(to_arm_model(c));
  return out;
}

/// Workspace of one arm, sized from its model. Every field names the function that writes it.
struct ArmData {
  explicit ArmData(const ArmModel& model);
  explicit ArmData(const ChainModel<Planar>& chain) : ArmData(to_arm_model(chain)) {}

  // --- forward_kinematics() ---
  Eigen::Matrix<double, 2, Eigen::Dynamic, 0, 2, kMaxJoints + 1> joint_positions;  ///< o_k, world
  JointVector link_angles;  ///< θ_k = base angle + Σ_{j≤k} q_j [rad]
  Eigen::Matrix<double, 2, Eigen::Dynamic, 0, 2, kMaxJoints> link_axes;  ///< (cos θ_k, sin θ_k)
  Vector3 x_tip;            ///< (p, φ) of the tip, world frame

  // --- compute_jacobian() ---
  PlanarJacobian J;  ///< 3 × nq geometric Jacobian of (p, φ), world frame

  // --- compute_mass_matrix() ---
  JointMatrix M;  ///< nq × nq joint-space inertia

  // --- rnea() and friends ---
  JointVector tau;  ///< rnea() output
  JointVector g;    ///< compute_gravity() output
  JointVector b;    ///< compute_bias() output: c(q, q̇) + g(q)

  // --- forward_dynamics() ---
  JointVector ddq;  ///< q̈
  JointMatrix L;  ///< Cholesky factor of M (lower triangle), M = L Lᵀ

  // --- internal scratch of rnea() / crba ---
  Eigen::Matrix<double, 2, Eigen::Dynamic, 0, 2, kMaxJoints + 1> a_joint;  ///< joint-origin accel
  Eigen::Matrix<double, 2, Eigen::Dynamic, 0, 2, kMaxJoints> a_com;        ///< CoM accel
  JointVector omega, alpha;  ///< link angular velocity and acceleration
};

}  // namespace coop
