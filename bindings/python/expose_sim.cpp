// Plant, simulator and recordings as dicts of numpy arrays.

#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <string_view>
#include <tuple>

#include "coop/io/results.hpp"
#include "coop/sim/simulator.hpp"
#include "expose.hpp"
#include "recording.hpp"

namespace py = pybind11;

namespace coop::python {

py::dict to_python(const Recording& rec) {
  py::dict out;
  const auto rows = static_cast<py::ssize_t>(rec.rows());
  for (std::size_t c = 0; c < rec.columns.size(); ++c) {
    py::array_t<double> a(rows);
    auto v = a.mutable_unchecked<1>();
    for (py::ssize_t r = 0; r < rows; ++r) v(r) = rec.at(static_cast<std::size_t>(r), c);
    out[py::str(rec.columns[c])] = a;
  }
  return out;
}

py::dict to_python(const SimulationStats& s) {
  py::dict d;
  d["steps"] = s.steps;
  d["rejected_steps"] = s.rejected_steps;
  d["rhs_evaluations"] = s.rhs_evaluations;
  d["jacobians"] = s.jacobians;
  d["decompositions"] = s.decompositions;
  d["wall_time"] = s.wall_time_s;
  // per joint, stacked order (summary.json names the joints): three fields of each counter
  const auto per_joint = [](const auto& counters, const char* a, const char* b, const char* c,
                            auto fields) {
    py::list out;
    for (const auto& z : counters) {
      const auto [x, y, w] = fields(z);
      py::dict e;
      e[a] = x;
      e[b] = y;
      e[c] = w;
      out.append(e);
    }
    return out;
  };
  const auto excursion = [](const LimitExcursion& z) {
    return std::tuple{z.instants, z.first_time, z.peak};
  };
  d["position_limits"] = per_joint(s.position_limits, "instants", "first_time", "peak", excursion);
  d["velocity_limits"] = per_joint(s.velocity_limits, "instants", "first_time", "peak", excursion);
  d["torque_saturation"] = per_joint(s.torque_saturation, "instants", "first_time", "peak_ratio",
                                     [](const TorqueSaturation& z) {
                                       return std::tuple{z.instants, z.first_time, z.peak_ratio};
                                     });
  d["chatter"] =
      per_joint(s.chatter, "longest", "first_time", "amplitude", [](const SampledChatter& z) {
        return std::tuple{z.longest, z.first_time, z.amplitude};
      });
  return d;
}

Recording recording_from_python(const py::dict& signals, double min_task_singular_value,
                                RecordingForm form) {
  using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  Recording rec;
  rec.form = form;
  rec.min_task_singular_value = min_task_singular_value;
  std::vector<Array> columns;
  py::ssize_t rows = -1;
  for (const auto& [key, value] : signals) {
    const std::string name = py::str(key);
    Array a = Array::ensure(value);
    if (!a || a.ndim() != 1) {
      PyErr_Clear();
      throw std::invalid_argument(
          fmt::format("signals['{}']: expected a 1-D array of numbers", name));
    }
    if (rows >= 0 && a.shape(0) != rows) {
      throw std::invalid_argument(fmt::format("signals['{}']: {} values, but '{}' has {}", name,
                                              a.shape(0), rec.columns.front(), rows));
    }
    rows = a.shape(0);
    rec.columns.push_back(name);
    columns.push_back(std::move(a));
  }
  rec.values.reserve(static_cast<std::size_t>(std::max<py::ssize_t>(rows, 0)) * columns.size());
  for (py::ssize_t r = 0; r < rows; ++r) {
    for (const Array& a : columns) rec.values.push_back(a.at(r));
  }
  return rec;
}

SimulationStats stats_from_python(const py::handle& stats) {
  SimulationStats s;
  if (stats.is_none()) return s;
  const py::dict d = py::reinterpret_borrow<py::dict>(stats);
  auto count = [&d](const char* key) { return d.contains(key) ? d[key].cast<long>() : 0L; };
  s.steps = count("steps");
  s.rejected_steps = count("rejected_steps");
  s.rhs_evaluations = count("rhs_evaluations");
  s.jacobians = count("jacobians");
  s.decompositions = count("decompositions");
  s.wall_time_s = d.contains("wall_time") ? d["wall_time"].cast<double>() : 0.0;
  const auto excursions = [&d](const char* key) {
    std::vector<LimitExcursion> out;
    if (!d.contains(key)) return out;
    for (const py::handle& h : d[key]) {
      const py::dict e = py::reinterpret_borrow<py::dict>(h);
      out.push_back(
          {e["instants"].cast<long>(), e["first_time"].cast<double>(), e["peak"].cast<double>()});
    }
    return out;
  };
  s.position_limits = excursions("position_limits");
  s.velocity_limits = excursions("velocity_limits");
  if (d.contains("chatter")) {
    for (const py::handle& h : d["chatter"]) {
      const py::dict e = py::reinterpret_borrow<py::dict>(h);
      s.chatter.push_back({e["longest"].cast<long>(), e["first_time"].cast<double>(),
                           e["amplitude"].cast<double>()});
    }
  }
  if (d.contains("torque_saturation")) {
    for (const py::handle& h : d["torque_saturation"]) {
      const py::dict e = py::reinterpret_borrow<py::dict>(h);
      s.torque_saturation.push_back({e["instants"].cast<long>(), e["first_time"].cast<double>(),
                                     e["peak_ratio"].cast<double>()});
    }
  }
  return s;
}

py::object summary_entry(const std::string& name, const std::string& controller,
                         const Recording& rec, const SimulationStats& stats,
                         const HealthInputs* health) {
  RunSummary s = summarize(name, controller, rec, stats);
  if (health != nullptr) s.health = assess_health(rec, stats, *health);
  const py::object summary = py::module_::import("json").attr("loads")(to_summary_json("", {s}));
  return summary["runs"][py::str(name)];
}

namespace {

// Same bound as the scenario loader's simulation.duration / simulation.output_step limit.
constexpr double kMaxOutputRows = 1e7;

void require(bool ok, std::string_view field, std::string_view expected, double value) {
  if (!ok) {
    throw std::invalid_argument(
        fmt::format("SimulationOptions.{}: expected {}, got {}", field, expected, value));
  }
}

}  // namespace

void check_options(const SimulationOptions& o, std::size_t columns) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  require(positive(o.duration), "duration", "a finite number > 0", o.duration);
  require(positive(o.step), "step", "a finite number > 0", o.step);
  require(positive(o.tolerance), "tolerance", "a finite number > 0", o.tolerance);
  require(positive(o.min_step), "min_step", "a finite number > 0", o.min_step);
  require(positive(o.max_step), "max_step", "a finite number > 0", o.max_step);
  require(positive(o.output_step) && o.output_step <= o.duration, "output_step",
          fmt::format("a number > 0 and <= duration = {:g}", o.duration), o.output_step);
  const double rows = o.duration / o.output_step;
  if (rows > kMaxOutputRows) {
    throw std::invalid_argument(fmt::format(
        "SimulationOptions.output_step: duration / output_step = {:g} / {:g} = {:.0f} output "
        "rows; at most {:.0f} rows are allowed (increase output_step)",
        o.duration, o.output_step, rows, kMaxOutputRows));
  }
  require(
      std::isfinite(o.control_period) && o.control_period >= 0.0 && o.control_period <= o.duration,
      "control_period",
      fmt::format("a number >= 0 and <= duration = {:g} (0 for continuous control)", o.duration),
      o.control_period);
  require(positive(o.max_joint_speed), "max_joint_speed", "a finite number > 0", o.max_joint_speed);
  require(positive(o.max_force), "max_force", "a finite number > 0", o.max_force);
  require(positive(o.max_recorded_values), "max_recorded_values", "a finite number > 0",
          o.max_recorded_values);
  const double values = (std::floor(rows) + 1.0) * static_cast<double>(columns);
  if (values > o.max_recorded_values) {
    throw std::invalid_argument(
        fmt::format("SimulationOptions.max_recorded_values: the recording would hold {:.0f} values "
                    "(rows x columns), more than max_recorded_values = {:g}",
                    values, o.max_recorded_values));
  }
}

