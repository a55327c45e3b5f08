#pragma once

// Shared by the stress suites (tests/stress_*_test.cc): one entry point to generalized-alpha.
//
// The integrator's header moves from solvers/generalized_alpha.h (IntegrateGeneralizedAlpha)
// to solvers/time_integration.h (Integrate, generalized-alpha being the default
// DynamicOptions::integrator); the stress suites build against either.

#include <functional>
#include <string>
#include <utility>

#include <Eigen/Core>

#include "model/model.h"

#if __has_include("solvers/time_integration.h")
#include "solvers/time_integration.h"
#define ANCF_STRESS_INTEGRATE ::ancf::Integrate
#else
#include "solvers/generalized_alpha.h"
#define ANCF_STRESS_INTEGRATE ::ancf::IntegrateGeneralizedAlpha
#endif

namespace ancf::testing {

inline std::string Name(const std::pair<std::string, std::string>& formulation) {
  return formulation.first + "/" + formulation.second;
}

// Generalized-alpha from the reference state and the scene's initial motion.
inline DynamicSummary RunGeneralizedAlpha(const Model& model, const DynamicOptions& options,
                                          const std::function<void(const DynamicState&)>& observe) {
  return ANCF_STRESS_INTEGRATE(model, options, model.ReferenceDofs(), InitialVelocities(model), observe);
}

}  // namespace ancf::testing
