// Arms: link table, forward kinematics, Jacobian and dynamics as array-returning functions.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "coop/arm/dynamics.hpp"
#include "coop/arm/kinematics.hpp"
#include "expose.hpp"

namespace py = pybind11;

namespace coop::python {

namespace {

void check_q(const ArmModel& arm, const Eigen::VectorXd& v, const char* what) {
  if (v.size() != arm.nq()) {
    throw std::invalid_argument(std::string(what) + " must have size nq = " +
                                std::to_string(arm.nq()) + ", got " + std::to_string(v.size()));
  }
}

}  // namespace

void expose_arm(py::module_& m) {
  py::class_<Link>(m, "Link", "One rigid link of a planar revolute chain (SI units).")
      .def(py::init([](double length, double com, double mass, double inertia, double damping) {
             return Link{length, com, mass, inertia, damping};
           }),
           py::arg("length"), py::arg("com"), py::arg("mass"), py::arg("inertia"),
           py::arg("damping") = 0.0)
      .def_readwrite("length", &Link::length, "ℓ_k [m]")
      .def_readwrite("com", &Link::com, "ℓ_ck: joint to centre of mass [m]")
      .def_readwrite("mass", &Link::mass, "m_k [kg]")
      .def_readwrite("inertia", &Link::inertia, "I_k about the centre of mass [kg m²]")
      .def_readwrite("damping", &Link::damping, "d_k viscous joint friction [N m s/rad]")
      .def("__repr__", [](const Link& l) {
        return "Link(length=" + std::to_string(l.length) + ", com=" + std::to_string(l.com) +
               ", mass=" + std::to_string(l.mass) + ", inertia=" + std::to_string(l.inertia) +
               ", damping=" + std::to_string(l.damping) + ")";
      });

  py::class_<ArmModel>(m, "ArmModel", "Planar serial chain of revolute joints.")
      .def(py::init([](std::string name, const Vector3& base, std::vector<Link> links) {
             ArmModel a{std::move(name), base, std::move(links)};
             a.validate();
             return a;
           }),
           py::arg("name"), py::arg("base"), py::arg("links"),
           "base: (x [m], y [m], angle [rad]); links: list of Link from base to tip")
      .def_readwrite("name", &ArmModel::name)
      .def_readwrite("base", &ArmModel::base, "(x, y, angle) of the base, shape (3,)")
      .def_readwrite("links", &ArmModel::links)
      .def_property_readonly("nq", &ArmModel::nq, "number of joints")
      .def("validate", &ArmModel::validate, "Raises ValueError if the model is not physical.");

  m.def(
      "forward_kinematics",
      [](const ArmModel& arm, const Eigen::VectorXd& q) {
        check_q(arm, q, "q");
        ArmData d(arm);
        return Vector3(forward_kinematics(arm, d, q));
      },
      py::arg("arm"), py::arg("q"),
      "Tip pose (p_x [m], p_y [m], φ [rad]), shape (3,), for joint angles q, shape (nq,).");
  m.def(
      "joint_positions",
      [](const ArmModel& arm, const Eigen::VectorXd& q) {
        check_q(arm, q, "q");
        ArmData d(arm);
        forward_kinematics(arm, d, q);
        return Eigen::MatrixXd(d.joint_positions.transpose());
      },
      py::arg("arm"), py::arg("q"),
      "Base, joints and tip positions in the world frame [m], shape (nq + 1, 2).");
  m.def(
      "jacobian",
      [](const ArmModel& arm, const Eigen::VectorXd& q) {
        check_q(arm, q, "q");
        ArmData d(arm);
        forward_kinematics(arm, d, q);
        return Eigen::MatrixXd(compute_jacobian(arm, d));
      },
      py::arg("arm"), py::arg("q"), "Geometric Jacobian of the tip pose, shape (3, nq).");
  m.def(
      "mass_matrix",
      [](const ArmModel& arm, const Eigen::VectorXd& q) {
        check_q(arm, q, "q");
        ArmData d(arm);
        forward_kinematics(arm, d, q);
        return Eigen::MatrixXd(compute_mass_matrix(arm, d));
      },
      py::arg("arm"), py::arg("q"), "Joint-space inertia M(q) [kg m²], shape (nq, nq).");
  m.def(
      "gravity_torques",
      [](const ArmModel& arm, const Eigen::VectorXd& q, const Vector2& gravity) {
        check_q(arm, q, "q");
        ArmData d(arm);
        return Eigen::VectorXd(compute_gravity(arm, d, q, gravity));
      },
      py::arg("arm"), py::arg("q"), py::arg("gravity") = Vector2(0.0, -9.81),
      "g(q) [N m], shape (nq,); gravity [m/s²], shape (2,).");
  m.def(
      "bias_torques",
      [](const ArmModel& arm, const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
         const Vector2& gravity) {
        check_q(arm, q, "q");
        check_q(arm, dq, "dq");
        ArmData d(arm);
        return Eigen::VectorXd(compute_bias(arm, d, q, dq, gravity));
      },
      py::arg("arm"), py::arg("q"), py::arg("dq"), py::arg("gravity") = Vector2(0.0, -9.81),
      "c(q, q̇) + g(q) [N m], shape (nq,).");
  m.def(
      "rnea",
      [](const ArmModel& arm, const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
         const Eigen::VectorXd& ddq, const Vector2& gravity, const Vector3& h_tip) {
        check_q(arm, q, "q");
        check_q(arm, dq, "dq");
        check_q(arm, ddq, "ddq");
        ArmData d(arm);
        return Eigen::VectorXd(rnea(arm, d, q, dq, ddq, gravity, h_tip));
      },
      py::arg("arm"), py::arg("q"), py::arg("dq"), py::arg("ddq"),
      py::arg("gravity") = Vector2(0.0, -9.81), py::arg("h_tip") = Vector3::Zero().eval(),
      "Inverse dynamics τ = M q̈ + c + g + Jᵀ h_tip (no friction) [N m], shape (nq,); h_tip is "
      "the wrench (f_x, f_y, m) the tip exerts on the environment.");
  m.def(
      "forward_dynamics",
      [](const ArmModel& arm, const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
         const Eigen::VectorXd& tau, const Vector2& gravity, const Vector3& h_tip) {
        check_q(arm, q, "q");
        check_q(arm, dq, "dq");
        check_q(arm, tau, "tau");
        ArmData d(arm);
        return Eigen::VectorXd(forward_dynamics(arm, d, q, dq, tau, gravity, h_tip));
      },
      py::arg("arm"), py::arg("q"), py::arg("dq"), py::arg("tau"),
      py::arg("gravity") = Vector2(0.0, -9.81), py::arg("h_tip") = Vector3::Zero().eval(),
      "q̈ = M⁻¹(τ − c − g − D q̇ − Jᵀ h_tip) [rad/s²], shape (nq,).");
}

}  // namespace coop::python
