// One element for research: energy, internal force and tangent stiffness at a given nodal
// vector e (8 values: r(0), r'(0), r(l), r'(l)), its mass matrix, the formulations.

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <ancf/element/beam_element.h>

#include "bindings.h"

namespace py = pybind11;

namespace ancf::python {

void BindElement(py::module_& m) {
  m.def("formulations", &AvailableFormulations,
        "(formulation, quadrature) pairs with generated kernels; the first rule of each is its default.");
  py::class_<BeamElement>(m, "Element", R"(One planar ANCF beam element (docs/formulation.md).

Element(length, EA, EI, rhoA=0, formulation="chord_frame", quadrature="", reference_strain=0,
reference_curvature=0) validates its parameters (InputError naming the field). The internal force
is +dU/de and the stiffness d2U/de2.)")
      .def(py::init([](double length, double EA, double EI, double rhoA, const std::string& formulation,
                       const std::string& quadrature, double reference_strain, double reference_curvature) {
             ElementParameters p;
             p.length = length;
             p.EA = EA;
             p.EI = EI;
             p.rhoA = rhoA;
             p.formulation = formulation;
             p.quadrature = quadrature;
             p.reference_strain = reference_strain;
             p.reference_curvature = reference_curvature;
             return BeamElement::Create(p);
           }),
           py::arg("length"), py::arg("EA"), py::arg("EI"), py::arg("rhoA") = 0.0,
           py::arg("formulation") = "chord_frame", py::arg("quadrature") = "", py::arg("reference_strain") = 0.0,
           py::arg("reference_curvature") = 0.0)
      .def_property_readonly("formulation", [](const BeamElement& e) { return e.parameters().formulation; })
      .def_property_readonly("quadrature", [](const BeamElement& e) { return e.parameters().quadrature; })
      .def_property_readonly("length", [](const BeamElement& e) { return e.parameters().length; })
      .def("energy", &BeamElement::Energy, py::arg("e"), "Strain energy U(e).")
      .def(
          "force",
          [](const BeamElement& element, const Vector8& e) {
            Vector8 force;
            element.EnergyForce(e, &force);
            return force;
          },
          py::arg("e"), "Internal force dU/de (8 values).")
      .def(
          "stiffness",
          [](const BeamElement& element, const Vector8& e) {
            Vector8 force;
            Matrix8 stiffness;
            element.EnergyForceStiffness(e, &force, &stiffness);
            return stiffness;
          },
          py::arg("e"), "Tangent stiffness d2U/de2 (8 x 8, symmetric).")
      .def(
          "energy_force_stiffness",
          [](const BeamElement& element, const Vector8& e) {
            Vector8 force;
            Matrix8 stiffness;
            const double U = element.EnergyForceStiffness(e, &force, &stiffness);
            return py::make_tuple(U, force, stiffness);
          },
          py::arg("e"), "(U, dU/de, d2U/de2) from one kernel call.")
      .def("mass_matrix", &BeamElement::MassMatrix, "The constant mass matrix (8 x 8, Eq. 8).");
  m.def("rigid_placement", &RigidPlacement, py::arg("x0"), py::arg("y0"), py::arg("theta"), py::arg("length"),
        "Nodal vector of an element of the given length placed rigidly at (x0, y0), turned by theta.");
}

}  // namespace ancf::python
