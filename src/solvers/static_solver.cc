#include "ancf/solvers/static_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include <ancf/input_error.h>

#include "assembly/force_assembler.h"
#include "common/format.h"
#include "common/require.h"
#include "model/beam_sampling.h"
#include "solvers/arc_length.h"
#include "solvers/ceres_solver.h"
#include "solvers/option_ranges.h"
#include "solvers/path_stability.h"
#include "solvers/step_solver.h"

namespace ancf {
namespace {

// The load factors each path must land on exactly.
std::vector<double> Targets(const StaticOptions& options) {
  if (!options.load_factors.empty()) return options.load_factors;
  std::vector<double> targets;
  for (int k = 1; k <= options.load_steps; ++k) {
    targets.push_back(k == options.load_steps ? 1.0 : static_cast<double>(k) / options.load_steps);
  }
  return targets;
}

constexpr double kMaxExtrapolation = 2;  // the predictor's reach, in previous steps

// The change of q from the point (q1, t1 = dq/dlambda) to lambda1 + s on the cubic Hermite
// through it and the point (q0, t0) at lambda1 - h: the predictor's, error O(s^4).
Eigen::VectorXd HermiteStep(const Eigen::VectorXd& q0, const Eigen::VectorXd& t0, const Eigen::VectorXd& q1,
                            const Eigen::VectorXd& t1, double h, double s) {
  // q(lambda1 + x) = q1 + x t1 + x^2 c2 + x^3 c3, matching q0 and t0 at x = -h.
  const Eigen::VectorXd A = q0 - q1 + h * t1, B = t0 - t1;
  const Eigen::VectorXd c3 = (B + (2 / h) * A) / (h * h);
  const Eigen::VectorXd c2 = A / (h * h) + h * c3;
  return s * t1 + (s * s) * (c2 + s * c3);
}

}  // namespace

const char* StatusName(SolveStatus status) {
  switch (status) {
    case SolveStatus::kConverged: return "converged";
    case SolveStatus::kNotConverged: return "not_converged";
    case SolveStatus::kSingular: return "singular";
    case SolveStatus::kNonFinite: return "non_finite";
  }
  return "unknown";
}

namespace {

void ValidateArcLength(const StaticOptions& options, const std::string& path) {
  const ArcLengthOptions& arc_length = options.arc_length;
  if (options.solver != StaticOptions::Solver::kNewton)
    throw InputError(path + ".solver", "arc-length continuation runs on Newton only");
  if (!options.load_factors.empty()) {
    throw InputError(path + ".load_factors", "not with arc-length continuation: its steps follow the path");
  }
  const std::string arc = path + ".arc_length";
  const double target = arc_length.target_load_factor;
  if (!(target != 0 && std::abs(target) <= kMaxLoadFactor)) {
    throw InputError(arc + ".target_load_factor",
                     "must be nonzero, within +-" + Show(kMaxLoadFactor) + ", got " + Show(target));
  }
  RequireCount(arc_length.max_steps, 0, kMaxLoadSteps, arc + ".max_steps", "each converged step keeps a state");
  if (!(arc_length.max_path_length >= 0 && arc_length.max_path_length <= kMaxLoadFactor)) {
    throw InputError(arc + ".max_path_length", "must be 0 (no limit) or positive up to " + Show(kMaxLoadFactor) +
                                                   ", got " + Show(arc_length.max_path_length));
  }
  if (!(arc_length.max_step == 0 ||
        (arc_length.max_step >= options.min_step && arc_length.max_step <= kMaxLoadFactor))) {
    throw InputError(arc + ".max_step", "must be 0 (the first step's length) or in [min_step, " + Show(kMaxLoadFactor) +
                                            "], got " + Show(arc_length.max_step));
  }
}

}  // namespace

void StaticOptions::Validate(const std::string& path) const {
  const std::string factors_path = path + ".load_factors";
  RequireCount(static_cast<long>(load_factors.size()), 0, kMaxLoadSteps, factors_path,
               "each converged step keeps a state");
  for (size_t k = 0; k < load_factors.size(); ++k) {
    const std::string item = factors_path + "[" + std::to_string(k) + "]";
    const double factor = load_factors[k];
    if (!(factor > 0 && factor <= 1)) throw InputError(item, "must be in (0, 1], got " + Show(factor));
    if (k > 0 && !(factor > load_factors[k - 1])) {
      throw InputError(item, "must exceed the previous factor " + Show(load_factors[k - 1]) + ", got " + Show(factor));
    }
  }
  if (!load_factors.empty() && load_factors.back() != 1) {
    throw InputError(factors_path + "[" + std::to_string(load_factors.size() - 1) + "]",
                     "the last load factor must be 1, got " + Show(load_factors.back()));
  }
  RequireCount(load_steps, 1, kMaxLoadSteps, path + ".load_steps", "each converged step keeps a state");
  RequireIterations(max_iterations, path + ".max_iterations");
  // Steps of lambda below 1e-12 are a few thousand roundings of it; 1 allows no cut-back.
  RequirePositiveIn(min_step, 1e-12, 1, path + ".min_step");
  RequireNewtonTolerance(tolerance, path + ".tolerance");
  if (control == Control::kArcLength) ValidateArcLength(*this, path);
  if (ceres.trust_region == CeresOptions::TrustRegion::kDogleg &&
      ceres.linear_solver == CeresOptions::LinearSolver::kCgnr) {
    throw InputError(path + ".ceres.trust_region", "dogleg needs a factorizing linear solver, not \"cgnr\"");
  }
}

void StaticOptions::ValidateFor(const Model& model, const std::string& path) const {
  Validate(path);
  const bool arc = control == Control::kArcLength;
  if (arc && model.driven()) {
    throw InputError(path + ".control",
                     "arc-length continuation scales the loads; the model drives a coordinate "
                     "(displacement control): use one or the other");
  }
  if (arc && model.loads().empty()) throw InputError(path + ".control", "arc-length continuation needs loads");
  const bool listed = !load_factors.empty();
  const double states = (arc      ? std::max(arc_length.max_steps, 1)
                         : listed ? load_factors.size()
                                  : load_steps) +
                        1.0;  // and the reference
  const double bytes = states * (8.0 * model.num_dofs() + sizeof(PathPoint));
  if (bytes > kStoredStateBudget) {
    throw InputError(path + (arc      ? ".arc_length.max_steps"
                             : listed ? ".load_factors"
                                      : ".load_steps"),
                     "the load path would keep " + Show(states) + " states of " + std::to_string(model.num_dofs()) +
                         " dofs, " + ShowBytes(bytes) + ", more than the " + ShowBytes(kStoredStateBudget) + " budget");
  }
}

std::string StaticSummary::BriefReport() const {
  std::ostringstream out;
  out << solver << ": " << StatusName(status) << (message.empty() ? "" : " (" + message + ")") << "\n  load factor "
      << load_factor << ", " << steps << " steps (" << rejected_steps << " rejected), " << iterations
      << " iterations, residual " << residual_norm << " (force scale " << force_scale << "), "
      << wall_time_seconds * 1e3 << " ms";
  for (const CriticalPoint& c : critical_points) {
    out << "\n  " << kCriticalPointNames[static_cast<int>(c.kind)] << " point at load factor " << Show(c.load_factor)
        << " (after step " << c.after << "; negative eigenvalues of the tangent " << c.negative_pivots_before << " -> "
        << c.negative_pivots_after << ")";
  }
  if (path.back().negative_pivots > 0) {
    out << "\n  the last state is unstable: " << path.back().negative_pivots << " negative eigenvalues of the tangent";
  }
  if (!warning.empty()) out << "\n  warning: " << warning;
  return out.str();
}

StaticSummary FollowLoadPath(const Model& model, const StaticOptions& options, StepSolver* solver,
                             const StaticObserver& observe, const IterationObserver& iterate) {
  const auto start = std::chrono::steady_clock::now();
  StaticSummary summary;
  summary.solver = solver->name();
  summary.path.push_back({0.0, 0, 0.0, model.ReferenceDofs()});
  LoadPathStability stability(model, options, solver, iterate);
  stability.ExamineStart(&summary.path.back());

  const std::vector<double> targets = Targets(options);
  size_t next = 0;
  double lambda = 0;
  double step = targets[0];
  Eigen::VectorXd previous_q = summary.path.back().q;
  Eigen::VectorXd previous_t;
  double previous_step = 0;
  bool stopped = false;
  while (next < targets.size()) {
    // Land exactly on the target rather than a rounding error short of it.
    const double trial = lambda + step >= targets[next] * (1 - 1e-12) ? targets[next] : lambda + step;
    const double increment = trial - lambda;
    // The predictor: from the last two converged points, unless it would extrapolate far, the
    // cubic Hermite through them and their tangents (tip-load cantilever: 3.8 Newton
    // iterations a step instead of the secant's 5); should Newton fail from there, the secant
    // through them, before the step is cut (next to a limit point the Hermite follows the
    // branch into it, where the secant may step over it: 8 chord_frame elements on the curved
    // elastica, tests/curved_beam_test.cc). Without tangents (follower loads, displacement
    // control, Ceres) the secant alone. The first step's is the Euler step along the
    // reference's tangent: with loads that do not depend on q, Newton's first iteration,
    // taken from the factorization the reference's inertia needed instead of a second one.
    const Eigen::VectorXd& q_last = summary.path.back().q;
    const Eigen::VectorXd& t = stability.regular_tangent();
    const bool history = previous_step > 0 && increment <= kMaxExtrapolation * previous_step;
    const bool hermite = history && t.size() > 0 && previous_t.size() > 0;
    Eigen::VectorXd q = q_last;
    if (hermite) {
      q += HermiteStep(previous_q, previous_t, q_last, t, previous_step, increment);
    } else if (history) {
      q += (q_last - previous_q) * (increment / previous_step);
    } else if (previous_step == 0 && t.size() > 0) {
      q += increment * t;
    }
    StepSolver::Result result;
    try {
      result = solver->Solve(trial, &q);
      if (hermite && result.status != SolveStatus::kConverged) {
        summary.iterations += result.iterations;
        q = q_last + (q_last - previous_q) * (increment / previous_step);
        result = solver->Solve(trial, &q);
      }
    } catch (const StopRun& stop) {
      summary.message = stop.reason;
      stopped = true;
      break;
    }
    summary.iterations += result.iterations;
    if (result.status == SolveStatus::kConverged) {
      previous_q = summary.path.back().q;
      previous_t = stability.regular_tangent();
      previous_step = increment;
      lambda = trial;
      summary.path.push_back({lambda, result.iterations, result.residual_norm, q});
      summary.residual_norm = result.residual_norm;
      summary.force_scale = result.force_scale;
      ++summary.steps;
      if (lambda == targets[next]) ++next;
      if (result.iterations <= kEasyStep) step *= 2;
      try {
        stability.ExamineStep(&summary, /*last=*/next == targets.size());
        if (observe) observe(summary.path.back());
      } catch (const StopRun& stop) {
        summary.message = stop.reason;
        stopped = true;
        break;
      }
      continue;
    }
    ++summary.rejected_steps;
    step = increment / 2;
    if (step < options.min_step) {
      std::ostringstream message;
      message << result.message << "; a step to load factor " << trial << " failed at the smallest step "
              << options.min_step << ", last converged load factor " << lambda;
      if (result.status == SolveStatus::kSingular && lambda > 0) {
        message << " (a tangent that turns singular along the path marks a limit or bifurcation "
                   "point: displacement control can pass a limit point)";
      } else if (lambda > 0 && !model.driven()) {
        // Past a limit point Newton has no nearby equilibrium and wanders; whether it finds
        // the far branch or its tangent shows a zero pivot first depends on round-off.
        message << " (a load step that fails at the smallest step after converged ones usually "
                   "stands at a limit point, where the load stops rising: displacement control can "
                   "pass it)";
      }
      summary.status = result.status;
      summary.message = message.str();
      break;
    }
  }
  if (next == targets.size() && !stopped) summary.status = SolveStatus::kConverged;
  summary.load_factor = lambda;
  summary.wall_time_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

namespace {

// The first converged point of the path with a strain outside the elements' range, described;
// empty when every point is within it.
std::string FirstStrainExcess(const Model& model, const std::vector<PathPoint>& path) {
  for (const PathPoint& point : path) {
    const std::optional<StrainExcess> excess = CheckStrains(model, model.Expand(point.q, point.load_factor));
    if (excess) return "at load factor " + Show(point.load_factor) + ": " + DescribeStrainExcess(model, *excess);
  }
  return "";
}

// The model's and the path's warnings, after those the path left (jumps across limit points).
void AddWarnings(const Model& model, StaticSummary* summary) {
  std::vector<std::string> warnings{model.MembraneLockingWarning(), summary->warning,
                                    FirstStrainExcess(model, summary->path)};
  if (summary->path.size() > 1 && summary->critical_points.empty()) {
    // A path that met no critical point but is unstable: it started so, or jumped.
    for (const PathPoint& point : summary->path) {
      if (point.negative_pivots <= 0) continue;
      warnings.push_back("the equilibrium at load factor " + Show(point.load_factor) + " is unstable (" +
                         std::to_string(point.negative_pivots) + " negative eigenvalues of the tangent)");
      break;
    }
  }
  summary->warning.clear();
  for (const std::string& warning : warnings) AppendWarning(&summary->warning, warning);
}

// The number of states an arc-length path may keep: its max_steps, or as many as the budget
// allows up to kMaxArcSteps.
int ArcStepCap(const Model& model, const ArcLengthOptions& options) {
  if (options.max_steps > 0) return options.max_steps;
  const double state = 8.0 * model.num_dofs() + sizeof(PathPoint);
  return static_cast<int>(std::min<double>(kMaxArcSteps, kStoredStateBudget / state - 1));
}

StaticSummary SolveArcLength(const Model& model, const StaticOptions& options, const StaticObserver& observe,
                             const IterationObserver& iterate) {
  const auto start = std::chrono::steady_clock::now();
  PathCorrector corrector(model, options);
  corrector.set_iteration_observer(iterate);
  StaticSummary summary;
  summary.solver = "newton";
  summary.path.push_back({0.0, 0, 0.0, model.ReferenceDofs()});
  const ArcLengthOptions& arc = options.arc_length;
  if (!corrector.Calibrate({summary.path[0].q, 0.0})) {
    summary.status = SolveStatus::kSingular;
    summary.message = corrector.message().empty() ? "the loads move no free coordinate: no path to follow"
                                                  : corrector.message() + " in the reference state";
  } else {
    ArcLengthLimits limits;
    limits.target = arc.target_load_factor;
    limits.max_steps = ArcStepCap(model, arc);
    limits.steps_are_a_stop = arc.max_steps > 0;
    limits.max_path_length = arc.max_path_length;
    limits.first_step = std::abs(arc.target_load_factor) / options.load_steps;
    limits.max_step = arc.max_step > 0 ? arc.max_step : limits.first_step;
    limits.min_step = options.min_step;
    try {
      TraceArcLength(&corrector, limits, observe, &summary);
    } catch (const StopRun& stop) {
      summary.status = SolveStatus::kNotConverged;
      summary.message = stop.reason;
    }
  }
  summary.load_factor = summary.path.back().load_factor;
  summary.wall_time_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace

StaticSummary SolveStatic(const Model& model, const StaticOptions& options, const StaticObserver& observe,
                          const IterationObserver& iterate) {
  options.ValidateFor(model);
  model.RequireStatic();
  if (options.control == StaticOptions::Control::kArcLength) {
    StaticSummary summary = SolveArcLength(model, options, observe, iterate);
    AddWarnings(model, &summary);
    return summary;
  }
  const auto start = std::chrono::steady_clock::now();
  std::unique_ptr<StepSolver> solver = options.solver == StaticOptions::Solver::kCeres
                                           ? MakeCeresStepSolver(model, options)
                                           : MakeNewtonStepSolver(model, options);
  solver->set_iteration_observer(iterate);
  const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  StaticSummary summary = FollowLoadPath(model, options, solver.get(), observe, iterate);
  summary.wall_time_seconds += setup;  // the solver's pattern and workspace are part of the solve
  AddWarnings(model, &summary);
  if (model.driven()) {
    const ForceAssembler assembler(model);
    for (PathPoint& point : summary.path) point.reaction = assembler.DrivenReaction(point.q, point.load_factor);
  }
  return summary;
}

}  // namespace ancf
