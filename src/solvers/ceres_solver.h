#pragma once

// Static equilibrium with Ceres Solver: Levenberg-Marquardt on the total potential energy
// written as a sum of squares (docs/static-solver.md).
//
//   1/2 |r|^2 = sum_elements U_e + sum_loaded_nodes (C_i + V_i),
//
// with the element strain residuals r_e (generated kernels: sqrt(stiffness * weight) times
// the strains at the quadrature points) and, for each loaded node, r_i = sqrt(2 (C_i + V_i)),
// V_i the potential of its loads relative to the step's start and C_i > -V_i a constant.
// Ceres' Gauss-Newton model J^T J is then the material stiffness itself, as well conditioned
// as K: the equilibrium-residual form (residual R, Jacobian K) would square K's condition
// number in J^T J and, measured on the stiff cantilever, does not converge
// (docs/static-solver.md). The energy form takes conservative loads only: a
// scene with follower forces is refused with an InputError naming the load (the equilibrium
// form, kept for comparison, takes them).
//
// Prefer Newton (StaticOptions::Solver::kNewton): 3-50x fewer iterations, 6-30x less time at
// EA L^2/EI <= 1e7 (docs/static-solver.md, "Ceres: where the time goes"), and answers that
// Ceres agrees with only to ~1e-8 of L, the floor of a minimizer that judges its steps by the
// energy. This one is the independent cross-check the project promises.

#include <memory>

#include "solvers/step_solver.h"

namespace ancf {

// @throws InputError when the energy form meets follower loads.
std::unique_ptr<StepSolver> MakeCeresStepSolver(const Model& model, const StaticOptions& options);

}  // namespace ancf
