// ancf._ancf: the compiled half of the Python package (python/ancf/ is the other half).

#include <pybind11/pybind11.h>

#include <ancf/ancf.h>

#include "bindings.h"

namespace py = pybind11;

PYBIND11_MODULE(_ancf, m) {
  m.doc() = "Planar ANCF beams: the C++ library's model, solvers and element kernels (docs/python.md).";
  m.attr("__version__") = ANCF_VERSION_STRING;
  // Bad input: a ValueError whose message starts with the item and field, as the CLI prints it.
  static py::exception<ancf::InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ancf::InputError& error) {
      PyErr_SetString(input_error.ptr(), error.what());
    }
  });
  ancf::python::BindElement(m);
  ancf::python::BindModel(m);
  ancf::python::BindSolvers(m);
}
