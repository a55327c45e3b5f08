// Newton-Raphson on the exact tangent, with the sparse factorization's symbolic analysis done
// once and reused for every iteration and step.

#include <cmath>
#include <sstream>

#include "assembly/force_assembler.h"
#include "solvers/step_solver.h"
#include "solvers/tangent_factorization.h"

namespace ancf {
namespace {

class NewtonStepSolver : public StepSolver {
 public:
  NewtonStepSolver(const Model& model, const StaticOptions& options)
      : system_(model), options_(options), scale_(model.StepScale()), tangent_(model, system_.symmetric()) {}

  const char* name() const override { return "newton"; }

  const TangentFactorization* tangent() const override { return factorized_ ? &tangent_ : nullptr; }

  bool tangent_is_regular() const override { return factorized_ && regular_; }

  int NegativePivotsAt(double lambda, const Eigen::VectorXd& q) override {
    Eigen::VectorXd R;
    system_.Evaluate(q, lambda, &R, &K_);
    // The inertia is wanted next to a singular K too; only a tangent that fails the check is
    // factorized again without it.
    regular_ = tangent_.Factorize(K_);
    factorized_ = regular_ || tangent_.Factorize(K_, /*check_pivots=*/false);
    return factorized_ ? tangent_.NegativePivots() : -1;
  }

  Result Solve(double lambda, Eigen::VectorXd* q) override {
    Result result;
    factorized_ = false;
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
      step = tangent_.Solve(-R);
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
    if (tangent_.Factorize(K_)) {
      factorized_ = regular_ = true;
      return true;
    }
    Fail(SolveStatus::kSingular, tangent_.message(), result);
    return false;
  }

  ForceAssembler system_;
  const StaticOptions options_;
  Eigen::VectorXd scale_;
  SparseMatrix K_;
  TangentFactorization tangent_;
  bool factorized_ = false;  // in the current Solve
  bool regular_ = false;     // the last factorization passed the singularity check
};

}  // namespace

std::unique_ptr<StepSolver> MakeNewtonStepSolver(const Model& model, const StaticOptions& options) {
  return std::make_unique<NewtonStepSolver>(model, options);
}

}  // namespace ancf
