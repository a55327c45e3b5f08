#pragma once

// Time integration of M q'' + R(q, t) = 0 in the free coordinates of a Model, with the
// implicit generalized-alpha method (Chung & Hulbert 1993, in the form of Arnold & Bruls
// 2007, "Convergence of the generalized-alpha scheme for constrained mechanical systems"):
//
//   q_{n+1} = q_n + h v_n + h^2 (1/2 - beta) a_n + h^2 beta a_{n+1}
//   v_{n+1} = v_n + h (1 - gamma) a_n + h gamma a_{n+1}
//   (1 - alpha_m) a_{n+1} + alpha_m a_n = (1 - alpha_f) q''_{n+1} + alpha_f q''_n
//
// with alpha_m = (2 rho - 1)/(rho + 1), alpha_f = rho/(rho + 1), gamma = 1/2 + alpha_f -
// alpha_m, beta = (gamma + 1/2)^2 / 4 from the spectral radius at infinity rho (1: no
// numerical dissipation; 0: annihilates the highest frequencies in one step). Second order
// for every rho. Each step is a Newton solve on the exact tangent of the equation scaled by
// h^2 beta' (beta' = beta (1 - alpha_f)/(1 - alpha_m)): (M + h^2 beta' K) dq = -h^2 beta' r,
// so the iteration matrix stays well conditioned as h -> 0. The mass matrix is assembled once
// and its pattern is merged with K's once, so each iteration is a value-wise sum and a
// numeric factorization. A step whose Newton iteration fails is halved (down to
// min_time_step) and the step grows back after easy steps.
//
// The model's constraints are all linear and eliminated (model.h), so no multipliers are
// needed; loads are constant in time (load factor 1). Prescribed motions, time functions and
// nonlinear constraints are not handled here yet.

#include <functional>
#include <string>

#include <Eigen/Core>

#include "model/model.h"
#include "solvers/static_solver.h"

namespace ancf {

struct DynamicState {
  double t = 0;
  Eigen::VectorXd q, v, qdd;  // positions, velocities, accelerations
  Eigen::VectorXd a;          // the method's acceleration-like variable
};

struct DynamicSummary {
  StaticSummary::Status status = StaticSummary::Status::kNotConverged;
  std::string message;
  int steps = 0, rejected_steps = 0, iterations = 0;
  double time_reached = 0;
  double wall_time_seconds = 0;
  bool usable() const { return status == StaticSummary::Status::kConverged; }
};

// The dofs' velocities of the scene's initial rigid motion (scene.h, InitialMotion).
Eigen::VectorXd InitialVelocities(const Model& model);

// Integrates from (q0, v0) at t = 0 with consistent initial accelerations M q'' = -R(q0).
// `observe` sees the initial state and every accepted step. @throws InputError when a beam
// has no mass or follower loads are present.
DynamicSummary IntegrateGeneralizedAlpha(const Model& model, const DynamicOptions& options,
                                         const Eigen::VectorXd& q0, const Eigen::VectorXd& v0,
                                         const std::function<void(const DynamicState&)>& observe);

}  // namespace ancf
