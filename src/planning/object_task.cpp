#include "coop/planning/object_task.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "coop/spatial/motion.hpp"

namespace coop {

template <class S>
void ObjectTask<S>::validate(int n_arms) const {
  trajectory.validate();
  if (!grasps.empty() && static_cast<int>(grasps.size()) != n_arms) {
    throw std::invalid_argument(
        fmt::format("object task: {} grasp poses for {} arms; give one per arm or none (identity)",
                    grasps.size(), n_arms));
  }
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    if (!is_rigid_transform(grasps[i])) {
      throw std::invalid_argument(fmt::format(
          "object task: grasp pose of arm {} is not a rigid transform (finite position, "
          "rotation with Rᵀ R = I and det R = 1)",
          i + 1));
    }
  }
}

template <class S>
void stick_tip_references(const ObjectTask<S>& task, double t, std::span<Pose<S>> X_s,
                          std::span<typename S::Motion> V_s) {
  const ObjectSample<S> o = evaluate(task.trajectory, t);
  for (std::size_t i = 0; i < X_s.size(); ++i) {
    // X̄_is = X̄_o G_i ; v̄_is = v̄_o + ω̄_o × (p̄_is − p̄_o)
    X_s[i] = task.grasps.empty() ? o.X : o.X * task.grasps[i];
    V_s[i] = shift_twist<S>(o.V, X_s[i].p - o.X.p);
  }
}

ObjectTask<Planar> object_task_from(const TaskReference& task, const SystemModel& model) {
  if (model.n_arms() != 2) {
    throw std::invalid_argument("the task of Eqs. (10)-(14) needs two arms");
  }
  const SegmentSample start = evaluate(task.absolute_position, 0.0);
  ObjectTask<Planar> out;
  out.trajectory.start = planar_pose(start.p.x(), start.p.y(), task.absolute_orientation);
  Pose<Planar> goal = out.trajectory.start;
  goal.p = task.absolute_position.goal;
  out.trajectory.waypoints.push_back({goal, task.absolute_position.duration});
  // G_i = X̄_o(0)⁻¹ X̄_i(0) stick_i
  TaskVector x;
  TaskVector dx;
  evaluate_task_reference(task, 0.0, x, dx);
  Vector3 x_tip[2];
  Vector3 dx_tip[2];
  tip_poses_from_task(x, dx, x_tip[0], dx_tip[0], x_tip[1], dx_tip[1]);
  const Pose<Planar> X_o_inv = out.trajectory.start.inverse();
  for (int i = 0; i < 2; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const Pose<Planar> X_i = planar_pose(x_tip[i].x(), x_tip[i].y(), x_tip[i].z());
    out.grasps.push_back(X_o_inv * (X_i * model.sticks[iu]));
  }
  return out;
}

template struct ObjectTask<Planar>;
template struct ObjectTask<Spatial>;
template void stick_tip_references<Planar>(const ObjectTask<Planar>&, double,
                                           std::span<Pose<Planar>>, std::span<Planar::Motion>);
template void stick_tip_references<Spatial>(const ObjectTask<Spatial>&, double,
                                            std::span<Pose<Spatial>>, std::span<Spatial::Motion>);

}  // namespace coop
