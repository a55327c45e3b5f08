#pragma once

// The Python module ancf._ancf, bound over the public C++ API only (<ancf/...>), so Python
// reaches nothing C++ users cannot. One registration function per layer; module.cc calls
// them in order.

#include <string>

#include <pybind11/pybind11.h>

#include <ancf/input_error.h>

namespace ancf::python {

void BindElement(pybind11::module_& m);
void BindModel(pybind11::module_& m);
void BindSolvers(pybind11::module_& m);

// The index of `name` in `names` (the enum value of that order), or an InputError at `path`
// listing the names there are.
template <size_t N>
int Choice(const std::string& name, const char* const (&names)[N], const std::string& path) {
  std::string known;
  for (size_t k = 0; k < N; ++k) {
    if (name == names[k]) return static_cast<int>(k);
    known += (k ? ", " : "") + std::string(names[k]);
  }
  throw InputError(path, "unknown value \"" + name + "\"; known: " + known);
}

}  // namespace ancf::python
