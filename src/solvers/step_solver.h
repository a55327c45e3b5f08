#pragma once

// The equilibrium iteration at one load factor, behind SolveStatic's load path: Newton on the
// exact tangent (newton_solver.cc) or Ceres (ceres_solver.h).

#include <memory>
#include <string>

#include <Eigen/Core>

#include <ancf/model/model.h>
#include <ancf/solvers/static_solver.h>

namespace ancf {

class TangentFactorization;

// Newton iterations at or below which a step counts as easy: the next step may double (the
// load step of the static path, the time step of the dynamic one).
constexpr int kEasyStep = 4;

// Finds equilibrium at one load factor, starting from *q (overwritten with the result).
class StepSolver {
 public:
  struct Result {
    SolveStatus status = SolveStatus::kNotConverged;
    int iterations = 0;
    double residual_norm = 0;
    double force_scale = 0;
    std::string message;  // why it failed
  };
  virtual ~StepSolver() = default;
  virtual const char* name() const = 0;
  // May throw StopRun from the iteration observer.
  virtual Result Solve(double lambda, Eigen::VectorXd* q) = 0;
  // The tangent factorized last: by the last Solve, at an iterate within the last correction
  // of its result, or by NegativePivotsAt at its state. Null when the last call factorized
  // none (a state in equilibrium from the start, a zero pivot) or the solver keeps no
  // factorization (Ceres).
  virtual const TangentFactorization* tangent() const { return nullptr; }
  // Whether tangent() passed the singularity check of a solve (TangentFactorization::Factorize
  // with check_pivots): a tangent at round-off of singular gives no direction to predict along.
  virtual bool tangent_is_regular() const { return false; }
  // The tangent's number of negative eigenvalues at (q, lambda) (TangentFactorization), or -1
  // if this solver keeps no factorization (Ceres) or K has an exact zero pivot there.
  virtual int NegativePivotsAt(double /*lambda*/, const Eigen::VectorXd& /*q*/) { return -1; }
  void set_iteration_observer(const IterationObserver& observer) { observer_ = observer; }

 protected:
  void Report(double lambda, int iteration, double residual_norm) const {
    if (observer_) observer_({lambda, iteration, residual_norm});
  }

 private:
  IterationObserver observer_;
};

// @pre options.Validate() passed.
std::unique_ptr<StepSolver> MakeNewtonStepSolver(const Model& model, const StaticOptions& options);

// The load path of SolveStatic with a given step solver (its setup not timed).
StaticSummary FollowLoadPath(const Model& model, const StaticOptions& options, StepSolver* solver,
                             const StaticObserver& observe = nullptr, const IterationObserver& iterate = nullptr);

}  // namespace ancf
