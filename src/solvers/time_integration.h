#pragma once

// Time integration of the equations of motion of a Model (dynamics/dynamic_system.h),
//     M q'' + F(q, q', t) + G(q)^T lambda = 0,    g(q, t) = 0,
// from (q0, v0) at t = 0. Four integrators (DynamicOptions::Integrator; docs/dynamics.md):
//
// generalized_alpha (Chung & Hulbert 1993, in the form of Arnold & Bruls 2007 for index-3
// constrained systems):
//   q_{n+1} = q_n + h v_n + h^2 (1/2 - beta) a_n + h^2 beta a_{n+1}
//   v_{n+1} = v_n + h (1 - gamma) a_n + h gamma a_{n+1}
//   (1 - alpha_m) a_{n+1} + alpha_m a_n = (1 - alpha_f) q''_{n+1} + alpha_f q''_n
// with the equations of motion and g = 0 enforced at t_{n+1}; alpha_m = (2 rho - 1)/(rho + 1),
// alpha_f = rho/(rho + 1), gamma = 1/2 + alpha_f - alpha_m, beta = (gamma + 1/2)^2 / 4 from the
// spectral radius at infinity rho (1: no numerical dissipation; 0: annihilates the highest
// frequencies in one step). Second order for every rho.
//
// midpoint: the implicit midpoint rule, q_{n+1} = q_n + h v_{n+1/2}, M (v_{n+1} - v_n) / h +
// F(q_{n+1/2}, v_{n+1/2}, t_{n+1/2}) = 0. Symplectic, second order, and it conserves every
// quadratic first integral exactly: the linear and angular momentum of a free body. No
// multiplier constraints.
//
// Both implicit schemes solve each step by Newton on the exact tangent (the damping's
// dependence on q aside), scaled so the iteration matrix M + s K + s_C C stays well
// conditioned as h -> 0, with the multipliers in a saddle-point system when there are
// multiplier constraints. A step whose Newton iteration fails is halved (down to
// min_time_step), and the step grows back after easy steps.
//
// rk4 (fixed step) and dopri5 (Dormand-Prince 5(4), adaptive, error per component against
// relative_tolerance |y| + absolute_tolerance scale): explicit, M factorized once, forces only
// (never a stiffness kernel). They need every constraint eliminated, and they estimate the
// highest frequency omega_max of the scene before starting (power iteration on M^-1 K with K
// applied as a difference of forces): rk4 refuses a step beyond its stability limit
// 2.8 / omega_max, and both refuse a run that would need more than max_steps steps.
//
// Every run stops with a message, keeping what it computed (observe has seen every accepted
// step), when a residual or step is not finite, Newton fails at the smallest step, a
// constraint drifts after a converged step, or max_steps is reached.

#include <functional>
#include <string>

#include <Eigen/Core>

#include "dynamics/dynamic_system.h"
#include "model/model.h"
#include "solvers/static_solver.h"

namespace ancf {

struct DynamicState {
  double t = 0;
  Eigen::VectorXd q, v, qdd;  // positions, velocities, accelerations
  Eigen::VectorXd a;          // generalized-alpha's acceleration-like variable
  Eigen::VectorXd lambda;     // multipliers (ConstraintSet row order); empty without constraints
};

struct DynamicSummary {
  StaticSummary::Status status = StaticSummary::Status::kNotConverged;
  std::string message;
  std::string warning;  // e.g. an explicit scheme's step held down by stiffness
  int steps = 0, rejected_steps = 0, iterations = 0;
  int factorizations = 0;      // implicit schemes: iteration matrices formed and factorized
  long force_evaluations = 0;  // explicit schemes
  double omega_max = 0;        // explicit schemes: the estimated highest frequency [rad/s]
  double time_reached = 0;
  double wall_time_seconds = 0;
  bool usable() const { return status == StaticSummary::Status::kConverged; }
};

// Thrown by an observer to stop a run (e.g. when its energy balance shows divergence): the
// integrator ends with status not converged, message `reason`, and what it computed so far.
struct StopRun {
  std::string reason;
};

// The dofs' velocities of the scene's initial rigid motion (scene.h, InitialMotion).
Eigen::VectorXd InitialVelocities(const Model& model);

// Integrates the system (built once: it holds M, shared with the output recorder) with
// options.integrator. Initial velocities are made consistent with the constraints and the
// initial accelerations solve the equations of motion. `observe` sees the initial state and
// every accepted step. @throws InputError when the scene cannot be integrated by the chosen
// scheme (multiplier constraints for midpoint or an explicit scheme, an absurd explicit
// step, an inconsistent start), naming the field.
DynamicSummary Integrate(const DynamicSystem& system, const DynamicOptions& options, const Eigen::VectorXd& q0,
                         const Eigen::VectorXd& v0, const std::function<void(const DynamicState&)>& observe);

// The same with a system built for this run alone.
DynamicSummary Integrate(const Model& model, const DynamicOptions& options, const Eigen::VectorXd& q0,
                         const Eigen::VectorXd& v0, const std::function<void(const DynamicState&)>& observe);

DynamicSummary IntegrateImplicit(const DynamicSystem& system, const DynamicOptions& options, const Eigen::VectorXd& q0,
                                 const Eigen::VectorXd& v0, const std::function<void(const DynamicState&)>& observe);
DynamicSummary IntegrateExplicit(const DynamicSystem& system, const DynamicOptions& options, const Eigen::VectorXd& q0,
                                 const Eigen::VectorXd& v0, const std::function<void(const DynamicState&)>& observe);

}  // namespace ancf
