// Scenario files and whole runs; ScenarioError and SimulationError as Python exceptions.

#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <filesystem>
#include <limits>
#include <optional>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/control/controller.hpp"
#include "coop/io/results.hpp"
#include "coop/io/results_folder.hpp"
#include "coop/io/scenario.hpp"
#include "coop/sim/simulator.hpp"
#include "expose.hpp"
#include "recording.hpp"
#include "system.hpp"

namespace py = pybind11;

namespace coop::python {

namespace {

// The run of that name. @throws std::invalid_argument (ValueError) naming the runs there are
const RunSpec& run_named(const Scenario& s, const std::string& name) {
  std::string known;
  for (const RunSpec& r : s.runs) {
    if (r.name == name) return r;
    known += (known.empty() ? "" : ", ") + r.name;
  }
  throw std::invalid_argument(
      fmt::format("{}: no run named '{}' (runs: {})", s.source, name, known));
}

// One list per arm of the scenario (file order, either form): `value(joint)` for each joint.
template <class T, class Value>
std::vector<std::vector<T>> per_joint(const Scenario& s, Value value) {
  std::vector<std::vector<T>> out;
  const auto collect = [&](const auto& arms) {
    for (const auto& arm : arms) {
      std::vector<T>& row = out.emplace_back();
      for (const auto& joint : arm.joints) row.push_back(value(joint));
    }
  };
  if (s.spatial) {
    collect(s.spatial->plant.arms);
  } else {
    collect(s.plant.arms);
  }
  return out;
}

// One run's result dict of coop.run(): signals, stats, summary (with the health verdict) and,
// for a run that stopped early with keep_failures, what it recorded and why it stopped.
template <class Simulate>
py::dict run_entry(const std::string& name, const std::string& controller,
                   const HealthInputs& health, bool keep_failures, Simulate&& simulate_run) {
  py::dict d;
  d["name"] = name;
  d["controller"] = controller;
  SimulationStats stats;
  Recording rec;
  try {
    rec = simulate_run(stats);
  } catch (const SimulationError& e) {
    if (!keep_failures) {
      python::simulation_error(e, name, controller);
      throw py::error_already_set();
    }
    d["form"] = to_string(e.partial().form);
    d["signals"] = to_python(e.partial());
    d["stats"] = to_python(e.stats());
    d["summary"] = summary_entry(name, controller, e.partial(), e.stats());
    d["failed"] = std::string(e.what());
    d["failed_at"] = e.time();
    return d;
  }
  d["form"] = to_string(rec.form);
  d["signals"] = to_python(rec);
  d["stats"] = to_python(stats);
  d["summary"] = summary_entry(name, controller, rec, stats, &health);
  d["failed"] = py::none();
  d["failed_at"] = py::none();
  return d;
}

// A control law of one's own from Python, fn(t, q, dq, wrenches) -> tau, behind the controller
// interface: wrenches is n_arms × kDim, each hand's wrench on the object at its tip,
// world-aligned, force first (ControllerTpl::sense()). Not real-time: every update() calls
// Python. An exception in fn, or a tau of the wrong shape, stops the run (through `stop`) and is
// raised again by rethrow().
template <class S>
class CallableController final : public ControllerTpl<S> {
 public:
  CallableController(py::object law, std::string name)
      : law_(std::move(law)), name_(std::move(name)) {}

  void configure(const ControllerSetupTpl<S>& setup, const ControllerParams& /*params*/) override {
    wrenches_ = Eigen::MatrixXd::Zero(setup.model.n_arms(), S::kDim);
  }
  bool senses_wrenches() const noexcept override { return true; }
  void sense(const std::vector<typename S::Motion>& hand_wrenches) noexcept override {
    for (std::size_t i = 0; i < hand_wrenches.size(); ++i) {
      wrenches_.row(static_cast<Eigen::Index>(i)) = hand_wrenches[i].transpose();
    }
  }
  Status update(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>& dq,
                Eigen::Ref<Eigen::VectorXd> tau) noexcept override {
    tau.setZero();
    if (error_) return Status::kOk;
    try {
      const py::gil_scoped_acquire gil;
      const py::object out =
          law_(t, Eigen::VectorXd(q), Eigen::VectorXd(dq), Eigen::MatrixXd(wrenches_));
      const auto v = py::array_t<double, py::array::forcecast>::ensure(out);
      if (!v || v.ndim() != 1 || v.shape(0) != tau.size()) {
        PyErr_Clear();
        throw py::value_error(fmt::format(
            "run '{}': the control law returned {} at t = {:.9g} s; expected an array of shape "
            "({},), one torque per joint [N·m or N]",
            name_, py::repr(out).cast<std::string>(), t, tau.size()));
      }
      for (Eigen::Index k = 0; k < tau.size(); ++k) tau[k] = v.at(k);
    } catch (...) {
      error_ = std::current_exception();
      stop.store(true);
      tau.setZero();
    }
    return Status::kOk;
  }
  ControllerType type() const override { return ControllerType::kNone; }

