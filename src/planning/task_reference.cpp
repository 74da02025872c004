#include "coop/planning/task_reference.hpp"

namespace coop {

void evaluate_task_reference(const TaskReference& ref, double t, TaskVector& x, TaskVector& dx) {
  const SegmentSample s = evaluate(ref.absolute_position, t);
  x << s.p, ref.absolute_orientation, ref.relative_distance, ref.grasp_angles;
  dx << s.dp, 0.0, 0.0, 0.0, 0.0;
}

}  // namespace coop
