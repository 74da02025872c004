// The elastic object of docs/model.md §3.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "coop/object/elastic_object.hpp"
#include "expose.hpp"

namespace py = pybind11;

namespace coop::python {

void expose_object(py::module_& m) {
  py::enum_<ObjectType>(m, "ObjectType")
      .value("none", ObjectType::kNone)
      .value("elastic", ObjectType::kElastic)
      .value("rigid", ObjectType::kRigid);

  py::class_<ElasticObjectModel>(m, "ElasticObjectModel",
                                 "Massless elastic object between two contacts (docs/model.md §3).")
      .def(py::init([](ObjectType type, const Vector3& stiffness, double length) {
             ElasticObjectModel o{type, stiffness, length, kPi, std::nullopt};
             o.validate();
             return o;
           }),
           py::arg("type") = ObjectType::kElastic, py::arg("stiffness") = Vector3::Zero().eval(),
           py::arg("length") = 0.0)
      .def_readwrite("type", &ElasticObjectModel::type)
      .def_readwrite("stiffness", &ElasticObjectModel::stiffness,
                     "(k_x [N/m], k_y [N/m], k_φ [N m/rad]), shape (3,)")
      .def_readwrite("length", &ElasticObjectModel::length, "rest distance L [m]")
      .def_readwrite("rest_angle", &ElasticObjectModel::rest_angle, "θ̃ [rad]");

  m.def(
      "object_wrenches",
      [](const ElasticObjectModel& o, const Vector3& x_1, const Vector3& x_2) {
        const ObjectWrenches w = compute_object_wrenches(o, x_1, x_2);
        return py::make_tuple(w.h_1, w.h_2, w.energy);
      },
      py::arg("object"), py::arg("x_1"), py::arg("x_2"),
      "(h_1, h_2, V): wrenches (f_x, f_y, m) the hands exert on the object at contact poses "
      "x_1, x_2 (shape (3,) each), and the elastic energy V [J].");
  m.def("shift_wrench", &shift_wrench, py::arg("h"), py::arg("x"), py::arg("s"),
        "Moves wrench h at contact pose x to the hand-frame offset s (shape (2,)) "
        "(docs/model.md §8).");
}

}  // namespace coop::python
