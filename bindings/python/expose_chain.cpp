// Spatial arms from URDF: coop.load_arm() returns an Arm with its kinematics and dynamics as
// numpy-returning methods (include/coop/arm/urdf.hpp, chain_algorithms.hpp).

#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/arm/planar_chain.hpp"
#include "coop/arm/urdf.hpp"
#include "coop/planning/chain_ik_search.hpp"
#include "expose.hpp"
#include "spatial_arm.hpp"

namespace py = pybind11;

namespace coop::python {

namespace {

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
          "name", [](const SpatialArm& a) { return a.model().name; },
          "the arm's name (a scenario's arms[i].name; empty for load_arm())")
      .def_property_readonly(
          "limits",
          [](const SpatialArm& a) {
            // One row per joint: lower, upper [rad or m], velocity [rad/s or m/s], effort
            // [N·m or N]; ±inf where the URDF gives none.
            Eigen::MatrixXd L(a.nq(), 4);
            for (int k = 0; k < a.nq(); ++k) {
              const JointLimits& l = a.model().joints[static_cast<std::size_t>(k)].limits;
              L.row(k) << l.lower, l.upper, l.velocity, l.effort;
            }
            return L;
          },
          "nq × 4: each joint's lower, upper, velocity and effort limit (±inf where none)")
      .def_property_readonly("joint_names",
                             [](const SpatialArm& a) {
                               std::vector<std::string> names;
                               for (const ChainJoint<Spatial>& j : a.model().joints)
                                 names.push_back(j.name);
                               return names;
                             })
      .def_property_readonly("total_mass",
                             [](const SpatialArm& a) { return total_mass(a.model()); })
      .def_property_readonly("gravity", &SpatialArm::gravity)
      .def("mass_matrix", &SpatialArm::mass_matrix, py::arg("q"), "M(q), nq × nq")
      .def("bias", &SpatialArm::bias, py::arg("q"), py::arg("dq"), "c(q, q̇) + g(q), no friction")
      .def("gravity_torques", &SpatialArm::gravity_torques, py::arg("q"), "g(q)")
      .def("forward_dynamics", &SpatialArm::forward_dynamics, py::arg("q"), py::arg("dq"),
           py::arg("tau"), "q̈ = M⁻¹(τ − c − g), no friction")
      .def("tip_pose", &SpatialArm::tip_pose, py::arg("q"),
           "4 × 4 world transform of the tip frame (tool included)")
      .def("jacobian", &SpatialArm::jacobian, py::arg("q"),
           "6 × nq tip Jacobian, world-aligned, at the tip origin, linear rows first")
      .def(
          "manipulability",
          [](const SpatialArm& a, const Eigen::VectorXd& q) {
            if (q.size() != a.nq()) throw std::invalid_argument("q must have size nq");
            ChainIkData<Spatial> data(a.model());
            return null_space_objective(a.model(), data, q, NullSpaceObjective::kManipulability);
          },
          py::arg("q"), "w = √det(J Jᵀ) of the tip Jacobian at q [Yoshikawa 1985]")
      .def(
          "inverse_kinematics",
          [](const SpatialArm& a, const Eigen::Matrix4d& pose, std::optional<Eigen::VectorXd> seed,
             int restarts, double tolerance, bool respect_limits, unsigned random_seed,
             bool full) -> py::object {
            if (seed && seed->size() != a.nq()) {
              throw std::invalid_argument(
                  fmt::format("seed must have size nq = {}, got {}", a.nq(), seed->size()));
            }
            if (restarts < 0) throw std::invalid_argument("restarts must be >= 0");
            ChainIkSearchOptions options;
            options.restarts = restarts;
            options.random_seed = random_seed;
            options.ik.tolerance = tolerance;
            options.ik.respect_limits = respect_limits;
            const Pose<Spatial> X_ref = pose_from_matrix(pose);
            const ChainIkSolution s =
                search_chain_ik(a.model(), X_ref, seed ? &*seed : nullptr, options);
            if (full) {
              py::dict d;
              d["q"] = s.q;
              d["converged"] = s.converged();
              d["status"] = std::string(to_string(s.result.status));
              d["error"] = s.result.error_norm;
              d["iterations"] = s.result.iterations;
              d["manipulability"] = s.manipulability;
              d["limit_margin"] = s.limit_margin;
              d["limit_joint"] =
                  s.limit_joint < 0
                      ? py::object(py::none())
                      : py::object(py::str(
                            a.model().joints[static_cast<std::size_t>(s.limit_joint)].name));
              d["attempts"] = s.attempts;
              d["solutions"] = s.solutions;
              return d;
            }
            if (!s.converged()) {
              throw std::invalid_argument(fmt::format(
                  "inverse_kinematics: no solution{} in {} attempt(s); the best ended with {} "
                  "(error {:.3g} m or rad); the pose is {:.4g} m from joint 1, which reaches "
                  "{:.4g} m",
                  respect_limits ? " within the joint limits" : "", s.attempts,
                  to_string(s.result.status), s.result.error_norm,
                  (X_ref.p - chain_reach_origin(a.model())).norm(), chain_reach(a.model())));
            }
            return py::cast(s.q);
          },
          py::arg("pose"), py::arg("seed") = py::none(), py::arg("restarts") = 32,
          py::arg("tolerance") = 1e-10, py::arg("respect_limits") = true,
          py::arg("random_seed") = 0, py::arg("full") = false,
          "Joint positions q with tip_pose(q) = pose (4 × 4, world frame) by damped Newton "
          "within the joint limits: from `seed` if given (its branch, if it converges), else "
          "from `restarts` postures spread over the joint ranges, keeping the solution of "
          "largest manipulability (coop::search_chain_ik; deterministic for a random_seed). "
          "Raises ValueError when no attempt converged; full=True returns a dict instead (q, "
          "converged, status, error, iterations, manipulability, limit_margin, limit_joint, "
          "attempts, solutions).");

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
