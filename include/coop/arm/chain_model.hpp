#pragma once
/// @file
/// A serial kinematic chain of one-degree-of-freedom joints, in the plane or in space: the arm
/// model of coop 0.2 (Pinocchio's Model/Data split). The paper's planar 3R arm and a URDF arm
/// are two instances, ChainModel<Planar> and ChainModel<Spatial>.
///
/// Frames: the base frame B is placed in the world by `base`. Body k (k = 1 … n) carries the
/// frame of joint k; it is placed in body k−1's frame (the base for k = 1) by
/// X_{k−1,k}(q_k) = placement_k · X_J(q_k), where X_J is a rotation about `axis` (revolute)
/// or a translation along it (prismatic). The tip (end effector, contact point) is fixed in
/// body n by `tip`. Fixed joints do not appear: a loader merges them into the placements, the
/// bodies' inertias and the tip.

#include <limits>
#include <string>
#include <vector>

#include "coop/core/types.hpp"
#include "coop/spatial/inertia.hpp"

namespace coop {

enum class JointType {
  kRevolute,    ///< rotation about the axis, within [lower, upper]
  kContinuous,  ///< rotation about the axis, no position limit
  kPrismatic,   ///< translation along the axis
};

/// Position, velocity and effort limits; ±infinity when absent.
struct JointLimits {
  double lower = -std::numeric_limits<double>::infinity();    ///< [rad] or [m]
  double upper = std::numeric_limits<double>::infinity();     ///< [rad] or [m]
  double velocity = std::numeric_limits<double>::infinity();  ///< [rad/s] or [m/s]
  double effort = std::numeric_limits<double>::infinity();    ///< [N·m] or [N]
};

/// δ ≥ 0, how far q is beyond the position limits (0 within them) [rad or m].
inline double beyond_limits(const JointLimits& l, double q) {
  return q > l.upper ? q - l.upper : (q < l.lower ? l.lower - q : 0.0);
}

template <class S>
struct ChainJoint {
  std::string name;
  JointType type = JointType::kRevolute;
  Pose<S> placement;  ///< joint frame in the parent body's frame, at q = 0
  /// Unit axis in the joint frame. Spatial: a 3-vector. Planar: a revolute joint turns about z
  /// (the axis is ignored); a prismatic joint moves along this in-plane 2-vector.
  typename S::Vector axis = S::Vector::UnitX();
  JointLimits limits;
  double damping = 0.0;   ///< viscous friction d [N·m·s/rad] (plant only)
  double friction = 0.0;  ///< Coulomb friction level [N·m] (plant only)
};

template <class S>
struct ChainModel {
  std::string name;
  Pose<S> base;                       ///< X_WB, the base frame in the world
  std::vector<ChainJoint<S>> joints;  ///< base to tip, 1 ≤ size ≤ kMaxJoints
  std::vector<Inertia<S>> bodies;     ///< body k's inertia in its own frame (joint k's)
  Pose<S> tip;                        ///< the tip frame in the last body's frame

  int nq() const { return static_cast<int>(joints.size()); }

  /// Throws std::invalid_argument naming the joint or body when the model is not physical:
  /// no joints or more than kMaxJoints, bodies ≠ joints, non-unit axes, mass ≤ 0, a rotational
  /// inertia that is not symmetric positive semi-definite or violates the triangle inequality,
  /// negative damping or friction, lower > upper, non-positive velocity or effort limits,
  /// non-finite numbers.
  void validate() const;
};

/// Workspace of the chain algorithms, sized from the model. Every field names the function that
/// writes it.
template <class S>
struct ChainData {
  using MotionColumns = Eigen::Matrix<double, S::kDim, Eigen::Dynamic, 0, S::kDim, kMaxJoints>;

  explicit ChainData(const ChainModel<S>& model);

  // --- forward_kinematics() ---
  std::vector<Pose<S>> X_W;  ///< X_W[k]: body k's frame in the world, k = 0 (base) … n
  Pose<S> X_W_tip;           ///< the tip frame in the world
  /// S_W: column k is joint k's motion subspace as a twist in world coordinates, referred to
  /// the world origin (revolute: (o_k × a_k, a_k); prismatic: (a_k, 0)).
  MotionColumns S_W;

  // --- compute_tip_jacobian() ---
  MotionColumns J;  ///< tip Jacobian, world-aligned, referred to the tip origin, linear first

  // --- rnea() ---
  std::vector<typename S::Motion> V;  ///< body twists (world coordinates, at the origin)
  std::vector<typename S::Motion> A;  ///< body spatial accelerations (gravity as base accel.)
  std::vector<typename S::Motion> F;  ///< joint wrenches (world coordinates, at the origin)
  std::vector<Inertia<S>> I_W;        ///< body inertias in world coordinates
  JointVector tau;                    ///< rnea() output

  // --- compute_gravity(), compute_bias() ---
  JointVector g;  ///< g(q)
  JointVector b;  ///< c(q, q̇) + g(q)

  // --- crba() ---
  std::vector<Inertia<S>> I_composite;  ///< Σ_{j ≥ k} I_j, world coordinates
  JointMatrix M;                        ///< joint-space inertia

  // --- forward_dynamics() ---
  JointMatrix L;    ///< Cholesky factor of M, M = L Lᵀ (lower triangle)
  JointVector ddq;  ///< q̈
};

/// Gravity as a vector of the space (world frame).
template <class S>
using Gravity = typename S::Vector;

}  // namespace coop
