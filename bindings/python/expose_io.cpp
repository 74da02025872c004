// Scenario files and whole runs; ScenarioError and SimulationError as Python exceptions.

#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <filesystem>
#include <limits>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/io/results.hpp"
#include "coop/io/scenario.hpp"
#include "coop/sim/simulator.hpp"
#include "expose.hpp"
#include "recording.hpp"

namespace py = pybind11;

namespace coop::python {

void expose_io(py::module_& m) {
  static py::exception<ScenarioError> scenario_error(m, "ScenarioError", PyExc_ValueError);
  static py::exception<SimulationError> simulation_error_type(m, "SimulationError",
                                                              PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ScenarioError& e) {
      py::object err = py::reinterpret_borrow<py::object>(scenario_error.ptr())(e.what());
      err.attr("file") = e.file();
      err.attr("line") = e.line();
      err.attr("column") = e.column();
      err.attr("key") = e.key();
      err.attr("message") = e.message();
      PyErr_SetObject(scenario_error.ptr(), err.ptr());
    } catch (const SimulationError& e) {
      python::simulation_error(e, "", "");
    }
  });

  py::class_<RunSpec>(m, "RunSpec")
      .def_readonly("name", &RunSpec::name)
      .def_readonly("controller", &RunSpec::controller);

  py::class_<Scenario>(m, "Scenario", "A validated scenario file (docs/scenario.md).")
      .def_readonly("source", &Scenario::source)
      .def_readonly("text", &Scenario::text, "the effective scenario as YAML")
      .def_property_readonly("is_spatial", &Scenario::is_spatial,
                             "space: spatial; the planar fields (plant, model, arms, object, "
                             "reference) are then empty and coop.run() simulates the spatial "
                             "system")
      .def_property_readonly("is_object_space", &Scenario::is_object_space,
                             "the object-space form (space: spatial, or a planar task.object): "
                             "recorded with the object-space columns of docs/output.md")
      .def_property_readonly("n_arms", &Scenario::n_arms, "number of arms, either form")
      .def_readonly("plant", &Scenario::plant, "the system as it is (SystemModel)")
      .def_readonly("model", &Scenario::model,
                    "the system as the controllers believe it is (SystemModel)")
      .def_property_readonly(
          "arms", [](const Scenario& s) { return s.plant.arms; },
          "the arms (PlanarArm), in file order")
      .def_property_readonly(
          "object", [](const Scenario& s) { return s.plant.object; }, "the actual object")
      .def_property_readonly(
          "model_length", [](const Scenario& s) { return s.model.object.length; },
          "L the controllers assume [m]")
      .def_property_readonly(
          "effort_limits",
          [](const Scenario& s) {
            // One list per arm, in file order: each joint's effort limit [N·m or N], inf
            // where the arm's description gives none.
            std::vector<std::vector<double>> limits;
            const auto collect = [&](const auto& arms) {
              for (const auto& arm : arms) {
                std::vector<double>& row = limits.emplace_back();
                for (const auto& joint : arm.joints) row.push_back(joint.limits.effort);
              }
            };
            if (s.spatial) {
              collect(s.spatial->plant.arms);
            } else {
              collect(s.plant.arms);
            }
            return limits;
          },
          "each arm's joint effort limits (list per arm, file order; inf where none is given)")
      .def(
          "arm_frames",
          [](const Scenario& s, int arm, const Eigen::MatrixXd& Q) {
            // Per row of Q (one arm's joint positions): the world positions of the arm's
            // base, of each joint frame and of its tip, and the tip frame's orientation as a
            // unit quaternion (w, x, y, z). In the plane z = 0 and the tip turns about z.
            const auto frames = [&]<class S>(const std::vector<ChainModel<S>>& arms) {
              using Chain = ChainModel<S>;
              if (arm < 0 || arm >= static_cast<int>(arms.size())) {
                throw py::index_error(
                    fmt::format("arm {}: the scenario has {} arms", arm, arms.size()));
              }
              const Chain& model = arms[static_cast<std::size_t>(arm)];
              if (Q.cols() != model.nq()) {
                throw py::value_error(fmt::format("Q has {} columns, arm {} has {} joints",
                                                  Q.cols(), arm, model.nq()));
              }
              ChainData<S> data(model);
              const Eigen::Index n = model.nq() + 2;
              Eigen::MatrixXd points = Eigen::MatrixXd::Zero(Q.rows(), 3 * n);
              Eigen::MatrixXd quats(Q.rows(), 4);
              for (Eigen::Index r = 0; r < Q.rows(); ++r) {
                forward_kinematics(model, data, Q.row(r).transpose());
                for (Eigen::Index k = 0; k + 1 < n; ++k) {
                  points.row(r).segment(3 * k, S::kLinear) =
                      data.X_W[static_cast<std::size_t>(k)].p.transpose();
                }
                points.row(r).segment(3 * (n - 1), S::kLinear) = data.X_W_tip.p.transpose();
                Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
                R.topLeftCorner<S::kLinear, S::kLinear>() = data.X_W_tip.R;
                const Eigen::Quaterniond q(R);
                quats.row(r) << q.w(), q.x(), q.y(), q.z();
              }
              return py::make_tuple(points, quats);
            };
            return s.spatial ? frames(s.spatial->plant.arms) : frames(s.plant.arms);
          },
          py::arg("arm"), py::arg("Q"),
          "(points, quaternions) of arm `arm` (file order) at each row of Q (rows × nq): "
          "points rows × 3(nq + 2), base, joint frames and tip [m]; quaternions rows × 4 "
          "(w, x, y, z) of the tip frame, world frame")
      .def_property_readonly(
          "rigid_body",
          [](const Scenario& s) -> py::object {
            if (!s.spatial || s.spatial->plant.object.type != ObjectType::kRigid) {
              return py::none();
            }
            const Inertia<Spatial>& body = s.spatial->plant.rigid_object.inertia;
            py::dict d;
            d["mass"] = body.mass;
            d["com"] = Eigen::Vector3d(body.com);
            d["inertia"] = Eigen::Matrix3d(body.I_c);
            return d;
          },
          "the plant's rigid object of a spatial scenario, else None: dict of mass [kg], com "
          "and inertia about the centre of mass, object frame")
      .def_property_readonly(
          "up",
          [](const Scenario& s) {
            // −g/|g|; in the plane, or without gravity, the paper's y.
            Eigen::Vector3d g = Eigen::Vector3d::Zero();
            if (s.spatial) g = s.spatial->plant.gravity;
            if (g.norm() == 0.0) return Eigen::Vector3d(Eigen::Vector3d::UnitY());
            return Eigen::Vector3d(-g.normalized());
          },
          "the world's up direction, −g/|g| (planar scenarios: y)")
      .def_readonly("reference", &Scenario::reference)
      .def_readonly("simulation", &Scenario::simulation)
      .def_readonly("runs", &Scenario::runs)
      .def_property_readonly("run_names",
                             [](const Scenario& s) {
                               std::vector<std::string> n;
                               for (const RunSpec& r : s.runs) n.push_back(r.name);
                               return n;
                             })
      .def("controller_setup", &Scenario::controller_setup)
      .def("simulation_setup", &Scenario::simulation_setup,
           "The SimulationSetup of this scenario's plant, controllers' model and options.");

  m.def("load_scenario", &load_scenario, py::arg("path"),
        py::arg("overrides") = std::vector<std::string>(),
        "Reads and validates a scenario file; overrides are 'key.path=value' strings (as "
        "--set). Raises coop.ScenarioError (attributes file, line, column, key, message).");
  m.def("parse_scenario", &parse_scenario, py::arg("text"), py::arg("source") = "<string>",
        py::arg("overrides") = std::vector<std::string>(), "As load_scenario for YAML text.");

  m.def(
      "_run_scenario",
      [](const Scenario& s, const std::vector<std::string>& names, bool keep_failures) {
        const SimulationSetup setup = s.is_spatial() ? SimulationSetup{} : s.simulation_setup();
        const SpatialSimulationSetup spatial_setup =
            s.is_spatial() ? s.spatial_simulation_setup() : SpatialSimulationSetup{};
        std::string known;
        for (const RunSpec& r : s.runs) known += (known.empty() ? "" : ", ") + r.name;
        for (const std::string& n : names) {
          if (std::none_of(s.runs.begin(), s.runs.end(),
                           [&n](const RunSpec& r) { return r.name == n; })) {
            throw std::invalid_argument(
                fmt::format("{}: no run named '{}' (runs: {})", s.source, n, known));
          }
        }
        py::dict out;
        const HealthInputs health = health_inputs(s);
        for (const RunSpec& r : s.runs) {
          if (!names.empty() && std::find(names.begin(), names.end(), r.name) == names.end()) {
            continue;
          }
          const std::string controller(to_string(r.controller.type));
          py::dict d;
          d["name"] = r.name;
          d["controller"] = controller;
          SimulationStats stats;
          Recording rec;
          try {
            py::gil_scoped_release release;
            rec = s.is_spatial() ? simulate(spatial_setup, r.controller, &stats)
                                 : simulate(setup, r.controller, &stats);
          } catch (const SimulationError& e) {
            if (!keep_failures) {
              python::simulation_error(e, r.name, controller);
              throw py::error_already_set();
            }
            d["signals"] = to_python(e.partial());
            d["stats"] = to_python(e.stats());
            d["summary"] = summary_entry(r.name, controller, e.partial(), e.stats());
            d["failed"] = std::string(e.what());
            d["failed_at"] = e.time();
            out[py::str(r.name)] = d;
            continue;
          }
          d["signals"] = to_python(rec);
          d["stats"] = to_python(stats);
          d["summary"] = summary_entry(r.name, controller, rec, stats, &health);
          d["failed"] = py::none();
          d["failed_at"] = py::none();
          out[py::str(r.name)] = d;
        }
        return out;
      },
      py::arg("scenario"), py::arg("runs"), py::arg("keep_failures"),
      "The simulations behind coop.run().");

  m.def(
      "_write_results",
      [](const std::string& folder, const Scenario* scenario, const py::list& entries) {
        std::error_code ec;
        std::filesystem::create_directories(folder, ec);
        if (ec || !std::filesystem::is_directory(folder)) {
          throw std::invalid_argument(fmt::format("{}: cannot create the results folder: {}",
                                                  folder, ec ? ec.message() : "not a directory"));
        }
        const std::filesystem::path dir(folder);
        std::vector<RunSummary> summaries;
        std::vector<std::pair<std::string, std::string>> failures;
        std::vector<std::string> written;
        for (const py::handle& item : entries) {
          const py::dict entry = py::reinterpret_borrow<py::dict>(item);
          const std::string name = entry["name"].cast<std::string>();
          const std::string controller = entry["controller"].cast<std::string>();
          const py::object min_sv = entry["min_task_singular_value"];
          const Recording rec = recording_from_python(
              entry["signals"].cast<py::dict>(),
              min_sv.is_none() ? std::numeric_limits<double>::infinity() : min_sv.cast<double>());
          const SimulationStats stats = stats_from_python(entry["stats"]);
          const py::object failed = entry["failed"];
          const std::filesystem::path csv =
              dir / (name + (failed.is_none() ? ".csv" : ".partial.csv"));
          write_file_atomically(csv, to_csv(rec));
          written.push_back(csv.string());
          if (failed.is_none()) {
            summaries.push_back(summarize(name, controller, rec, stats));
            if (scenario != nullptr) {
              summaries.back().health = assess_health(rec, stats, health_inputs(*scenario));
            }
          } else {
            failures.emplace_back(name, failed.cast<std::string>());
          }
        }
        if (scenario != nullptr) {
          write_file_atomically(dir / "scenario.yaml", relocated_text(*scenario, dir));
          written.push_back((dir / "scenario.yaml").string());
        }
        write_file_atomically(
            dir / "summary.json",
            scenario != nullptr
                ? to_summary_json(scenario->source, summaries, failures, "", scenario->branches)
                : to_summary_json("", summaries, failures));
        written.push_back((dir / "summary.json").string());
        return written;
      },
      py::arg("folder"), py::arg("scenario"), py::arg("entries"),
      "The file writing behind coop.write_results().");
}

}  // namespace coop::python
