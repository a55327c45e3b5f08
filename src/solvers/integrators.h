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

// The time of accepted steps: anchor + n h while the step h stays the same, so a fixed-step
// run's times are n h (one rounding) rather than a sum whose round-off grows with n; when h
// changes (a step cut or regrown, an adaptive scheme) the count restarts from the time reached.
class StepClock {
 public:
  // The time after a step of `step` from now.
  double After(double step) const { return step == h_ ? anchor_ + static_cast<double>(n_ + 1) * step : now_ + step; }
  // A step of `step` that reached `t` (After(step), or the end time) was accepted.
  void Accept(double step, double t) {
    if (step != h_) {
      anchor_ = now_;
      h_ = step;
      n_ = 0;
    }
    ++n_;
    now_ = t;
  }

 private:
  double anchor_ = 0, h_ = 0, now_ = 0;
  long n_ = 0;
};

// The rise of T + U over a trial step beyond its work, relative to the energy in play
// (EnergyBalance::StepRise): the implicit schemes cut a step whose rise is too large.
using EnergyRise = std::function<double(const DynamicState& to)>;

// @pre options.Validate() passed. `rise` may be null (no energy guard).
DynamicSummary IntegrateImplicit(const DynamicSystem& system, const DynamicOptions& options, const Eigen::VectorXd& q0,
                                 const Eigen::VectorXd& v0, const StepObserver& observe,
                                 const EnergyRise& rise = nullptr);
DynamicSummary IntegrateExplicit(const DynamicSystem& system, const DynamicOptions& options, const Eigen::VectorXd& q0,
                                 const Eigen::VectorXd& v0, const StepObserver& observe);

// Integrate on a system built by the caller, from (q0, v0): what tests and benchmarks use to
// start elsewhere than at the reference.
DynamicSummary IntegrateSystem(const DynamicSystem& system, const DynamicOptions& options, const Eigen::VectorXd& q0,
                               const Eigen::VectorXd& v0, const DynamicObserver& observe);

}  // namespace ancf
