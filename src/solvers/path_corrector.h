#pragma once

// Newton's iteration on equilibrium with the load factor as an unknown held by one linear
// constraint: what arc-length steps, the location of critical points and the landing on a
// target load factor share (docs/static-solver.md, "Arc length").
//
//     R(q, lambda) = 0,     <n, (q, lambda) - p> = 0,
//
// with <.,.> the path metric below. Each iteration solves K dq_R = -R and K dq_Q = Q
// (Q = -dR/dlambda, the load pattern) with one factorization of the tangent and takes
// dq = dq_R + dl dq_Q, dl chosen to satisfy the linearized constraint (bordering: the
// factorization stays the tangent's own, so a limit point, where K alone is singular but the
// bordered system is not, is only singular at the point itself).

#include <string>

#include <Eigen/Core>

#include <ancf/model/model.h>
#include <ancf/solvers/static_solver.h>

#include "assembly/force_assembler.h"
#include "linalg/sparse_matrix.h"
#include "solvers/step_solver.h"
#include "solvers/tangent_factorization.h"

namespace ancf {

// A point of (q, lambda) space, or a direction in it.
struct PathVector {
  Eigen::VectorXd q;
  double lambda = 0;
};

class PathCorrector {
 public:
  // The constraint of one correction.
  struct Constraint {
    enum class Kind {
      kLoadFactor,    // lambda = point.lambda: load control
      kFixedPlane,    // <normal, z - point> = 0: Riks' plane, fixed
      kUpdatedPlane,  // each correction orthogonal to the increment z - point: Ramm's update
    };
    Kind kind = Kind::kLoadFactor;
    PathVector point;
    PathVector normal;  // kFixedPlane only
  };

  // With a driven coordinate the load factor also moves it: only kLoadFactor corrections mean
  // what they say then.
  PathCorrector(const Model& model, const StaticOptions& options);
  // Sets the metric's psi from the tangent at `reference`; false (message()) when K is
  // singular there or the loads move no coordinate.
  bool Calibrate(const PathVector& reference);

  // Newton from *z to equilibrium on the constraint. The result's status says whether it
  // converged; iterations counted as the static path counts them. `near_critical`: z is next to
  // a critical point on purpose, so pivots at round-off are not a singular tangent (only zero
  // ones). May throw StopRun from the iteration observer.
  StepSolver::Result Correct(const Constraint& constraint, PathVector* z, bool near_critical = false);
  // Factorizes K at z (a zero pivot fails; pivots at round-off do not: z may be next to a
  // critical point) for Tangent, NegativePivots and NearestZeroEigenvalue.
  bool FactorizeAt(const PathVector& z);
  const std::string& message() const { return factorization_.message(); }
  // dq/dlambda at the factorized point: K^-1 Q.
  Eigen::VectorXd Tangent() const;
  int NegativePivots() const { return factorization_.NegativePivots(); }
  // The eigenvalue of the scaled tangent S K S (S the step scale) nearest zero, by inverse
  // iteration on the factorized K, and its eigenvector in q (|phi|_inf = 1). @pre symmetric.
  double NearestZeroEigenvalue(Eigen::VectorXd* phi) const;
  // |phi . Q| / (|phi| |Q|) in scaled coordinates (S^-1 phi against S Q).
  double LoadAlignment(const Eigen::VectorXd& phi) const;

  // The path metric: <a, b> = sum a_q b_q / s^2 + psi^2 a_l b_l, normalized so that a step
  // from the reference along the tangent raises lambda by its length (psi = |S^-1 K0^-1 Q|).
  double Inner(const PathVector& a, const PathVector& b) const;
  double Length(const PathVector& a) const { return std::sqrt(Inner(a, a)); }
  // The load pattern at z.
  const ForceAssembler& system() const { return system_; }
  bool symmetric() const { return system_.symmetric(); }
  void set_iteration_observer(const IterationObserver& observer) { observer_ = observer; }

 private:
  ForceAssembler system_;
  const StaticOptions options_;
  Eigen::VectorXd scale_;  // per dof (Model::StepScale)
  double psi_squared_ = 1;
  double norm_ = 1;  // 1 / (2 psi^2): the metric's normalization
  SparseMatrix K_;
  Eigen::VectorXd Q_;  // the load pattern at the factorized point
  TangentFactorization factorization_;
  IterationObserver observer_;
};

}  // namespace ancf
