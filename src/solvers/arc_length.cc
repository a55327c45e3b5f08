#include "solvers/arc_length.h"

#include <cmath>
#include <optional>
#include <sstream>

#include "common/format.h"
#include "solvers/critical_points.h"

namespace ancf {
namespace {

PathVector Difference(const PathVector& a, const PathVector& b) {
  return {a.q - b.q, a.lambda - b.lambda};
}

// The path's point at z, with the inertia of the tangent there (factorized for the next
// predictor too). -1 when K has an exact zero pivot at z.
PathPoint Converged(PathCorrector* corrector, const PathVector& z, const StepSolver::Result& result,
                    double path_length) {
  PathPoint point;
  point.load_factor = z.lambda;
  point.iterations = result.iterations;
  point.residual_norm = result.residual_norm;
  point.q = z.q;
  point.path_length = path_length;
  point.negative_pivots = corrector->FactorizeAt(z) ? corrector->NegativePivots() : -1;
  return point;
}

// Newton at load factor `target` from the point of the step a -> b where lambda crosses it.
std::optional<PathPoint> Land(PathCorrector* corrector, const PathPoint& a, const PathVector& b, double target,
                              StaticSummary* summary) {
  const double f = (target - a.load_factor) / (b.lambda - a.load_factor);
  PathCorrector::Constraint constraint;
  constraint.point = {a.q + f * (b.q - a.q), target};
  PathVector z = constraint.point;
  const StepSolver::Result result = corrector->Correct(constraint, &z);
  summary->iterations += result.iterations;
  if (result.status != SolveStatus::kConverged) return std::nullopt;
  z.lambda = target;
  summary->residual_norm = result.residual_norm;
  summary->force_scale = result.force_scale;
  const double length = corrector->Length(Difference(z, {a.q, a.load_factor}));
  return Converged(corrector, z, result, a.path_length + length);
}

}  // namespace

void TraceArcLength(PathCorrector* corrector, const ArcLengthLimits& limits, const StaticObserver& observe,
                    StaticSummary* summary) {
  std::vector<PathPoint>& path = summary->path;
  PathVector za{path.back().q, path.back().load_factor};
  if (!corrector->FactorizeAt(za)) {
    summary->status = SolveStatus::kSingular;
    summary->message = corrector->message() + " at the start of the path";
    return;
  }
  path.back().negative_pivots = corrector->NegativePivots();
  Eigen::VectorXd tangent = corrector->Tangent();
  std::optional<PathVector> previous;  // the last step's increment: the direction of travel
  double step = limits.first_step;
  int steps = 0;
  while (true) {
    const PathVector direction{tangent, 1.0};
    const double sign =
        previous ? (corrector->Inner(direction, *previous) >= 0 ? 1 : -1) : (limits.target >= za.lambda ? 1 : -1);
    const double scale = sign * step / corrector->Length(direction);
    const PathVector predicted{za.q + scale * tangent, za.lambda + scale};
    PathCorrector::Constraint constraint;
    constraint.kind = PathCorrector::Constraint::Kind::kUpdatedPlane;
    constraint.point = za;
    PathVector z = predicted;
    const StepSolver::Result result = corrector->Correct(constraint, &z);
    summary->iterations += result.iterations;
    // A corrector that ran back along the path found a point already passed: not progress.
    const bool forward = corrector->Inner(Difference(z, za), Difference(predicted, za)) > 0;
    if (result.status != SolveStatus::kConverged || !forward) {
      ++summary->rejected_steps;
      step /= 2;
      if (step >= limits.min_step) continue;
      std::ostringstream message;
      message << (forward ? result.message : "the corrector returned to a point already passed")
              << "; an arc-length step failed at the smallest step " << limits.min_step
              << ", last converged load factor " << za.lambda;
      summary->status = forward ? result.status : SolveStatus::kNotConverged;
      summary->message = message.str();
      return;
    }
    const PathPoint& a = path.back();
    PathPoint b = Converged(corrector, z, result, a.path_length + corrector->Length(Difference(z, za)));
    summary->residual_norm = result.residual_norm;
    summary->force_scale = result.force_scale;
    const bool crossed = (a.load_factor - limits.target) * (z.lambda - limits.target) <= 0;
    if (crossed) {
      std::optional<PathPoint> landed = Land(corrector, a, z, limits.target, summary);
      if (!landed) {
        summary->status = SolveStatus::kNotConverged;
        summary->message = "Newton did not converge at the target load factor " + Show(limits.target) +
                           " from the arc-length step that crossed it";
        return;
      }
      b = *landed;
    }
    tangent = corrector->Tangent();  // at b: Converged factorized there
    previous = Difference({b.q, b.load_factor}, za);
    za = {b.q, b.load_factor};
    path.push_back(b);
    ++summary->steps;
    ++steps;
    const PathPoint& before = path[path.size() - 2];
    if (corrector->symmetric() && before.negative_pivots >= 0 && b.negative_pivots >= 0 &&
        before.negative_pivots != b.negative_pivots) {
      const std::optional<CriticalPoint> critical =
          LocateCriticalPoint(corrector, before, b, /*on_plane=*/true, static_cast<int>(path.size()) - 2);
      if (critical) summary->critical_points.push_back(*critical);
    }
    if (observe) observe(path.back());
    if (crossed) {
      summary->status = SolveStatus::kConverged;
      return;
    }
    if (limits.max_path_length > 0 && b.path_length >= limits.max_path_length) {
      summary->status = SolveStatus::kConverged;
      summary->message = "stopped at the path length " + Show(b.path_length) + " (max_path_length " +
                         Show(limits.max_path_length) + "), load factor " + Show(b.load_factor);
      return;
    }
    if (steps >= limits.max_steps) {
      summary->status = limits.steps_are_a_stop ? SolveStatus::kConverged : SolveStatus::kNotConverged;
      summary->message = "stopped after " + std::to_string(steps) + " steps (" +
                         (limits.steps_are_a_stop ? "max_steps" : "the most a path keeps") + "), load factor " +
                         Show(b.load_factor) + ", before the target " + Show(limits.target);
      return;
    }
    if (result.iterations <= kEasyStep) step = std::min(2 * step, limits.max_step);
  }
}

}  // namespace ancf
