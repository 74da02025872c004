// Plant, simulator and recordings as dicts of numpy arrays.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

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
  d["wall_time"] = s.wall_time_s;
  return d;
}

void expose_sim(py::module_& m) {
  py::class_<PlantModel>(m, "PlantModel", "Arms and the actual object (spec §2–§3).")
      .def(py::init([](std::vector<ArmModel> arms, const ElasticObjectModel& object,
                       const Vector2& gravity) {
             PlantModel p{std::move(arms), object, gravity};
             p.validate();
             return p;
           }),
           py::arg("arms"), py::arg("object"), py::arg("gravity") = Vector2(0.0, -9.81))
      .def_readwrite("arms", &PlantModel::arms)
      .def_readwrite("object", &PlantModel::object)
      .def_readwrite("gravity", &PlantModel::gravity)
      .def_property_readonly("nq", &PlantModel::nq);

  m.def(
      "plant_derivative",
      [](const PlantModel& plant, const Eigen::VectorXd& x, const Eigen::VectorXd& tau) {
        if (x.size() != 2 * plant.nq() || tau.size() != plant.nq()) {
          throw std::invalid_argument("x must have size 2 nq and tau size nq");
        }
        PlantData d(plant);
        Eigen::VectorXd dx(x.size());
        plant_derivative(plant, d, x, tau, dx);
        return dx;
      },
      py::arg("plant"), py::arg("x"), py::arg("tau"),
      "ẋ for x = (q, q̇), shape (2 nq,), and joint torques tau, shape (nq,).");

  py::enum_<IntegratorType>(m, "IntegratorType")
      .value("rk4", IntegratorType::kRk4)
      .value("adaptive", IntegratorType::kAdaptive);

  py::class_<SimulationOptions>(m, "SimulationOptions")
      .def(py::init<>())
      .def_readwrite("duration", &SimulationOptions::duration, "[s]")
      .def_readwrite("integrator", &SimulationOptions::integrator)
      .def_readwrite("step", &SimulationOptions::step, "[s]")
      .def_readwrite("tolerance", &SimulationOptions::tolerance)
      .def_readwrite("min_step", &SimulationOptions::min_step, "[s]")
      .def_readwrite("output_step", &SimulationOptions::output_step, "[s]")
      .def_readwrite("control_period", &SimulationOptions::control_period, "[s], 0 = continuous")
      .def_readwrite("max_joint_speed", &SimulationOptions::max_joint_speed, "[rad/s]");

  py::class_<SimulationSetup>(m, "SimulationSetup")
      .def(py::init([](const PlantModel& plant, const ControllerSetup& controller,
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

  m.def("initial_state", &initial_state, py::arg("setup"), "x(0) = (q(0), q̇(0)), shape (2 nq,).");

  m.def(
      "simulate",
      [](const SimulationSetup& setup, const ControllerParams& params) {
        SimulationStats stats;
        Recording rec;
        {
          py::gil_scoped_release release;
          rec = simulate(setup, params, &stats);
        }
        return py::make_tuple(to_python(rec), to_python(stats));
      },
      py::arg("setup"), py::arg("params"),
      "(signals, stats): signals maps each CSV column name (docs/output.md) to an array of "
      "shape (rows,); stats has steps, rejected_steps, rhs_evaluations, wall_time [s]. "
      "Raises coop.SimulationError on divergence.");
}

}  // namespace coop::python
