#pragma once
// Conversions of recordings and statistics to Python objects.

#include <pybind11/pybind11.h>

#include "coop/sim/simulator.hpp"

namespace coop::python {

pybind11::dict to_python(const Recording& rec);
pybind11::dict to_python(const SimulationStats& stats);

}  // namespace coop::python
