// The spatial system of a scenario (space: spatial) and the rigid object of either form: models,
// the simulation setup, the initial state, the plant's derivative and simulate(), so that a
// loop of one's own runs on every form as on the paper's.

#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "coop/object/rigid_object.hpp"
#include "coop/sim/plant.hpp"
#include "coop/sim/simulator.hpp"
#include "expose.hpp"
#include "recording.hpp"
#include "spatial_arm.hpp"
#include "system.hpp"

namespace py = pybind11;

namespace coop::python {

template <class S>
py::object object_of(const SystemModelTpl<S>& model) {
  switch (model.object.type) {
    case ObjectType::kNone: return py::none();
    case ObjectType::kRigid: return py::cast(model.rigid_object);
    case ObjectType::kElastic: return py::cast(model.object);
  }
  return py::none();
}
template py::object object_of<Planar>(const SystemModelTpl<Planar>&);
template py::object object_of<Spatial>(const SystemModelTpl<Spatial>&);

py::list arms_of(const SpatialSystemModel& model) {
  py::list out;
  for (const ChainModel<Spatial>& arm : model.arms) out.append(SpatialArm(arm, model.gravity));
  return out;
}

namespace {

template <class S>
Eigen::MatrixXd homogeneous(const Pose<S>& X) {
  constexpr int n = S::kLinear;
  Eigen::MatrixXd T = Eigen::MatrixXd::Identity(n + 1, n + 1);
  T.topLeftCorner(n, n) = X.R;
  T.topRightCorner(n, 1) = X.p;
  return T;
}

template <class S>
std::vector<Eigen::MatrixXd> homogeneous(const std::vector<Pose<S>>& poses) {
  std::vector<Eigen::MatrixXd> out;
  for (const Pose<S>& X : poses) out.push_back(homogeneous(X));
  return out;
}

template <class S>
void expose_rigid_object(py::module_& m, const char* name, const char* frames) {
  using Model = RigidObjectModelTpl<S>;
  py::class_<Model>(m, name, "A rigid object with mass held by grasp springs (docs/model.md §3.2).")
      .def_property_readonly(
          "mass", [](const Model& o) { return o.inertia.mass; }, "m [kg]")
      .def_property_readonly(
          "com", [](const Model& o) { return Eigen::VectorXd(o.inertia.com); },
          "the centre of mass in the object frame [m]")
      .def_property_readonly(
          "inertia", [](const Model& o) { return Eigen::MatrixXd(o.inertia.I_c); },
          "the rotational inertia about the centre of mass, object frame [kg m²]")
      .def_property_readonly(
          "grasps", [](const Model& o) { return homogeneous(o.grasps); }, frames)
      .def_property_readonly(
          "grasp_stiffness", [](const Model& o) { return Eigen::VectorXd(o.grasp_stiffness); },
          "each grasp spring's diagonal stiffness, linear first [N/m …, N·m/rad …]")
      .def_property_readonly(
          "grasp_damping", [](const Model& o) { return Eigen::VectorXd(o.grasp_damping); },
          "each grasp damper's diagonal damping, linear first [N·s/m …, N·m·s/rad …]");
}

}  // namespace

void expose_spatial(py::module_& m) {
  expose_rigid_object<Planar>(m, "RigidObjectModel",
                              "X_OG,i per arm as 3 × 3 homogeneous transforms (object frame)");
  expose_rigid_object<Spatial>(m, "SpatialRigidObjectModel",
                               "X_OG,i per arm as 4 × 4 homogeneous transforms (object frame)");

  py::class_<SpatialElasticObjectModel>(m, "SpatialElasticObjectModel",
                                        "Massless elastic object between two contacts, in space "
                                        "(docs/model.md §3).")
      .def_readonly("type", &SpatialElasticObjectModel::type)
      .def_property_readonly(
          "stiffness",
          [](const SpatialElasticObjectModel& o) { return Eigen::VectorXd(o.stiffness); },
          "diag(K), linear first, object frame [N/m …, N·m/rad …], shape (6,)")
      .def_readonly("length", &SpatialElasticObjectModel::length, "rest distance L [m]")
      .def_property_readonly(
          "rest", [](const SpatialElasticObjectModel& o) { return homogeneous(o.rest_pose()); },
          "X̃_12, contact 2 in contact 1's frame at rest, 4 × 4");

  py::class_<SpatialSystemModel>(m, "SpatialSystemModel",
                                 "N spatial arms holding one object: the plant or the "
                                 "controllers' model of a `space: spatial` scenario.")
      .def_property_readonly("arms", &arms_of, "the arms (coop.Arm, gravity included), in order")
      .def_property_readonly("object", &object_of<Spatial>,
                             "SpatialRigidObjectModel, SpatialElasticObjectModel or None")
      .def_property_readonly(
          "gravity", [](const SpatialSystemModel& s) { return Eigen::Vector3d(s.gravity); },
          "[m/s²], world frame")
      .def_property_readonly(
          "sticks", [](const SpatialSystemModel& s) { return homogeneous(s.sticks); },
          "one 4 × 4 transform per arm: the object frame in the hand frame")
      .def_property_readonly("U", [](const SpatialSystemModel& s) { return Eigen::MatrixXd(s.U); })
      .def_property_readonly("n_arms", &SpatialSystemModel::n_arms)
      .def_property_readonly("nq", &SpatialSystemModel::nq, "Σ nq_i")
      .def_property_readonly("state_size", &SpatialSystemModel::state_size,
                             "size of x = (q, q̇) and, for the rigid object, its pose "
                             "coordinates (7: p, unit quaternion w x y z) and body twist (6)")
      .def("joint_offset", &SpatialSystemModel::joint_offset, py::arg("arm"),
           "index of arm i's first joint in stacked joint vectors");

  py::class_<SpatialControllerSetup>(m, "SpatialControllerSetup",
                                     "The controllers' model and the object task of a spatial "
                                     "scenario (Scenario.controller_setup()).")
      .def_readonly("model", &SpatialControllerSetup::model);

  py::enum_<ObjectStart>(m, "ObjectStart")
      .value("static", ObjectStart::kStatic, "at rest where its grasps carry it")
      .value("relaxed", ObjectStart::kRelaxed, "at rest where the hands hold it");

  py::class_<SpatialSimulationSetup>(m, "SpatialSimulationSetup",
                                     "What coop.simulate() needs for a spatial scenario "
                                     "(Scenario.simulation_setup()).")
      .def_readonly("plant", &SpatialSimulationSetup::plant)
      .def_readonly("controller", &SpatialSimulationSetup::controller)
      .def_readwrite("options", &SpatialSimulationSetup::options)
      .def_readwrite("q0", &SpatialSimulationSetup::q0,
                     "stacked q(0), shape (nq,), or empty for q̄(0)")
      .def_readwrite("dq0", &SpatialSimulationSetup::dq0, "stacked q̇(0), or empty for 0")
      .def_readwrite("object_start", &SpatialSimulationSetup::object_start);

  m.def("initial_state", &initial_state<Spatial>, py::arg("setup"),
        "x(0) = (q(0), q̇(0)) and, for the rigid object, its pose coordinates and body twist.");

  m.def(
      "plant_derivative",
      [](const SpatialSystemModel& plant, const Eigen::VectorXd& x, const Eigen::VectorXd& tau) {
        if (x.size() != plant.state_size() || tau.size() != plant.nq()) {
          throw std::invalid_argument(
              fmt::format("x must have size state_size = {} and tau size nq = {}; got {} and {}",
                          plant.state_size(), plant.nq(), x.size(), tau.size()));
        }
        SpatialSystemData d(plant);
        Eigen::VectorXd dx(x.size());
        plant_derivative(plant, d, x, tau, dx);
        return dx;
      },
      py::arg("plant"), py::arg("x"), py::arg("tau"),
      "ẋ for the spatial plant's state x (size state_size) and joint torques tau (size nq).");

  m.def(
      "simulate",
      [](const SpatialSimulationSetup& setup, const ControllerParams& params) {
        return simulate_to_python(setup, params);
      },
      py::arg("setup"), py::arg("params"),
      "As simulate(SimulationSetup, …): the object-space columns of docs/output.md.");
}

}  // namespace coop::python
