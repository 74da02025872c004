#pragma once
// Declarations of the per-module exposure functions of the _coop extension.

#include <pybind11/pybind11.h>

namespace coop::python {

void expose_arm(pybind11::module_& m);
void expose_chain(pybind11::module_& m);
void expose_object(pybind11::module_& m);
void expose_cooperative(pybind11::module_& m);
void expose_planning(pybind11::module_& m);
void expose_control(pybind11::module_& m);
void expose_sim(pybind11::module_& m);
void expose_io(pybind11::module_& m);
void expose_sweep(pybind11::module_& m);
void expose_analysis(pybind11::module_& m);
void expose_spatial(pybind11::module_& m);

}  // namespace coop::python