py::object simulation_error(const SimulationError& e, const std::string& run,
                            const std::string& controller) {
  const py::object type = py::module_::import("coop._coop").attr("SimulationError");
  const std::string text =
      run.empty() ? std::string(e.what()) : fmt::format("run '{}': {}", run, e.what());
  py::object err = type(text);
  err.attr("time") = e.time();
  err.attr("message") = std::string(e.what());
  err.attr("run") = run.empty() ? py::object(py::none()) : py::object(py::str(run));
  err.attr("partial") = to_python(e.partial());
  err.attr("stats") = to_python(e.stats());
  err.attr("summary") =
      summary_entry(run.empty() ? "run" : run, controller, e.partial(), e.stats());
  PyErr_SetObject(type.ptr(), err.ptr());
  return err;
}

namespace {

IntegratorType integrator_from(const py::handle& value) {
  if (py::isinstance<py::str>(value)) {
    const std::string name = py::str(value);
    if (name == "rk4") return IntegratorType::kRk4;
    if (name == "adaptive" || name == "dopri5") return IntegratorType::kAdaptive;
    if (name == "radau") return IntegratorType::kRadau;
    throw std::invalid_argument(fmt::format(
        "SimulationOptions.integrator: expected one of rk4, adaptive (dopri5), radau; got {}",
        name));
  }
  return value.cast<IntegratorType>();
}

std::string_view integrator_name(IntegratorType type) {
  switch (type) {
    case IntegratorType::kRk4: return "rk4";
    case IntegratorType::kAdaptive: return "adaptive";
    case IntegratorType::kRadau: return "radau";
  }
  return "unknown";
}

}  // namespace

