#pragma once
/// @file
/// Absolute and relative variables of N stick tips in SE(2) and SE(3): Eqs. (6), (7) of
/// [Chiacchio et al. 1992] with poses instead of vectors (docs/model.md §4.1).
///
/// Stick i is a fixed transform from arm i's grasp frame to the object frame, so in the nominal
/// grasp every stick-tip frame X_is = (R_is, p_is) coincides with the object frame:
///   absolute pose   X_a = (p_a, R_a),  p_a = (1/N) Σ p_is,  R_a = mean of the R_is       Eq. (6)
///   relative poses  X_r,k = (p_(k+1)s − p_1s,  R_(k+1)s R_1sᵀ),  k = 1 … N−1            Eq. (7)
/// both in world coordinates, and the twists v_a = (1/N) Σ v_is, v_r,k = v_(k+1)s − v_1s, i.e.
/// v_o = Uᵀ v_s (grasp.hpp), the time derivatives of X_a and X_r,k where the stick-tip frames
/// coincide. R_a is, for N = 2, the geodesic midpoint R_1s exp(½ log(R_1sᵀ R_2s)); for N > 2
/// the Karcher (Riemannian least-squares) mean, which does not depend on the order of the arms.
/// Errors between poses are pose_difference() (pose.hpp): position difference and log map of
/// the rotation, never Euler angles. In the plane, R_a is the rotation by the mean angle and the
/// errors are the paper's differences with the angles wrapped.

#include <span>

#include "coop/cooperative/grasp.hpp"
#include "coop/spatial/pose.hpp"

namespace coop {

/// The mean rotation of R_1 … R_N (see the file comment): R_1 for N = 1, the geodesic midpoint
/// for N = 2, the Karcher mean for N > 2 (Gauss–Newton iteration from the chordal mean, at most
/// 32 steps, stopped when the update is below 1e−15 rad). Unique when the rotations lie within
/// a ball of radius π/2; near the nominal grasp they nearly coincide.
/// @pre 1 ≤ X.size() ≤ kMaxArms. @note Real-time safe.
template <class S>
typename S::Rotation mean_rotation(std::span<const Pose<S>> X);

/// X_a of Eq. (6). @pre 1 ≤ X_s.size() ≤ kMaxArms. @note Real-time safe.
template <class S>
Pose<S> absolute_pose(std::span<const Pose<S>> X_s);

/// X_r of stick tip k relative to stick tip 1 (Eq. (7)): (p_k − p_1, R_k R_1ᵀ), world
/// coordinates. @note Real-time safe.
template <class S>
Pose<S> relative_pose(const Pose<S>& X_1s, const Pose<S>& X_ks);

/// The object-space error e_o = (e_a; e_r,1; …; e_r,N−1), e = pose_difference(X, X̄) of the
/// absolute and each relative pose: the position difference and the log map of R̄ Rᵀ, so that
/// with X̄_s = X_s + δ the error is Uᵀ δ to first order.
/// @param[in] X_s_ref, X_s stick-tip poses, reference and actual, the same size N
/// @param[out] e_o size S::kDim · N
/// @note Real-time safe.
template <class S>
void object_pose_error(std::span<const Pose<S>> X_s_ref, std::span<const Pose<S>> X_s,
                       StackedMotion<S>& e_o);

}  // namespace coop
