// Planar arms: the paper's link table (ArmModel, Link), the planar chain it becomes
// (PlanarArm = ChainModel<Planar>), and its kinematics and dynamics as array-returning functions.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cmath>

#include "coop/arm/arm_model.hpp"
#include "coop/arm/chain_algorithms.hpp"
#include "coop/arm/planar_chain.hpp"
#include "coop/sim/plant.hpp"
#include "expose.hpp"

namespace py = pybind11;

namespace coop::python {

namespace {

using PlanarArm = ChainModel<Planar>;

void check_q(const PlanarArm& arm, const Eigen::VectorXd& v, const char* what) {
  if (v.size() != arm.nq()) {
    throw std::invalid_argument(std::string(what) + " must have size nq = " +
                                std::to_string(arm.nq()) + ", got " + std::to_string(v.size()));
  }
}

// The arm's workspace after forward kinematics at q.
ChainData<Planar> kinematics(const PlanarArm& arm, const Eigen::VectorXd& q) {
  check_q(arm, q, "q");
  ChainData<Planar> d(arm);
  forward_kinematics(arm, d, q);
  return d;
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

  py::class_<ArmModel>(m, "ArmModel",
                       "The paper's planar arm as a list of links (scenario key `links`); "
                       "every function taking a PlanarArm accepts it.")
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
      .def("validate", &ArmModel::validate, "Raises ValueError if the model is not physical.")
      .def("chain", &to_chain, "The PlanarArm (kinematic chain) of these links.");

  py::class_<PlanarArm>(m, "PlanarArm",
                        "A planar kinematic chain (ChainModel<Planar>): the arms of a scenario, "
                        "from `links` or from a URDF that moves in the x-y plane.")
      .def(py::init(&to_chain), py::arg("arm"), "The chain of an ArmModel.")
      .def_readonly("name", &PlanarArm::name)
      .def_property_readonly("nq", &PlanarArm::nq, "number of joints")
      .def_property_readonly(
          "joint_names",
          [](const PlanarArm& a) {
            std::vector<std::string> names;
            for (const ChainJoint<Planar>& j : a.joints) names.push_back(j.name);
            return names;
          })
      .def_property_readonly(
          "base",
          [](const PlanarArm& a) {
            // joint 1's frame at q = 0, as (x, y, angle)
            const Pose<Planar> X = a.base * a.joints.front().placement;
            return Vector3(X.p.x(), X.p.y(), std::atan2(X.R(1, 0), X.R(0, 0)));
          },
          "(x [m], y [m], angle [rad]) of joint 1's frame at q = 0, shape (3,)")
      .def_property_readonly(
          "links", [](const PlanarArm& a) { return to_arm_model(a).links; },
          "the link table (Link) of a chain with straight links; ValueError otherwise")
      .def_property_readonly(
          "damping",
          [](const PlanarArm& a) {
            std::vector<double> d;
            for (const ChainJoint<Planar>& j : a.joints) d.push_back(j.damping);
            return d;
          },
          "viscous friction of each joint [N m s/rad]")
      .def_property_readonly("total_mass", [](const PlanarArm& a) { return total_mass(a); },
                             "Σ m_k [kg]")
      .def_property_readonly("reach", [](const PlanarArm& a) { return chain_reach(a); },
                             "largest distance from joint 1 to the tip [m]")
      .def("validate", &PlanarArm::validate, "Raises ValueError if the model is not physical.");
  py::implicitly_convertible<ArmModel, PlanarArm>();

  m.def(
      "forward_kinematics",
      [](const PlanarArm& arm, const Eigen::VectorXd& q) {
        const ChainData<Planar> d = kinematics(arm, q);
        return tip_pose(arm, d, tip_angle_offset(arm), q);
      },
      py::arg("arm"), py::arg("q"),
      "Tip pose (p_x [m], p_y [m], φ [rad]), shape (3,), for joint angles q, shape (nq,); φ is "
      "not wrapped.");
  m.def(
      "joint_positions",
      [](const PlanarArm& arm, const Eigen::VectorXd& q) {
        const ChainData<Planar> d = kinematics(arm, q);
        Eigen::MatrixXd P(arm.nq() + 1, 2);
        for (int k = 0; k < arm.nq(); ++k) {
          P.row(k) = d.X_W[static_cast<std::size_t>(k + 1)].p.transpose();
        }
        P.row(arm.nq()) = d.X_W_tip.p.transpose();
        return P;
      },
      py::arg("arm"), py::arg("q"),
      "Joint origins and the tip in the world frame [m], shape (nq + 1, 2).");
  m.def(
      "jacobian",
      [](const PlanarArm& arm, const Eigen::VectorXd& q) {
        ChainData<Planar> d = kinematics(arm, q);
        return Eigen::MatrixXd(compute_tip_jacobian(arm, d));
      },
      py::arg("arm"), py::arg("q"), "Geometric Jacobian of the tip pose, shape (3, nq).");
  m.def(
      "mass_matrix",
      [](const PlanarArm& arm, const Eigen::VectorXd& q) {
        ChainData<Planar> d = kinematics(arm, q);
        return Eigen::MatrixXd(crba(arm, d));
      },
      py::arg("arm"), py::arg("q"), "Joint-space inertia M(q) [kg m²], shape (nq, nq).");
  m.def(
      "gravity_torques",
      [](const PlanarArm& arm, const Eigen::VectorXd& q, const Vector2& gravity) {
        ChainData<Planar> d = kinematics(arm, q);
        return Eigen::VectorXd(compute_gravity(arm, d, gravity));
      },
      py::arg("arm"), py::arg("q"), py::arg("gravity") = Vector2(0.0, -9.81),
      "g(q) [N m], shape (nq,); gravity [m/s²], shape (2,).");
  m.def(
      "bias_torques",
      [](const PlanarArm& arm, const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
         const Vector2& gravity) {
        ChainData<Planar> d = kinematics(arm, q);
        check_q(arm, dq, "dq");
        return Eigen::VectorXd(compute_bias(arm, d, dq, gravity));
      },
      py::arg("arm"), py::arg("q"), py::arg("dq"), py::arg("gravity") = Vector2(0.0, -9.81),
      "c(q, q̇) + g(q) [N m], shape (nq,).");
  m.def(
      "rnea",
      [](const PlanarArm& arm, const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
         const Eigen::VectorXd& ddq, const Vector2& gravity, const Vector3& h_tip) {
        ChainData<Planar> d = kinematics(arm, q);
        check_q(arm, dq, "dq");
        check_q(arm, ddq, "ddq");
        // The environment's wrench on the tip is −h_tip.
        return Eigen::VectorXd(rnea(arm, d, dq, ddq, gravity, Vector3(-h_tip)));
      },
      py::arg("arm"), py::arg("q"), py::arg("dq"), py::arg("ddq"),
      py::arg("gravity") = Vector2(0.0, -9.81), py::arg("h_tip") = Vector3::Zero().eval(),
      "Inverse dynamics τ = M q̈ + c + g + Jᵀ h_tip (no friction) [N m], shape (nq,); h_tip is "
      "the wrench (f_x, f_y, m) the tip exerts on the environment.");
  m.def(
      "forward_dynamics",
      [](const PlanarArm& arm, const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
         const Eigen::VectorXd& tau, const Vector2& gravity, const Vector3& h_tip) {
        ChainData<Planar> d = kinematics(arm, q);
        check_q(arm, dq, "dq");
        check_q(arm, tau, "tau");
        const JointVector tau_net = tau - joint_friction(arm, dq);
        return Eigen::VectorXd(
            coop::forward_dynamics(arm, d, dq, tau_net, gravity, Vector3(-h_tip)));
      },
      py::arg("arm"), py::arg("q"), py::arg("dq"), py::arg("tau"),
      py::arg("gravity") = Vector2(0.0, -9.81), py::arg("h_tip") = Vector3::Zero().eval(),
      "q̈ = M⁻¹(τ − c − g − τ_f(q̇) − Jᵀ h_tip) [rad/s²], shape (nq,), with the joint friction "
      "τ_f of the plant (docs/model.md §2).");
}

}  // namespace coop::python