void expose_sim(py::module_& m) {
  m.def(
      "plant_derivative",
      [](const SystemModel& plant, const Eigen::VectorXd& x, const Eigen::VectorXd& tau) {
        if (x.size() != 2 * plant.nq() || tau.size() != plant.nq()) {
          throw std::invalid_argument("x must have size 2 nq and tau size nq");
        }
        SystemData d(plant);
        Eigen::VectorXd dx(x.size());
        plant_derivative(plant, d, x, tau, dx);
        return dx;
      },
      py::arg("plant"), py::arg("x"), py::arg("tau"),
      "ẋ for x = (q, q̇), shape (2 nq,), and joint torques tau, shape (nq,).");

  // "dopri5" names the same Dormand–Prince 5(4) integrator as "adaptive" (scenario key
  // simulation.integrator accepts both).
  py::enum_<IntegratorType>(m, "IntegratorType")
      .value("rk4", IntegratorType::kRk4, "fixed-step classical Runge–Kutta")
      .value("adaptive", IntegratorType::kAdaptive, "error-controlled Dormand–Prince 5(4)")
      .value("dopri5", IntegratorType::kAdaptive, "alias of adaptive")
      .value("radau", IntegratorType::kRadau, "implicit Radau IIA order 5 (stiff)");

  const SimulationOptions defaults;
  py::class_<SimulationOptions>(m, "SimulationOptions",
                                "Options of a simulation run (scenario key `simulation`, "
                                "docs/scenario.md). Every field is a keyword argument.")
      .def(py::init([](double duration, const py::object& integrator, double step, double tolerance,
                       double min_step, double max_step, double output_step, double control_period,
                       double max_joint_speed, double max_force, double max_recorded_values) {
             SimulationOptions o;
             o.duration = duration;
             o.integrator = integrator_from(integrator);
             o.step = step;
             o.tolerance = tolerance;
             o.min_step = min_step;
             o.max_step = max_step;
             o.output_step = output_step;
             o.control_period = control_period;
             o.max_joint_speed = max_joint_speed;
             o.max_force = max_force;
             o.max_recorded_values = max_recorded_values;
             return o;
           }),
           py::kw_only(), py::arg("duration") = defaults.duration,
           py::arg("integrator") = defaults.integrator, py::arg("step") = defaults.step,
           py::arg("tolerance") = defaults.tolerance, py::arg("min_step") = defaults.min_step,
           py::arg("max_step") = defaults.max_step, py::arg("output_step") = defaults.output_step,
           py::arg("control_period") = defaults.control_period,
           py::arg("max_joint_speed") = defaults.max_joint_speed,
           py::arg("max_force") = defaults.max_force,
           py::arg("max_recorded_values") = defaults.max_recorded_values,
           "integrator: an IntegratorType or one of 'rk4', 'adaptive', 'dopri5', 'radau'")
      .def_readwrite("duration", &SimulationOptions::duration, "horizon [s]")
      .def_property(
          "integrator", [](const SimulationOptions& o) { return o.integrator; },
          [](SimulationOptions& o, const py::object& v) { o.integrator = integrator_from(v); },
          "IntegratorType (assign an IntegratorType or its name)")
      .def_readwrite("step", &SimulationOptions::step,
                     "RK4 step; initial step of adaptive and radau [s]")
      .def_readwrite("tolerance", &SimulationOptions::tolerance,
                     "adaptive, radau: relative and absolute error tolerance")
      .def_readwrite("min_step", &SimulationOptions::min_step,
                     "adaptive, radau: smallest step before giving up [s]")
      .def_readwrite("max_step", &SimulationOptions::max_step, "radau: largest step [s]")
      .def_readwrite("output_step", &SimulationOptions::output_step, "recording period [s]")
      .def_readwrite("control_period", &SimulationOptions::control_period,
                     "zero-order-hold period [s], 0 = continuous control")
      .def_readwrite("max_joint_speed", &SimulationOptions::max_joint_speed,
                     "|q̇| beyond this is divergence [rad/s]")
      .def_readwrite("max_force", &SimulationOptions::max_force,
                     "a contact force |f_i| beyond this is divergence [N]")
      .def_readwrite("max_recorded_values", &SimulationOptions::max_recorded_values,
                     "largest recording, rows × columns")
      .def(
          "validate",
          [](const SimulationOptions& o, const SystemModel& plant) {
            check_options(o, recording_columns(plant).size());
          },
          py::arg("plant"),
          "Raises ValueError naming the first field `coop run` would reject for this plant.")
      .def("__repr__", [](const SimulationOptions& o) {
        return fmt::format(
            "SimulationOptions(duration={}, integrator='{}', step={}, tolerance={}, "
            "min_step={}, max_step={}, output_step={}, control_period={}, max_joint_speed={}, "
            "max_force={}, max_recorded_values={})",
            o.duration, integrator_name(o.integrator), o.step, o.tolerance, o.min_step, o.max_step,
            o.output_step, o.control_period, o.max_joint_speed, o.max_force, o.max_recorded_values);
      });

  py::class_<SimulationSetup>(m, "SimulationSetup")
      .def(py::init([](const SystemModel& plant, const ControllerSetup& controller,
                       const SimulationOptions& options, const Eigen::VectorXd& q0,
                       const Eigen::VectorXd& dq0) {
             return SimulationSetup{plant, controller, options, q0, dq0};
           }),
           py::arg("plant"), py::arg("controller"), py::arg("options") = SimulationOptions(),
           py::arg("q0") = Eigen::VectorXd(), py::arg("dq0") = Eigen::VectorXd(),
           "q0, dq0: stacked initial state, shape (nq,), or empty for q̄(0) and zero velocity")
      .def_readwrite("plant", &SimulationSetup::plant)
      .def_readwrite("controller", &SimulationSetup::controller)
      .def_readwrite("options", &SimulationSetup::options)
      .def_readwrite("q0", &SimulationSetup::q0)
      .def_readwrite("dq0", &SimulationSetup::dq0);

  m.def("initial_state", &initial_state<Planar>, py::arg("setup"),
        "x(0) = (q(0), q̇(0)), shape (2 nq,).");

  m.def(
      "simulate",
      [](const SimulationSetup& setup, const ControllerParams& params) {
        return simulate_to_python(setup, params);
      },
      py::arg("setup"), py::arg("params"),
      "(signals, stats): signals maps each CSV column name (docs/output.md) to an array of "
      "shape (rows,); stats has steps, rejected_steps, rhs_evaluations, jacobians, "
      "decompositions, wall_time [s]. Raises ValueError for options `coop run` would reject "
      "(naming the field) or parameters the controller rejects, coop.SimulationError when the "
      "simulation stops early (divergence, step-size underflow, failed kinematic inversion).");
}

}  // namespace coop::python
