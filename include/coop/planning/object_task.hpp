#pragma once
/// @file
/// The cooperative task in object space, for N arms in SE(2) or SE(3) (docs/model.md §5.2): the
/// object's reference motion X̄_o(t) (object_trajectory.hpp) and, per arm, the pose G_i of stick
/// tip i in the object frame (identity by default: every stick tip on the object frame, every
/// relative pose the identity). The reference stick tips and their twists are
///   X̄_is(t) = X̄_o(t) G_i,   v̄_is = (v̄_o + ω̄_o × (p̄_is − p̄_o), ω̄_o)   (world, at p̄_is),
/// and with G_i whose poses average to the identity, X̄_o is the reference of the absolute pose
/// of Eq. (6). The paper's Eqs. (10)–(14) are the planar two-arm way to write such a task:
/// object_task_from() converts one.

#include <span>
#include <vector>

#include "coop/cooperative/system_model.hpp"
#include "coop/planning/object_trajectory.hpp"
#include "coop/planning/task_reference.hpp"

namespace coop {

template <class S>
struct ObjectTask {
  ObjectTrajectory<S> trajectory;  ///< X̄_o(t), world
  /// G_i: stick tip i in the object frame; empty: the identity for every arm.
  std::vector<Pose<S>> grasps;

  /// @throws std::invalid_argument for an invalid trajectory, grasps of a size other than 0 or
  /// n_arms, or a non-finite or non-orthonormal grasp pose (naming the arm).
  void validate(int n_arms) const;
};

/// X̄_is(t) and v̄_is(t) for every arm (the file comment). @pre task.validate(X_s.size())
/// @param[out] X_s, V_s one entry per arm, the same size
/// @note Real-time safe.
template <class S>
void stick_tip_references(const ObjectTask<S>& task, double t, std::span<Pose<S>> X_s,
                          std::span<typename S::Motion> V_s);

/// The object-space form of a two-arm task of Eqs. (10)–(14) for the sticks of `model`:
/// X̄_o(t) = (p̄_a(t), R(φ̄_a)), the quintic segment of p̄_a as one waypoint, and
/// G_i = X̄_o(0)⁻¹ X̄_i(0) stick_i, X̄_i the tip poses of tip_poses_from_task(). Since only
/// p̄_a moves, X̄_o(t) G_i = X̄_i(t) stick_i at every t. @pre model.finalize(), two arms
ObjectTask<Planar> object_task_from(const TaskReference& task, const SystemModel& model);

}  // namespace coop
