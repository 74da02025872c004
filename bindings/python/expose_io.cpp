// Scenario files and whole runs; ScenarioError and SimulationError as Python exceptions.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "coop/io/scenario.hpp"
#include "coop/sim/simulator.hpp"
#include "expose.hpp"
#include "recording.hpp"

namespace py = pybind11;

namespace coop::python {

void expose_io(py::module_& m) {
  static py::exception<ScenarioError> scenario_error(m, "ScenarioError", PyExc_ValueError);
  static py::exception<SimulationError> simulation_error(m, "SimulationError",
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
      py::object err = py::reinterpret_borrow<py::object>(simulation_error.ptr())(e.what());
      err.attr("time") = e.time();
      err.attr("partial") = to_python(e.partial());
      PyErr_SetObject(simulation_error.ptr(), err.ptr());
    }
  });

  py::class_<RunSpec>(m, "RunSpec")
      .def_readonly("name", &RunSpec::name)
      .def_readonly("controller", &RunSpec::controller);

  py::class_<Scenario>(m, "Scenario", "A validated scenario file (docs/scenario.md).")
      .def_readonly("source", &Scenario::source)
      .def_readonly("text", &Scenario::text, "the effective scenario as YAML")
      .def_readonly("plant", &Scenario::plant)
      .def_property_readonly("arms", [](const Scenario& s) { return s.plant.arms; })
      .def_property_readonly("object", [](const Scenario& s) { return s.plant.object; })
      .def_readonly("model_length", &Scenario::model_length, "L the controllers assume [m]")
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
      .def(
          "simulation_setup",
          [](const Scenario& s) {
            return SimulationSetup{s.plant, s.controller_setup(), s.simulation, s.initial.q,
                                   s.initial.dq};
          },
          "The SimulationSetup of this scenario's plant, controllers' model and options.");

  m.def("load_scenario", &load_scenario, py::arg("path"),
        py::arg("overrides") = std::vector<std::string>(),
        "Reads and validates a scenario file; overrides are 'key.path=value' strings (as "
        "--set). Raises coop.ScenarioError (attributes file, line, column, key, message).");
  m.def("parse_scenario", &parse_scenario, py::arg("text"), py::arg("source") = "<string>",
        py::arg("overrides") = std::vector<std::string>(), "As load_scenario for YAML text.");

  m.def(
      "run",
      [](const Scenario& s, const std::vector<std::string>& names) {
        const SimulationSetup setup{s.plant, s.controller_setup(), s.simulation, s.initial.q,
                                    s.initial.dq};
        for (const std::string& n : names) {
          if (std::none_of(s.runs.begin(), s.runs.end(),
                           [&n](const RunSpec& r) { return r.name == n; })) {
            throw std::invalid_argument("no run named '" + n + "'");
          }
        }
        py::dict out;
        for (const RunSpec& r : s.runs) {
          if (!names.empty() && std::find(names.begin(), names.end(), r.name) == names.end()) {
            continue;
          }
          SimulationStats stats;
          Recording rec;
          {
            py::gil_scoped_release release;
            rec = simulate(setup, r.controller, &stats);
          }
          py::dict d;
          d["signals"] = to_python(rec);
          d["stats"] = to_python(stats);
          out[py::str(r.name)] = d;
        }
        return out;
      },
      py::arg("scenario"), py::arg("runs") = std::vector<std::string>(),
      "Simulates the named runs (default: all) and returns {run: {'signals': {column: array}, "
      "'stats': {...}}}, columns as in the CSV files.");
}

}  // namespace coop::python
