#pragma once
// Conversions of recordings, statistics and summaries to Python objects; the checks and the
// exceptions shared by the simulation entry points.

#include <pybind11/pybind11.h>

#include <string>

#include "coop/io/health.hpp"
#include "coop/sim/simulator.hpp"

namespace coop::python {

/// {column: ndarray (rows,)}, columns in recording order.
pybind11::dict to_python(const Recording& rec);
/// {steps, rejected_steps, rhs_evaluations, jacobians, decompositions, wall_time}.
pybind11::dict to_python(const SimulationStats& stats);

/// The recording of a {column: 1-D array} mapping (all arrays of one length), columns in
/// mapping order. Raises ValueError naming the column that is not 1-D or has another length.
Recording recording_from_python(const pybind11::dict& signals, double min_task_singular_value,
                                RecordingForm form);
/// SimulationStats from a dict with the keys of to_python(stats); missing keys are 0.
SimulationStats stats_from_python(const pybind11::handle& stats);

/// The entry of summary.json for one run ({"controller", "h_r_initial", …, "rows"}), made by
/// coop::summarize and coop::to_summary_json exactly as `coop run` writes it; with `health`,
/// the run's health verdict too (a completed run).
pybind11::object summary_entry(const std::string& name, const std::string& controller,
                               const Recording& rec, const SimulationStats& stats,
                               const HealthInputs* health = nullptr);

/// Throws std::invalid_argument naming the first field of `options` that `coop run` would
/// reject for a recording of `columns` columns (the checks of the scenario loader's
/// `simulation` section).
void check_options(const SimulationOptions& options, std::size_t columns);

/// Sets the Python error coop.SimulationError for `e` (attributes time, message, partial,
/// stats, summary, run) and returns the exception object. `run` empty: no run name.
pybind11::object simulation_error(const SimulationError& e, const std::string& run,
                                  const std::string& controller);

/// coop.simulate(setup, params) of either form: the options checked as `coop run` does, the run
/// without the GIL, (signals, stats) or coop.SimulationError.
template <class S>
pybind11::tuple simulate_to_python(const SimulationSetupTpl<S>& setup,
                                   const ControllerParams& params) {
  check_options(setup.options, recording_columns(setup).size());
  SimulationStats stats;
  Recording rec;
  try {
    const pybind11::gil_scoped_release release;
    rec = simulate(setup, params, &stats);
  } catch (const SimulationError& e) {
    simulation_error(e, "", std::string(to_string(params.type)));
    throw pybind11::error_already_set();
  }
  return pybind11::make_tuple(to_python(rec), to_python(stats));
}

}  // namespace coop::python
