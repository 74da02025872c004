// Trajectories, task references and kinematic inversion.

#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "coop/planning/kinematic_inversion.hpp"
#include "expose.hpp"

namespace py = pybind11;

namespace coop::python {

void expose_planning(py::module_& m) {
  py::class_<QuinticSegment>(m, "QuinticSegment", "Straight segment with a quintic time law.")
      .def(py::init([](const Vector2& start, const Vector2& goal, double duration) {
             return QuinticSegment{start, goal, duration};
           }),
           py::arg("start"), py::arg("goal"), py::arg("duration"))
      .def_readwrite("start", &QuinticSegment::start)
      .def_readwrite("goal", &QuinticSegment::goal)
      .def_readwrite("duration", &QuinticSegment::duration)
      .def(
          "evaluate",
          [](const QuinticSegment& s, double t) {
            const SegmentSample x = evaluate(s, t);
            return py::make_tuple(x.p, x.dp, x.ddp);
          },
          py::arg("t"), "(p, ṗ, p̈) at time t [s], each shape (2,).");

  py::enum_<Elbow>(m, "Elbow").value("positive", Elbow::kPositive).value("negative",
                                                                          Elbow::kNegative);
  py::enum_<InversionMethod>(m, "InversionMethod")
      .value("closed_form", InversionMethod::kClosedForm)
      .value("clik", InversionMethod::kClik);

  py::class_<TaskReference>(m, "TaskReference", "Task-variable reference (docs/model.md §5).")
      .def(py::init<>())
      .def_readwrite("absolute_position", &TaskReference::absolute_position)
      .def_readwrite("absolute_orientation", &TaskReference::absolute_orientation)
      .def_readwrite("relative_distance", &TaskReference::relative_distance)
      .def_readwrite("grasp_angles", &TaskReference::grasp_angles)
      .def_readwrite("inversion", &TaskReference::inversion)
      .def(
          "evaluate",
          [](const TaskReference& r, double t) {
            TaskVector x, dx;
            evaluate_task_reference(r, t, x, dx);
            return py::make_tuple(x, dx);
          },
          py::arg("t"), "(x̄, ẋ̄) of the task variables at time t, each shape (6,).");

  py::class_<ClikOptions>(m, "ClikOptions")
      .def(py::init<>())
      .def_readwrite("max_iterations", &ClikOptions::max_iterations)
      .def_readwrite("tolerance", &ClikOptions::tolerance)
      .def_readwrite("damping", &ClikOptions::damping)
      .def_readwrite("max_step", &ClikOptions::max_step);

  py::class_<JointReferenceModel>(m, "JointReferenceModel")
      .def(py::init<>())
      .def_readwrite("task", &JointReferenceModel::task)
      .def_readwrite("elbows", &JointReferenceModel::elbows)
      .def_readwrite("clik", &JointReferenceModel::clik);

  m.def(
      "inverse_kinematics_3r",
      [](const ChainModel<Planar>& arm, const Vector3& x_tip, Elbow elbow) {
        JointVector q(arm.nq());
        const Status s = inverse_kinematics_3r(arm, x_tip, elbow, q);
        if (!ok(s)) throw std::invalid_argument("inverse_kinematics_3r: " + std::string(to_string(s)));
        return Eigen::VectorXd(q);
      },
      py::arg("arm"), py::arg("x_tip"), py::arg("elbow"),
      "Closed-form joint angles of a 3R arm for the tip pose x_tip, shape (3,). Raises "
      "ValueError if unreachable.");
  m.def(
      "joint_reference",
      [](const SystemModel& model, const JointReferenceModel& ref, double t) {
        JointReferenceData d(model);
        const Status s = compute_joint_reference(model, ref, d, t);
        if (!ok(s)) {
          throw std::invalid_argument(fmt::format(
              "joint_reference: the task reference cannot be inverted at t = {:g} s: {}", t,
              to_string(s)));
        }
        return py::make_tuple(Eigen::VectorXd(d.q_bar), Eigen::VectorXd(d.dq_bar));
      },
      py::arg("model"), py::arg("reference"), py::arg("t"),
      "(q̄, q̄̇) at time t, each shape (nq,): the kinematic inversion of the task reference. "
      "Raises ValueError naming t and the status if the reference cannot be inverted there.");
}

}  // namespace coop::python
