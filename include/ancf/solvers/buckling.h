#pragma once

// Linear buckling about a state on the load path (docs/eigen-analyses.md, "Buckling"): the
// lowest factors mu > 0 and shapes phi of (K_A + mu K_B) phi = 0, K_A the tangent at the base
// state (q_p, lambda_p) and K_B = d/dlambda K(q(lambda), lambda) its derivative along the
// equilibrium path there (dq/dlambda = -K_A^-1 dR/dlambda), by a central difference. The
// buckling load factor is lambda_p + mu. Dense or sparse (Spectra's buckling-mode Lanczos) as
// for the modes, the factors checked by the inertia of K_A + c K_B.

#include <string>

#include <Eigen/Core>

#include <ancf/model/model.h>
#include <ancf/solvers/modes.h>

namespace ancf {

struct BucklingOptions {
  int count = 4;  // lowest factors wanted
  EigenMethod method = EigenMethod::kAuto;
  EigenObserver observer;
};

struct Buckling {
  double base_load_factor = 0;   // lambda_p
  Eigen::VectorXd factors;       // mu > 0, ascending
  Eigen::VectorXd load_factors;  // lambda_p + mu
  Eigen::MatrixXd shapes;        // one column per factor, K_A-normalized, in the free coordinates
  // Factors mu < 0 with |mu| below the highest reported one: the reversed load buckles there.
  int reversed = 0;
  double step = 0;  // the central difference's load-factor step
  std::string method;
  std::string warning;  // fewer factors than asked for, or the reversed load buckling
};

// @throws InputError naming the follower load (unsymmetric tangent), "loads" when the model
// has no load, "analysis" when K_A is not positive definite (an unstable or unsupported base
// state: the report says which).
Buckling ComputeBuckling(const Model& model, const Eigen::VectorXd& q, double lambda,
                         const BucklingOptions& options = {});

}  // namespace ancf
