// The _coop extension module: Python bindings of the coop library.

#include "expose.hpp"

PYBIND11_MODULE(_coop, m) {
  m.doc() = "coop: control and simulation of cooperative multi-arm robot systems";
  m.attr("__version__") = COOP_VERSION;
  coop::python::expose_arm(m);
  coop::python::expose_chain(m);
  coop::python::expose_object(m);
  coop::python::expose_cooperative(m);
  coop::python::expose_spatial(m);
  coop::python::expose_planning(m);
  coop::python::expose_control(m);
  coop::python::expose_sim(m);
  coop::python::expose_io(m);
  coop::python::expose_sweep(m);
  coop::python::expose_analysis(m);
}
