#pragma once
/// @file
/// Rigid transforms of SE(2) and SE(3): X_AB = (R_AB, p_AB) maps coordinates in frame B to frame
/// A, x_A = R_AB x_B + p_AB (Drake's monogram notation).

#include "coop/spatial/space.hpp"

namespace coop {

template <class S>
struct Pose {
  using Vector = typename S::Vector;
  using Rotation = typename S::Rotation;
  using Angular = typename S::Angular;
  using Motion = typename S::Motion;

  Rotation R = Rotation::Identity();
  Vector p = Vector::Zero();

  static Pose identity() { return {}; }
  static Pose translation(const Vector& p) { return {Rotation::Identity(), p}; }
  static Pose rotation(const Rotation& R) { return {R, Vector::Zero()}; }

  /// X_AC = X_AB X_BC.
  Pose operator*(const Pose& other) const { return {R * other.R, R * other.p + p}; }
  /// X_BA = X_AB⁻¹ = (Rᵀ, −Rᵀ p).
  Pose inverse() const { return {R.transpose(), -(R.transpose() * p)}; }
  /// x_A = X_AB x_B for a point.
  Vector act(const Vector& x) const { return R * x + p; }
};

/// Whether X is a finite rigid transform: finite p and R, Rᵀ R = I to `tolerance` entry by entry,
/// det R > 0. The check of every user-given pose (sticks, grasps, the object's rest pose).
template <class S>
bool is_rigid_transform(const Pose<S>& X, double tolerance = 1e-9) {
  return X.p.allFinite() && X.R.allFinite() &&
         (X.R.transpose() * X.R - S::Rotation::Identity()).cwiseAbs().maxCoeff() < tolerance &&
         X.R.determinant() > 0.0;
}

/// SE(n) exponential of a twist ξ = (ρ, θ) (linear first) applied for unit time:
/// exp(ξ) = (exp([θ]), V(θ) ρ), V the left Jacobian of SO(n).
template <class S>
Pose<S> pose_exp(const typename S::Motion& xi);

/// SE(n) logarithm: the twist ξ with pose_exp(ξ) = X (rotation angle in [0, π]).
template <class S>
typename S::Motion pose_log(const Pose<S>& X);

/// The pose error used by coop's controllers and tests: (p_b − p_a, log(R_a⁻¹ R_b) expressed in
/// the world, i.e. rotation_log(R_b R_aᵀ)), linear first. In the plane this is
/// (p_b − p_a, wrap(φ_b − φ_a)): the paper's differences with the angle wrapped.
template <class S>
typename S::Motion pose_difference(const Pose<S>& a, const Pose<S>& b) {
  typename S::Motion d;
  d.template head<S::kLinear>() = b.p - a.p;
  d.template tail<S::kAngular>() = S::rotation_log(b.R * a.R.transpose());
  return d;
}

/// J_l(θ), the left Jacobian of SO(3): d/dt exp([θ]×) = [J_l(θ) θ̇]× exp([θ]×), and the V(θ) of
/// pose_exp(): J_l = I + (1 − cos t)/t² [θ]× + (t − sin t)/t³ [θ]×², t = |θ|.
Eigen::Matrix3d rotation_left_jacobian(const Eigen::Vector3d& theta);

/// J_l(θ)⁻¹ = I − ½ [θ]× + (1/t² − cot(t/2)/(2t)) [θ]×², finite for t ≤ π.
Eigen::Matrix3d rotation_left_jacobian_inverse(const Eigen::Vector3d& theta);

/// The planar pose (x, y, φ) as an SE(2) element.
inline Pose<Planar> planar_pose(double x, double y, double phi) {
  return {Planar::rotation_exp(Planar::Angular(phi)), Planar::Vector(x, y)};
}

/// A spatial pose from a translation and roll–pitch–yaw angles (URDF convention:
/// R = R_z(yaw) R_y(pitch) R_x(roll)).
Pose<Spatial> pose_from_xyz_rpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy);

/// The planar pose embedded in space: rotation about z, z = 0.
Pose<Spatial> embed(const Pose<Planar>& X);

}  // namespace coop
