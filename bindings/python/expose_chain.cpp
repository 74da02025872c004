// Spatial arms from URDF: coop.load_arm() returns an Arm with its kinematics and dynamics as
// numpy-returning methods (include/coop/arm/urdf.hpp, chain_algorithms.hpp).

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/arm/urdf.hpp"
#include "expose.hpp"

namespace py = pybind11;

namespace coop::python {

namespace {

// A URDF chain with its workspace and gravity: the Python object behind coop.Arm.
class SpatialArm {
 public:
  SpatialArm(ChainModel<Spatial> model, const Eigen::Vector3d& gravity)
      : model_(std::move(model)), data_(model_), gravity_(gravity) {}

  int nq() const { return model_.nq(); }
  const ChainModel<Spatial>& model() const { return model_; }
  const Eigen::Vector3d& gravity() const { return gravity_; }

  Eigen::MatrixXd mass_matrix(const Eigen::VectorXd& q) {
    kinematics(q);
    return crba(model_, data_);
  }
  Eigen::VectorXd bias(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
    kinematics(q);
    check(dq, "dq");
    return compute_bias(model_, data_, dq, gravity_);
  }
  Eigen::VectorXd gravity_torques(const Eigen::VectorXd& q) {
    kinematics(q);
    return compute_gravity(model_, data_, gravity_);
  }
  Eigen::VectorXd forward_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                                   const Eigen::VectorXd& tau) {
    kinematics(q);
    check(dq, "dq");
    check(tau, "tau");
    return coop::forward_dynamics(model_, data_, dq, tau, gravity_);
  }
  Eigen::Matrix4d tip_pose(const Eigen::VectorXd& q) {
    kinematics(q);
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() = data_.X_W_tip.R;
    T.topRightCorner<3, 1>() = data_.X_W_tip.p;
    return T;
  }
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& q) {
    kinematics(q);
    return compute_tip_jacobian(model_, data_);
  }

 private:
  void check(const Eigen::VectorXd& v, const char* what) const {
    if (v.size() != model_.nq()) {
      throw std::invalid_argument(std::string(what) + " must have size nq = " +
                                  std::to_string(model_.nq()) + ", got " +
                                  std::to_string(v.size()));
    }
  }
  void kinematics(const Eigen::VectorXd& q) {
    check(q, "q");
    forward_kinematics(model_, data_, q);
  }

  ChainModel<Spatial> model_;
  ChainData<Spatial> data_;
  Eigen::Vector3d gravity_;
};

Pose<Spatial> pose_from_matrix(const Eigen::Matrix4d& T) {
  return {T.topLeftCorner<3, 3>(), T.topRightCorner<3, 1>()};
}

}  // namespace

void expose_chain(py::module_& m) {
  py::register_exception<UrdfError>(m, "UrdfError", PyExc_ValueError);

  py::class_<SpatialArm>(m, "Arm",
                         "A spatial arm (a URDF chain): kinematics and dynamics in SI units, "
                         "world frame, twists and wrenches linear part first.")
      .def_property_readonly("nq", &SpatialArm::nq, "number of joints")
      .def_property_readonly(
          "joint_names",
          [](const SpatialArm& a) {
            std::vector<std::string> names;
            for (const ChainJoint<Spatial>& j : a.model().joints) names.push_back(j.name);
            return names;
          })
      .def_property_readonly("total_mass",
                             [](const SpatialArm& a) { return total_mass(a.model()); })
      .def_property_readonly("gravity", &SpatialArm::gravity)
      .def("mass_matrix", &SpatialArm::mass_matrix, py::arg("q"), "M(q), nq × nq")
      .def("bias", &SpatialArm::bias, py::arg("q"), py::arg("dq"),
           "c(q, q̇) + g(q), no friction")
      .def("gravity_torques", &SpatialArm::gravity_torques, py::arg("q"), "g(q)")
      .def("forward_dynamics", &SpatialArm::forward_dynamics, py::arg("q"), py::arg("dq"),
           py::arg("tau"), "q̈ = M⁻¹(τ − c − g), no friction")
      .def("tip_pose", &SpatialArm::tip_pose, py::arg("q"),
           "4 × 4 world transform of the tip frame (tool included)")
      .def("jacobian", &SpatialArm::jacobian, py::arg("q"),
           "6 × nq tip Jacobian, world-aligned, at the tip origin, linear rows first");

  m.def(
      "load_arm",
      [](const std::string& path, const std::string& tip, std::optional<Eigen::Matrix4d> base,
         const Eigen::Vector3d& gravity, std::optional<Eigen::Matrix4d> tool,
         const std::string& base_link) {
        UrdfOptions options;
        options.tip = tip;
        options.base = base_link;
        if (base) options.placement = pose_from_matrix(*base);
        if (tool) options.tool = pose_from_matrix(*tool);
        return SpatialArm(load_urdf(path, options), gravity);
      },
      py::arg("path"), py::arg("tip"), py::arg("base") = py::none(),
      py::arg("gravity") = Eigen::Vector3d(0.0, 0.0, -9.81), py::arg("tool") = py::none(),
      py::arg("base_link") = "",
      "Loads the chain from the URDF root (or base_link) to the tip link. base: 4 × 4 world "
      "transform of the base link; tool: 4 × 4 transform from the tip link to the tool frame. "
      "Raises coop.UrdfError naming the file and the joint or link.");
}

}  // namespace coop::python
