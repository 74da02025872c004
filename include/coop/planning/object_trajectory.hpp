#pragma once
/// @file
/// The object's reference motion in SE(2) or SE(3) (docs/model.md §5.1): a start pose and
/// waypoints, each reached in its own duration with the quintic law s(t) of trajectory.hpp;
/// the pose is held after the last one. On segment k, from X_(k−1) to X_k, τ = t − t_(k−1):
///   p̄(t) = p_(k−1) + s(τ) (p_k − p_(k−1))
///   R̄(t) = R_(k−1) exp(s(τ) θ_k),   θ_k = log(R_(k−1)ᵀ R_k)   (the SO(n) geodesic)
/// and the world twist and its derivative (linear first, at the object origin):
///   v̄ = ṡ (p_k − p_(k−1)),  ω̄ = ṡ R_(k−1) θ_k,   v̄̇ = s̈ (p_k − p_(k−1)),  ω̄̇ = s̈ R_(k−1) θ_k
/// (R_(k−1) exp(sθ) θ = R_(k−1) θ: the axis is fixed during the segment). Every segment starts
/// and ends at rest, so the reference is C² through the waypoints.

#include <vector>

#include "coop/spatial/pose.hpp"

namespace coop {

template <class S>
struct PoseWaypoint {
  Pose<S> pose;           ///< X_k, world
  double duration = 1.0;  ///< time from the previous waypoint, > 0 [s]
};

template <class S>
struct ObjectTrajectory {
  Pose<S> start;                          ///< X_0, held for t ≤ 0
  std::vector<PoseWaypoint<S>> waypoints;  ///< empty: the object stays at X_0

  /// @throws std::invalid_argument for a duration ≤ 0 or not finite, a non-finite pose, or a
  /// segment that turns by π or more (its geodesic is not unique), naming the waypoint.
  void validate() const;
  /// Time of the last waypoint (0 without waypoints) [s].
  double duration() const;
};

template <class S>
struct ObjectSample {
  Pose<S> X;                 ///< X̄(t)
  typename S::Motion V;      ///< (v̄, ω̄), world
  typename S::Motion dV;     ///< (v̄̇, ω̄̇), world
};

/// X̄(t), its twist and acceleration. @pre trajectory.validate() @note Real-time safe.
template <class S>
ObjectSample<S> evaluate(const ObjectTrajectory<S>& trajectory, double t);

}  // namespace coop
