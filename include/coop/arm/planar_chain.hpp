#pragma once
/// @file
/// What the paper's planar layer reads off a ChainModel<Planar>: the tip pose as (p, φ) with an
/// unwrapped angle, the straight-link geometry the 3R closed form needs, the reach, and the
/// conversion of a spatial chain that moves in the x–y plane (a URDF of the paper's arm).

#include <optional>
#include <string>

#include "coop/arm/chain_model.hpp"

namespace coop {

/// θ_0: the constant part of the tip angle, the sum of the angles of the base, of every joint
/// placement and of the tip, so that φ_tip = θ_0 + Σ_{revolute k} q_k (docs/model.md §1).
double tip_angle_offset(const ChainModel<Planar>& model);

/// The tip pose x = (p, φ) after forward_kinematics(model, data, q): p from data.X_W_tip,
/// φ = θ_0 + Σ_{revolute k} q_k (not wrapped). @note Real-time safe.
Vector3 tip_pose(const ChainModel<Planar>& model, const ChainData<Planar>& data,
                 double theta_0, const Eigen::Ref<const Eigen::VectorXd>& q);

/// A planar chain of revolute joints with straight links (the paper's arms, docs/model.md §2):
/// joint k+1 sits at (ℓ_k, 0) in body k, the tip at (ℓ_n, 0), with no rotation in between.
struct StraightLinks {
  Vector3 base = Vector3::Zero();  ///< (x, y, θ_b) of joint 1's frame at q = 0
  JointVector lengths;             ///< ℓ_1 … ℓ_n [m]
};

/// The straight-link geometry of `model`, or nothing when it has a prismatic joint, a rotated
/// placement or tip, or an offset across a link.
std::optional<StraightLinks> straight_links(const ChainModel<Planar>& model);

/// Σ of the distances between successive joint origins and from the last joint to the tip: the
/// largest distance from joint 1 that a revolute chain can reach.
template <class S>
double chain_reach(const ChainModel<S>& model);

/// Joint 1's origin in the world frame, base · placement_1: the point chain_reach() is measured
/// from (fixed whatever q).
template <class S>
typename S::Vector chain_reach_origin(const ChainModel<S>& model);

/// The planar chain of a spatial one that moves in the world's x–y plane: every joint revolute
/// about the world z axis (or prismatic in the plane), every frame's z axis along the world z at
/// q = 0. Positions are projected on the plane and inertias reduced to their z components, so the
/// planar dynamics equal the spatial ones for motions in the plane.
/// @throws std::invalid_argument naming the first joint or frame that leaves the plane.
ChainModel<Planar> to_planar(const ChainModel<Spatial>& model);

}  // namespace coop
