#pragma once
/// @file
/// The massless elastic object held by two hands (docs/model.md §3, §3.1), and the "none"
/// object.
///
/// Rest geometry: contact 2 relative to contact 1 in the object frame, r̃ = (L, 0), θ̃ = π.
/// With the symmetric object orientation φ_o = ½(φ_1 + φ_2 − θ̃):
///   e   = R(φ_o) r̃ − (p_2 − p_1)        (positive along the axis = compressed)
///   e_φ = θ̃ − (φ_2 − φ_1)
///   V   = ½ k_p |e|² + ½ k_φ e_φ²
/// with φ_2 replaced by the 2π-equivalent angle within π of φ_1 + θ̃ (so e_φ ∈ [−π, π]): the
/// object is a function of the physical hand poses, φ_i + 2π being the same hand. Near the rest
/// shape no shift is needed and the formulas are evaluated as written (docs/model.md §10).
/// and the wrenches the hands exert on the object are h_i = ∂V/∂x_i:
///   f_1 =  k_p e,   m_1 =  k_φ e_φ + ½ k_p eᵀ R'(φ_o) r̃
///   f_2 = −k_p e,   m_2 = −k_φ e_φ + ½ k_p eᵀ R'(φ_o) r̃
/// Deviation from Eq. (5) of [Chiacchio et al. 1992], per docs/model.md §3:
/// the shared lever-arm moment ½ k_p eᵀ R' r̃ = ½ (p_2 − p_1) × f_1, which Eq. (5) omits, is kept
/// so that the massless object is in moment balance and the plant is conservative.

#include <optional>

#include "coop/core/types.hpp"
#include "coop/spatial/pose.hpp"

namespace coop {

/// Which object the arms hold: none, the massless elastic object of two contacts (§3, §3.1), or
/// the rigid body with mass held through compliant grasps (§3.2, rigid_object.hpp).
enum class ObjectType { kNone, kElastic, kRigid };

/// The elastic object of two contacts, in the plane (the paper's, docs/model.md §3) or in space
/// (§3.1). At rest, contact 2 sits in contact 1's frame at X̃_12 = rest_pose() = (R_z(θ̃), L e_x):
/// L along contact 1's x axis, turned by θ̃ about its z axis (the hands face each other for
/// θ̃ = π).
template <class S>
struct ElasticObjectModelTpl {
  ObjectType type = ObjectType::kElastic;
  /// K = diag(k_linear; k_angular) in the object frame, linear first [N/m …, N·m/rad …];
  /// planar (k_x, k_y, k_φ).
  typename S::Motion stiffness = S::Motion::Zero();
  double length = 0.0;     ///< L, rest distance between the contacts [m]
  double rest_angle = kPi; ///< θ̃ [rad]
  /// X̃_12, contact 2 in contact 1's frame at rest, when it is not (R_z(θ̃), L e_x): grasps
  /// of any geometry. L stays the object's length (the default sticks, §4).
  std::optional<Pose<S>> rest;

  /// X̃_12: `rest`, else (R_z(θ̃), L e_x).
  Pose<S> rest_pose() const;

  /// Throws std::invalid_argument unless stiffness ≥ 0, length > 0 and `rest` is a finite rigid
  /// transform (for kElastic; nothing to check otherwise).
  void validate() const;
};

using ElasticObjectModel = ElasticObjectModelTpl<Planar>;
using SpatialElasticObjectModel = ElasticObjectModelTpl<Spatial>;

/// Contact wrenches of the two hands on the object and the elastic energy.
template <class S>
struct ObjectWrenchesTpl {
  /// wrench hand 1 exerts on the object at contact 1 (world-aligned, at the contact origin)
  typename S::Motion h_1 = S::Motion::Zero();
  /// wrench hand 2 exerts on the object at contact 2 (world-aligned, at the contact origin)
  typename S::Motion h_2 = S::Motion::Zero();
  double energy = 0.0;  ///< V [J]
};

using ObjectWrenches = ObjectWrenchesTpl<Planar>;

/// h_i = ∂V/∂X_i of the object between contact frames X_1, X_2 (world), written once on SE(n)
/// (docs/model.md §3.1). V depends on the relative pose X_12 = X_1⁻¹ X_2 = (R, p) only:
///   θ = log(R R̃ᵀ),  R_h = exp(½ θ)  (the object frame in contact 1's: halfway),
///   e_p = p̃ − R_hᵀ p,  V = ½ e_pᵀ K_p e_p + ½ θᵀ K_R θ,
/// and, with g = R_h K_p e_p (contact-1 coordinates) and the left Jacobian J_l of SO(3),
///   f_2 = −R_1 g,  m_2 = R_1 J_l(θ)⁻ᵀ (½ J_l(½θ)ᵀ (p × g) + K_R θ),
///   f_1 = −f_2,    m_1 = −m_2 − (p_2 − p_1) × f_2  (the massless object is in balance).
/// In the plane J_l = 1 and this is compute_object_wrenches() (§3) to round-off, with the
/// relative angle wrapped to (−π, π]; in space |θ| < π (the log is discontinuous at π).
/// Zero for ObjectType::kNone. @note Real-time safe.
template <class S>
ObjectWrenchesTpl<S> elastic_wrenches(const ElasticObjectModelTpl<S>& model, const Pose<S>& X_1,
                                      const Pose<S>& X_2);

/// Orientation of the object frame for contact poses x_1, x_2 (world):
///   φ_o = ½(φ_1 + φ_2 − θ̃),  φ_2 taken within π of φ_1 + θ̃ (as in compute_object_wrenches()).
/// Its x axis points from contact 1 to contact 2 at rest. @note Real-time safe.
double object_orientation(const ElasticObjectModel& model, const Vector3& x_1, const Vector3& x_2);

/// h_i = ∂V/∂x_i for contact poses x_1, x_2 (world). Zero for ObjectType::kNone.
/// Computed in the object frame, e_o = R(φ_o)ᵀ e = r̃ − R(φ_o)ᵀ (p_2 − p_1), with
///   V = ½ e_oᵀ diag(k_x, k_y) e_o + ½ k_φ e_φ²,
///   f_1 = −f_2 = R(φ_o) diag(k_x, k_y) e_o,   m_{1,2} = ±k_φ e_φ + ½ ∂V/∂φ_o,
///   ∂V/∂φ_o = −(diag(k_x, k_y) e_o)ᵀ R'(φ_o)ᵀ (p_2 − p_1),
/// which equals the formulas of docs/model.md §3 for k_x = k_y = k_p and extends them to an object
/// that is stiffer along its axis than across it.
/// @note Real-time safe.
ObjectWrenches compute_object_wrenches(const ElasticObjectModel& model, const Vector3& x_1,
                                       const Vector3& x_2);

/// Moves a contact wrench h_i at contact pose x_i to the point at hand offset s:
///   f_s = f,  m_s = m − (R(φ_i) s) × f                                      (docs/model.md §8)
Vector3 shift_wrench(const Vector3& h, const Vector3& x_i, const Vector2& s);

}  // namespace coop
