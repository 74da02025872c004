// Controllers behind one interface.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "coop/control/controller.hpp"
#include "expose.hpp"

namespace py = pybind11;

namespace coop::python {

namespace {

// A configured controller, planar or spatial, with the status of its last update().
struct PyController {
  std::unique_ptr<Controller> planar;
  std::unique_ptr<SpatialController> spatial;
  int nq = 0;
  Status last = Status::kOk;
};

}  // namespace

void expose_control(py::module_& m) {
  py::enum_<ControllerType>(m, "ControllerType")
      .value("none", ControllerType::kNone)
      .value("gravity", ControllerType::kGravity)
      .value("object_space", ControllerType::kObjectSpace)
      .value("joint_space", ControllerType::kJointSpace)
      .value("object_space_task_spec", ControllerType::kObjectSpaceTaskSpec);

  py::class_<ControllerParams>(m, "ControllerParams", "Controller type and diagonal gains.")
      .def(py::init([](ControllerType type, const Eigen::VectorXd& kp, const Eigen::VectorXd& kd) {
             return ControllerParams{type, kp, kd};
           }),
           py::arg("type"), py::arg("kp") = Eigen::VectorXd(), py::arg("kd") = Eigen::VectorXd(),
           "kp, kd: shape (3N,) for object_space / object_space_task_spec, (nq,) for "
           "joint_space, empty for none / gravity")
      .def_readwrite("type", &ControllerParams::type)
      .def_readwrite("kp", &ControllerParams::kp)
      .def_readwrite("kd", &ControllerParams::kd);

  py::class_<ControllerSetup>(m, "ControllerSetup", "The controllers' model and task reference.")
      .def(py::init([](const SystemModel& model, const JointReferenceModel& reference) {
             ControllerSetup setup;
             setup.model = model;
             setup.reference = reference;
             return setup;
           }),
           py::arg("model"), py::arg("reference"))
      .def_readwrite("model", &ControllerSetup::model)
      .def_readwrite("reference", &ControllerSetup::reference);

  py::class_<PyController>(m, "Controller",
                           "A configured cooperative controller (configure() happens here), "
                           "planar or spatial.")
      .def(py::init([](const ControllerSetup& setup, const ControllerParams& params) {
             PyController c;
             c.planar = make_configured_controller(setup, params);
             c.nq = setup.model.nq();
             return c;
           }),
           py::arg("setup"), py::arg("params"))
      .def(py::init([](const SpatialControllerSetup& setup, const ControllerParams& params) {
             PyController c;
             c.spatial = make_configured_controller(setup, params);
             c.nq = setup.model.nq();
             return c;
           }),
           py::arg("setup"), py::arg("params"),
           "setup: Scenario.controller_setup() (ControllerSetup or SpatialControllerSetup)")
      .def(
          "update",
          [](PyController& c, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
            if (q.size() != c.nq || dq.size() != c.nq) {
              throw std::invalid_argument("q and dq must have size nq = " + std::to_string(c.nq));
            }
            Eigen::VectorXd tau(c.nq);
            c.last = c.planar ? c.planar->update(t, q, dq, tau) : c.spatial->update(t, q, dq, tau);
            return tau;
          },
          py::arg("t"), py::arg("q"), py::arg("dq"),
          "Joint torques τ [N m], shape (nq,), at time t [s] for stacked q, q̇ (shape (nq,)). "
          "The status is in last_status ('ok', or why the inversion failed: τ is then g(q)).")
      .def_property_readonly("last_status",
                             [](const PyController& c) { return std::string(to_string(c.last)); })
      .def_property_readonly("type", [](const PyController& c) {
        return c.planar ? c.planar->type() : c.spatial->type();
      });
}

}  // namespace coop::python