  /// Raises the law's exception, if it failed: it stands for the simulation's outcome.
  void raise_if_failed() const {
    if (error_) std::rethrow_exception(error_);
  }

  std::atomic<bool> stop{false};

 private:
  py::object law_;
  std::string name_;
  Eigen::MatrixXd wrenches_;
  std::exception_ptr error_;
};

}  // namespace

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
      .def_readonly("controller", &RunSpec::controller)
      .def_readonly("model_keys", &RunSpec::model_keys,
                    "the run's own model (runs.<name>.model) as the file's keys, e.g. "
                    "'arms[1].model.mass_scale=1.2'; empty: the file's model");

  py::class_<Scenario>(m, "Scenario", "A validated scenario file (docs/scenario.md).")
      .def_readonly("source", &Scenario::source)
      .def_readonly("text", &Scenario::text, "the effective scenario as YAML")
      .def_property_readonly("is_spatial", &Scenario::is_spatial,
                             "space: spatial: plant, model, arms and object are then the spatial "
                             "system's (SpatialSystemModel, coop.Arm)")
      .def_property_readonly("is_object_space", &Scenario::is_object_space,
                             "the object-space form (space: spatial, or a planar task.object): "
                             "recorded with the object-space columns of docs/output.md")
      .def_property_readonly("n_arms", &Scenario::n_arms, "number of arms, either form")
      .def_property_readonly(
          "plant",
          [](const Scenario& s) {
            return s.spatial ? py::cast(s.spatial->plant) : py::cast(s.plant);
          },
          "the system as it is: SystemModel (planar) or SpatialSystemModel")
      .def_property_readonly(
          "model",
          [](const Scenario& s) {
            return s.spatial ? py::cast(s.spatial->model) : py::cast(s.model);
          },
          "the system as the controllers believe it is (SystemModel or SpatialSystemModel)")
      .def_property_readonly(
          "arms",
          [](const Scenario& s) {
            return s.spatial ? py::object(arms_of(s.spatial->plant)) : py::cast(s.plant.arms);
          },
          "the arms in file order: PlanarArm (planar) or coop.Arm (spatial)")
      .def_property_readonly(
          "object",
          [](const Scenario& s) {
            return s.spatial ? object_of(s.spatial->plant) : object_of(s.plant);
          },
          "the actual object: an elastic or rigid object model (planar or spatial), or None")
      .def_property_readonly(
          "model_length",
          [](const Scenario& s) {
            if (!s.spatial) return s.model.object.length;
            return s.spatial->model.object.type == ObjectType::kElastic
                       ? s.spatial->model.object.length
                       : std::numeric_limits<double>::quiet_NaN();
          },
          "L the controllers assume [m] (NaN for a spatial rigid object)")
      .def_property_readonly(
          "effort_limits",
          [](const Scenario& s) {
            // [N·m or N], inf where the arm's description gives none
            return per_joint<double>(s, [](const auto& joint) { return joint.limits.effort; });
          },
          "each arm's joint effort limits (list per arm, file order; inf where none is given)")
      .def_property_readonly(
          "prismatic_joints",
          [](const Scenario& s) {
            // a prismatic joint's effort is in N and its position in m (revolute: N·m, rad)
            return per_joint<bool>(
                s, [](const auto& joint) { return joint.type == JointType::kPrismatic; });
          },
          "whether each joint is prismatic (list per arm, file order)")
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
      .def(
          "controller_setup",
          [](const Scenario& s, const std::optional<std::string>& run) {
            const Scenario& b = run ? s.believed_by(run_named(s, *run)) : s;
            return s.spatial ? py::cast(b.spatial_controller_setup())
                             : py::cast(b.controller_setup());
          },
          py::arg("run") = py::none(),
          "The controllers' model and task: ControllerSetup or SpatialControllerSetup; with "
          "run (a name), as that run's controllers believe them (its own model:).")
      .def(
          "simulation_setup",
          [](const Scenario& s, const std::optional<std::string>& run) {
            if (!run) {
              return s.spatial ? py::cast(s.spatial_simulation_setup())
                               : py::cast(s.simulation_setup());
            }
            const RunSpec& r = run_named(s, *run);
            return s.spatial ? py::cast(s.spatial_simulation_setup(r))
                             : py::cast(s.simulation_setup(r));
          },
          py::arg("run") = py::none(),
          "The plant, controllers' setup, options and initial state of this scenario: "
          "SimulationSetup or SpatialSimulationSetup, for coop.simulate() and "
          "coop.initial_state(); with run (a name), the controllers' setup and start as that "
          "run's controllers believe them (its own model:).");

