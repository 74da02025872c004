// Sweeps: coop._coop._run_sweep runs the C++ engine (GIL released); coop.sweep (sweep.py)
// wraps it and reads the table.

#include <pybind11/stl.h>

#include <atomic>
#include <filesystem>

#include "coop/sweep/sweep_runner.hpp"
#include "coop/sweep/sweep_spec.hpp"
#include "expose.hpp"

namespace py = pybind11;

namespace coop::python {

void expose_sweep(py::module_& m) {
  py::register_exception<SweepFolderError>(m, "SweepFolderError", PyExc_RuntimeError);
  m.def(
      "_run_sweep",
      [](const std::string& text, const std::string& source, const std::string& out, int jobs,
         bool resume, bool keep_runs) {
        const SweepSpec spec = parse_sweep(text, source);
        SweepOptions options;
        options.jobs = jobs;
        options.resume = resume;
        options.keep_runs = keep_runs;
        SweepOutcome outcome;
        {
          py::gil_scoped_release release;
          outcome = run_sweep(spec, out, options);
        }
        py::dict d;
        d["points"] = spec.point_count();
        d["runs"] = spec.runs;
        d["parameters"] = spec.parameter_names();
        d["ran"] = outcome.ran;
        d["resumed"] = outcome.resumed;
        d["wall_time"] = outcome.wall_time_s;
        return d;
      },
      py::arg("text"), py::arg("source"), py::arg("out"), py::arg("jobs") = 0,
      py::arg("resume") = false, py::arg("keep_runs") = false,
      "Runs a sweep given as YAML text (source names it and resolves its scenario path) into "
      "the folder out; see coop.sweep.");
}

}  // namespace coop::python
