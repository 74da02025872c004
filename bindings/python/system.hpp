#pragma once
// A system model's parts as Python sees them, for either form (defined in expose_spatial.cpp).

#include <pybind11/pybind11.h>

#include "coop/cooperative/system_model.hpp"

namespace coop::python {

/// A model's object: its elastic or rigid object model (planar or spatial), or None.
template <class S>
pybind11::object object_of(const SystemModelTpl<S>& model);
/// A spatial model's arms as coop.Arm objects (with the model's gravity).
pybind11::list arms_of(const SpatialSystemModel& model);

}  // namespace coop::python
