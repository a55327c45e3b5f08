#pragma once

// The two families behind Integrate (time_integration.h): the implicit schemes
// (generalized-alpha, midpoint; implicit_integrators.cc) and the explicit ones (rk4, dopri5;
// explicit_runge_kutta.cc). Each calls `observe` with the initial state and every accepted
// step; the observer may fill the state's energy sample before the user sees it.

#include <functional>

#include <Eigen/Core>

#include <ancf/solvers/time_integration.h>

#include "dynamics/dynamic_system.h"

namespace ancf {

using StepObserver = std::function<void(DynamicState*)>;

// @pre options.Validate() passed.
DynamicSummary IntegrateImplicit(const DynamicSystem& system, const DynamicOptions& options, const Eigen::VectorXd& q0,
                                 const Eigen::VectorXd& v0, const StepObserver& observe);
DynamicSummary IntegrateExplicit(const DynamicSystem& system, const DynamicOptions& options, const Eigen::VectorXd& q0,
                                 const Eigen::VectorXd& v0, const StepObserver& observe);

// Integrate on a system built by the caller, from (q0, v0): what tests and benchmarks use to
// start elsewhere than at the reference.
DynamicSummary IntegrateSystem(const DynamicSystem& system, const DynamicOptions& options, const Eigen::VectorXd& q0,
                               const Eigen::VectorXd& v0, const DynamicObserver& observe);

}  // namespace ancf
