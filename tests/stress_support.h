#pragma once

// Shared by the stress suites (tests/stress_*_test.cc).

#include <functional>
#include <string>
#include <utility>

#include <Eigen/Core>

#include <ancf/model/model.h>
#include <ancf/solvers/time_integration.h>

namespace ancf::testing {

inline std::string Name(const std::pair<std::string, std::string>& formulation) {
  return formulation.first + "/" + formulation.second;
}

// Generalized-alpha (or the options' integrator) from the reference state and `initial`.
inline DynamicSummary RunGeneralizedAlpha(const Model& model, const DynamicOptions& options,
                                          const std::function<void(const DynamicState&)>& observe,
                                          const InitialMotion& initial = {}) {
  return Integrate(model, options, initial, observe);
}

}  // namespace ancf::testing
