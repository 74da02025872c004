// coop analyze from Python: coop._coop._analyze returns analysis.json's text; coop.analyze
// (analysis.py) parses it and writes the folder.

#include <pybind11/stl.h>

#include <fmt/format.h>

#include "coop/analysis/scenario_analysis.hpp"
#include "expose.hpp"

namespace py = pybind11;

namespace coop::python {

void expose_analysis(py::module_& m) {
  m.def(
      "_analyze",
      [](const Scenario& scenario, const std::vector<std::string>& runs,
         const std::vector<double>& at, double period) {
        std::vector<RunSpec> selected;
        for (const std::string& name : runs) {
          const RunSpec* found = nullptr;
          for (const RunSpec& r : scenario.runs) {
            if (r.name == name) found = &r;
          }
          if (found == nullptr) {
            std::string known;
            for (const RunSpec& r : scenario.runs) known += (known.empty() ? "" : ", ") + r.name;
            throw std::invalid_argument(
                fmt::format("runs: no run named '{}' (runs: {})", name, known));
          }
          selected.push_back(*found);
        }
        AnalysisOptions options;
        options.instants = at;
        options.period = period;
        std::string json;
        {
          py::gil_scoped_release release;
          json = to_analysis_json(analyze_scenario(scenario, selected, options));
        }
        return json;
      },
      py::arg("scenario"), py::arg("runs"), py::arg("at"), py::arg("period"),
      "analysis.json's text for the runs of a Scenario (all when runs is empty); see "
      "coop.analyze.");
}

}  // namespace coop::python
