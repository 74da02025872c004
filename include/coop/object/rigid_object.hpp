#pragma once
/// @file
/// The rigid object with mass held by N hands through compliant grasps (docs/model.md §3.2), in
/// the plane or in space, and the coordinates of its state.
///
/// Grasp i is a 6-D (planar: 3-D) spring–damper between arm i's contact (tip) frame X_i and its
/// grasp frame on the object G_i = X_WO X_OG,i. The spring is the elastic object of §3.1 with
/// rest pose the identity (its energy depends on X_i⁻¹ G_i only, its wrenches are the exact
/// gradient); the damper acts on the relative twist. The object's own state is its pose X_WO
/// and its body twist V_O = (v, ω) in the object frame at the object origin (Pinocchio's local
/// convention).

#include <vector>

#include "coop/object/elastic_object.hpp"
#include "coop/spatial/inertia.hpp"

namespace coop {

template <class S>
struct RigidObjectModelTpl {
  /// m, centre of mass and rotational inertia about the centre of mass, in the object frame.
  Inertia<S> inertia;
  /// X_OG,i: where arm i's contact frame sits on the object when grasp i is at rest, in the
  /// object frame; one per arm.
  std::vector<Pose<S>> grasps;
  /// K = diag(k_linear; k_angular) of every grasp spring, in its frame (midway between the
  /// contact frame and the grasp frame, §3.1) [N/m …, N·m/rad …].
  typename S::Motion grasp_stiffness = S::Motion::Zero();
  /// D = diag(d_linear; d_angular) of every grasp damper, in the grasp frame G_i [N·s/m …].
  typename S::Motion grasp_damping = S::Motion::Zero();

  // --- derived by finalize() ---
  typename S::MotionMatrix M_O;      ///< the body's inertia matrix at the object origin
  typename S::MotionMatrix M_O_inv;  ///< its inverse
  /// The spring of one grasp: ElasticObjectModelTpl with stiffness K and rest pose I.
  ElasticObjectModelTpl<S> grasp_spring;

  /// Validates for n_arms hands and computes the derived fields. Throws std::invalid_argument
  /// unless mass > 0, the centre of mass is finite, the rotational inertia is symmetric positive
  /// definite and (in space) satisfies the triangle inequalities of its principal moments,
  /// there is one rigid grasp frame per arm, and stiffness and damping are finite and ≥ 0.
  void finalize(int n_arms);
};

using RigidObjectModel = RigidObjectModelTpl<Planar>;
using SpatialRigidObjectModel = RigidObjectModelTpl<Spatial>;

/// Number of coordinates of an object pose in the state vector: planar (x, y, φ) = 3; spatial
/// (p, unit quaternion w, x, y, z) = 7.
template <class S>
inline constexpr int kPoseCoordinates = S::kLinear + (S::kAngular == 1 ? 1 : 4);

/// The pose of coordinates c (kPoseCoordinates<S> entries); the quaternion is normalized.
/// @note Real-time safe.
template <class S>
Pose<S> pose_from_coordinates(const Eigen::Ref<const Eigen::VectorXd>& c);

/// The coordinates of X (the quaternion with w ≥ 0). @note Real-time safe.
template <class S>
void pose_to_coordinates(const Pose<S>& X, Eigen::Ref<Eigen::VectorXd> c);

/// ċ for body twist V (object frame): ṗ = R v; planar φ̇ = ω; spatial q̇ = ½ q ⊗ (0, ω), with q
/// as stored (the flow keeps |q|). R is the rotation of c (pose_from_coordinates()), which the
/// caller has already. @note Real-time safe.
template <class S>
void pose_coordinates_rate(const Eigen::Ref<const Eigen::VectorXd>& c,
                           const typename S::Rotation& R, const typename S::Motion& V,
                           Eigen::Ref<Eigen::VectorXd> dc);

/// The wrench hand i exerts on the object through its grasp, world-aligned at the contact
/// origin p_i, and the spring's energy (docs/model.md §3.2):
///   h_i = ∂V_i/∂X_i − D_W (V_G − V_X),  D_W = diag(R_G D_lin R_Gᵀ, R_G D_ang R_Gᵀ),
/// V_X the contact frame's twist and V_G the grasp point's, both world-aligned at p_i.
/// @note Real-time safe.
template <class S>
typename S::Motion grasp_wrench(const RigidObjectModelTpl<S>& model, const Pose<S>& X_contact,
                                const typename S::Motion& V_contact, const Pose<S>& X_grasp,
                                const typename S::Motion& V_grasp, double& energy);

/// V̇_O of the free body (Newton–Euler in the object frame):
///   M_O V̇_O = F_O − V_O ×_f (M_O V_O),
/// F_O the total wrench on the object (gravity included), object frame, at the object origin.
/// @note Real-time safe.
template <class S>
typename S::Motion rigid_body_acceleration(const RigidObjectModelTpl<S>& model,
                                           const typename S::Motion& V_O,
                                           const typename S::Motion& F_O);

}  // namespace coop
