// Newton-Raphson on the exact tangent, with the sparse factorization's symbolic analysis done
// once and reused for every iteration and step.

#include <cmath>
#include <sstream>

#include <Eigen/SparseLU>

#include "assembly/force_assembler.h"
#include "linalg/sparse_ldlt.h"
#include "solvers/step_solver.h"

namespace ancf {
namespace {

class NewtonStepSolver : public StepSolver {
 public:
  NewtonStepSolver(const Model& model, const StaticOptions& options)
      : system_(model), options_(options), scale_(model.StepScale()) {}

  const char* name() const override { return "newton"; }

  Result Solve(double lambda, Eigen::VectorXd* q) override {
    Result result;
    Eigen::VectorXd R, step;
    for (int iteration = 1; iteration <= options_.max_iterations; ++iteration) {
      result.force_scale = system_.Evaluate(*q, lambda, &R, &K_);
      result.residual_norm = R.lpNorm<Eigen::Infinity>();
      Report(lambda, iteration, result.residual_norm);
      if (!std::isfinite(result.residual_norm))
        return Fail(SolveStatus::kNonFinite, "the residual is not finite", &result);
      // A residual within the tolerance of the forces is at or near their round-off floor,
      // yet the state's error is K^-1 R, up to cond(K) times more (measured: 1.9e-10 of the
      // size for berzeri_shabana S2 at EA L^2/EI = 1e3): the correction it implies is still
      // applied, one last iteration that leaves about its square, and the state accepted
      // whatever its size, so a floor above the step test still ends the iteration.
      const bool last = result.residual_norm <= options_.tolerance * result.force_scale;
      if (last && result.residual_norm == 0) {  // exact equilibrium, e.g. no load
        result.status = SolveStatus::kConverged;
        return result;
      }
      if (!Factorize(&result)) return result;
      step = system_.symmetric() ? ldlt_.Solve(-R) : Eigen::VectorXd(lu_.solve(-R));
      if (!step.allFinite()) {
        return Fail(SolveStatus::kSingular, "the Newton step is not finite: singular tangent", &result);
      }
      *q += step;
      result.iterations = iteration;
      if (last || step.cwiseQuotient(scale_).lpNorm<Eigen::Infinity>() <= options_.tolerance) {
        result.force_scale = system_.Evaluate(*q, lambda, &R, nullptr);
        result.residual_norm = R.lpNorm<Eigen::Infinity>();
        if (!std::isfinite(result.residual_norm))
          return Fail(SolveStatus::kNonFinite, "the residual is not finite", &result);
        result.status = SolveStatus::kConverged;
        return result;
      }
    }
    std::ostringstream message;
    message << "Newton did not converge in " << options_.max_iterations << " iterations (residual "
            << result.residual_norm << ")";
    return Fail(SolveStatus::kNotConverged, message.str(), &result);
  }

 private:
  static Result Fail(SolveStatus status, const std::string& message, Result* result) {
    result->status = status;
    result->message = message;
    return *result;
  }

  // Factorizes K_; on a zero pivot names the coordinate it belongs to.
  bool Factorize(Result* result) {
    if (!analyzed_) {
      if (system_.symmetric()) {
        ldlt_.Analyze(K_);
      } else {
        lu_.analyzePattern(K_);
      }
      analyzed_ = true;
    }
    if (!system_.symmetric()) {
      lu_.factorize(K_);
      if (lu_.info() == Eigen::Success) return true;
      Fail(SolveStatus::kSingular,
           "the tangent is singular (" + lu_.lastErrorMessage() + "): the structure is a mechanism or lacks supports",
           result);
      return false;
    }
    const bool factorized = ldlt_.Factorize(K_);
    // A pivot at round-off marks a singular tangent. Measured: an exact mechanism leaves
    // pivots of 1e-21..5e-18 of the largest diagonal entry (or ~eps of its own); the
    // smallest legitimate ones, at EA L^2/EI = 1e9 or 10 000 elements, are 4e-14.
    int worst = -1;
    if (factorized) {
      const Eigen::VectorXd D = ldlt_.D();
      const Eigen::VectorXd diagonal = K_.diagonal().cwiseAbs();
      const double largest = diagonal.maxCoeff();
      double worst_ratio = 1;
      for (int i = 0; i < D.size(); ++i) {
        const int dof = ldlt_.RowOfPivot(i);
        const double own = std::abs(D(i)) / std::max(diagonal(dof), 1e-300);
        const double global = std::abs(D(i)) / largest;
        if ((own < kOwnPivotRatio || global < kGlobalPivotRatio) && own < worst_ratio) {
          worst_ratio = own;
          worst = dof;
        }
      }
      if (worst < 0) return true;
    }
    std::string where;
    if (worst >= 0) where = " at " + system_.model().DescribeRaw(system_.model().DofRaw(worst));
    Fail(SolveStatus::kSingular, "the tangent is singular" + where + ": the structure is a mechanism or lacks supports",
         result);
    return false;
  }

  static constexpr double kOwnPivotRatio = 1e-14;
  static constexpr double kGlobalPivotRatio = 1e-15;

  ForceAssembler system_;
  const StaticOptions options_;
  Eigen::VectorXd scale_;
  SparseMatrix K_;
  SparseLDLT ldlt_;
  Eigen::SparseLU<SparseMatrix, Eigen::COLAMDOrdering<int>> lu_;
  bool analyzed_ = false;
};

}  // namespace

std::unique_ptr<StepSolver> MakeNewtonStepSolver(const Model& model, const StaticOptions& options) {
  return std::make_unique<NewtonStepSolver>(model, options);
}

}  // namespace ancf