  m.def("load_scenario", &load_scenario, py::arg("path"),
        py::arg("overrides") = std::vector<std::string>(),
        "Reads and validates a scenario file; overrides are 'key.path=value' strings (as "
        "--set). Raises coop.ScenarioError (attributes file, line, column, key, message).");
  m.def("parse_scenario", &parse_scenario, py::arg("text"), py::arg("source") = "<string>",
        py::arg("overrides") = std::vector<std::string>(), "As load_scenario for YAML text.");

  m.def(
      "_run_scenario",
      [](const Scenario& s, const std::vector<std::string>& names, bool keep_failures) {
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
        for (const RunSpec& r : s.runs) {
          if (!names.empty() && std::find(names.begin(), names.end(), r.name) == names.end()) {
            continue;
          }
          out[py::str(r.name)] =
              run_entry(r.name, std::string(to_string(r.controller.type)), health_inputs(s, r),
                        keep_failures, [&](SimulationStats& stats) {
                          py::gil_scoped_release release;
                          return s.is_spatial()
                                     ? simulate(s.spatial_simulation_setup(r), r.controller, &stats)
                                     : simulate(s.simulation_setup(r), r.controller, &stats);
                        });
          if (!r.model_keys.empty()) {  // as summary.json has it
            py::dict summary = out[py::str(r.name)]["summary"];
            summary["model"] = r.model_keys;
          }
        }
        return out;
      },
      py::arg("scenario"), py::arg("runs"), py::arg("keep_failures"),
      "The simulations behind coop.run().");

  m.def(
      "_run_controller",
      [](const Scenario& s, const py::object& law, const std::string& name,
         const std::string& controller, bool keep_failures) {
        if (!PyCallable_Check(law.ptr())) {
          throw py::type_error("law: expected a callable fn(t, q, dq, wrenches) -> tau");
        }
        const HealthInputs health = health_inputs(s);
        const auto run = [&]<class S>(const SimulationSetupTpl<S>& setup) {
          CallableController<S> own(law, name);
          own.configure(setup.controller, ControllerParams{});
          return run_entry(name, controller, health, keep_failures, [&](SimulationStats& stats) {
            try {
              Recording rec = simulate(setup, own, &stats, &own.stop);
              own.raise_if_failed();
              return rec;
            } catch (const SimulationError&) {
              own.raise_if_failed();
              throw;
            }
          });
        };
        return s.is_spatial() ? run(s.spatial_simulation_setup()) : run(s.simulation_setup());
      },
      py::arg("scenario"), py::arg("law"), py::arg("name"), py::arg("controller"),
      py::arg("keep_failures"), "The simulation behind coop.run_controller().");

  m.def(
      "_write_results",
      [](const std::string& folder, const Scenario* scenario, const py::list& entries) {
        ResultsFolder out(folder, scenario);
        for (const py::handle& item : entries) {
          const py::dict entry = py::reinterpret_borrow<py::dict>(item);
          const std::string name = entry["name"].cast<std::string>();
          const py::object min_sv = entry["min_task_singular_value"];
          const Recording rec = recording_from_python(
              entry["signals"].cast<py::dict>(),
              min_sv.is_none() ? std::numeric_limits<double>::infinity() : min_sv.cast<double>(),
              entry["form"].cast<std::string>() == "object_space" ? RecordingForm::kObjectSpace
                                                                  : RecordingForm::kPaper);
          const py::object failed = entry["failed"];
          if (failed.is_none()) {
            out.add(name, entry["controller"].cast<std::string>(), rec,
                    stats_from_python(entry["stats"]));
          } else {
            out.add_failure(name, failed.cast<std::string>(), rec);
          }
        }
        out.finish();
        std::vector<std::string> written;
        for (const std::filesystem::path& p : out.written()) written.push_back(p.string());
        return written;
      },
      py::arg("folder"), py::arg("scenario"), py::arg("entries"),
      "The file writing behind coop.write_results().");
}

}  // namespace coop::python
