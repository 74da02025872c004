// Grasp matrices, virtual sticks and the task variables of Eqs. (10)–(14).

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "coop/cooperative/system_model.hpp"
#include "coop/cooperative/grasp.hpp"
#include "coop/cooperative/object_variables.hpp"
#include "coop/cooperative/task_space.hpp"
#include "expose.hpp"

namespace py = pybind11;

namespace coop::python {

namespace {
Eigen::MatrixXd dyn(const StackedTaskMatrix& A) { return A; }

void check_size(const SystemModel& model, const Eigen::VectorXd& q) {
  if (q.size() != model.nq()) {
    throw std::invalid_argument("q must have size nq = " + std::to_string(model.nq()));
  }
}
}  // namespace

void expose_cooperative(py::module_& m) {
  m.def("grasp_matrix", [](int n) { return dyn(grasp_matrix(n)); }, py::arg("n_arms"),
        "W = (I … I), shape (3, 3N), Eq. (1).");
  m.def("grasp_pseudoinverse", [](int n) { return dyn(grasp_pseudoinverse(n)); },
        py::arg("n_arms"), "W† = (1/N)(I; …; I), shape (3N, 3).");
  m.def("internal_basis", [](int n) { return dyn(internal_basis(n)); }, py::arg("n_arms"),
        "V, shape (3N, 3(N−1)); V = (−I; I) for N = 2 (docs/model.md §4).");
  m.def("decomposition_matrix", [](int n) { return dyn(decomposition_matrix(n)); },
        py::arg("n_arms"), "U = (W† V), shape (3N, 3N), Eq. (3).");

  py::class_<SystemModel>(m, "SystemModel",
                          "N arms holding one object through virtual sticks: the plant (the "
                          "system as it is) and the controllers' model (as they believe it) are "
                          "two SystemModels (docs/design.md).")
      .def(py::init([](std::vector<ChainModel<Planar>> arms, const ElasticObjectModel& object,
                       const Vector2& gravity, const std::vector<Vector3>& sticks) {
             SystemModel s;
             s.arms = std::move(arms);
             s.object = object;
             s.gravity = gravity;
             for (const Vector3& x : sticks) s.sticks.push_back(planar_pose(x.x(), x.y(), x.z()));
             s.finalize();
             return s;
           }),
           py::arg("arms"), py::arg("object"), py::arg("gravity") = Vector2(0.0, -9.81),
           py::arg("sticks") = std::vector<Vector3>(),
           "arms: PlanarArm or ArmModel; sticks: one (x, y, θ) per arm, the object frame in the "
           "hand frame [m, rad]; default (L/2, 0, 0) for hand 1 and (L/2, 0, π) for the others, "
           "L the object's length (docs/model.md §4)")
      .def_readonly("arms", &SystemModel::arms)
      .def_readonly("object", &SystemModel::object)
      .def_property_readonly(
          "sticks",
          [](const SystemModel& c) {
            std::vector<Vector3> out;
            for (const Pose<Planar>& x : c.sticks) {
              out.emplace_back(x.p.x(), x.p.y(), Planar::rotation_log(x.R)[0]);
            }
            return out;
          },
          "one (x, y, θ) per arm: the object frame in the hand frame")
      .def_readonly("gravity", &SystemModel::gravity)
      .def_property_readonly("U", [](const SystemModel& c) { return dyn(c.U); })
      .def_property_readonly("n_arms", &SystemModel::n_arms)
      .def_property_readonly("nq", &SystemModel::nq)
      .def("joint_offset", &SystemModel::joint_offset, py::arg("arm"),
           "index of arm i's first joint in stacked joint vectors");

  m.def(
      "stick_kinematics",
      [](const SystemModel& model, const Eigen::VectorXd& q) {
        check_size(model, q);
        SystemData d(model);
        compute_stick_kinematics(model, d, q);
        Eigen::VectorXd x_s(3 * model.n_arms());
        std::vector<Eigen::MatrixXd> J;
        for (int i = 0; i < model.n_arms(); ++i) {
          const auto iu = static_cast<std::size_t>(i);
          x_s.segment<3>(3 * i) << d.X_s[iu].p, Planar::rotation_log(d.X_s[iu].R);
          J.emplace_back(d.J_s[iu]);
        }
        return py::make_tuple(x_s, J);
      },
      py::arg("model"), py::arg("q"),
      "(x_s, [J_1s, …]): stacked stick-tip poses (p_x, p_y, θ), θ in (−π, π], shape (3N,), and "
      "each stick Jacobian, shape (3, nq_i) (docs/model.md §4).");
  m.def(
      "object_variables",
      [](const SystemModel& model, const Eigen::VectorXd& q) {
        check_size(model, q);
        SystemData d(model);
        compute_stick_kinematics(model, d, q);
        Eigen::VectorXd x_o(3 * model.n_arms());
        const Pose<Planar> X_a = absolute_pose<Planar>(d.X_s);
        x_o.head<3>() << X_a.p, Planar::rotation_log(X_a.R);
        for (int k = 1; k < model.n_arms(); ++k) {
          const Pose<Planar> X_r = relative_pose<Planar>(d.X_s[0], d.X_s[static_cast<std::size_t>(k)]);
          x_o.segment<3>(3 * k) << X_r.p, Planar::rotation_log(X_r.R);
        }
        return x_o;
      },
      py::arg("model"), py::arg("q"),
      "x_o = (x_a, x_r,1, …), shape (3N,): the absolute and relative stick-tip poses (p, θ), "
      "Eqs. (6)–(7) (docs/model.md §4.1).");
  m.def("task_variables", &task_variables, py::arg("x_1"), py::arg("x_2"),
        "(p_a,x, p_a,y, φ_a, p_r, φ_r1, φ_r2), shape (6,), from the tip poses, Eqs. (10)–(14).");
  m.def(
      "task_jacobian",
      [](const SystemModel& model, const Eigen::VectorXd& q) {
        check_size(model, q);
        if (model.n_arms() != 2) throw std::invalid_argument("the task variables are two-arm");
        SystemData d(model);
        compute_stick_kinematics(model, d, q);
        TaskJacobian J;
        task_jacobian(d.x_tip[0], d.x_tip[1], d.arms[0].J, d.arms[1].J, J);
        return Eigen::MatrixXd(J);
      },
      py::arg("model"), py::arg("q"),
      "∂(task variables)/∂q, shape (6, nq_1 + nq_2), at stacked joints q.");
}

}  // namespace coop::python
