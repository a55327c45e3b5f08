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
#include "solvers/ceres_solver.h"
#include "solvers/option_ranges.h"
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
  if (ceres.trust_region == CeresOptions::TrustRegion::kDogleg &&
      ceres.linear_solver == CeresOptions::LinearSolver::kCgnr) {
    throw InputError(path + ".ceres.trust_region", "dogleg needs a factorizing linear solver, not \"cgnr\"");
  }
}

void StaticOptions::ValidateFor(const Model& model, const std::string& path) const {
  Validate(path);
  const bool listed = !load_factors.empty();
  const double states = (listed ? load_factors.size() : load_steps) + 1.0;  // and the reference
  const double bytes = states * (8.0 * model.num_dofs() + sizeof(PathPoint));
  if (bytes > kStoredStateBudget) {
    throw InputError(path + (listed ? ".load_factors" : ".load_steps"),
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
  if (!warning.empty()) out << "\n  warning: " << warning;
  return out.str();
}

StaticSummary FollowLoadPath(const Model& model, const StaticOptions& options, StepSolver* solver,
                             const StaticObserver& observe) {
  const auto start = std::chrono::steady_clock::now();
  StaticSummary summary;
  summary.solver = solver->name();
  summary.path.push_back({0.0, 0, 0.0, model.ReferenceDofs()});

  const std::vector<double> targets = Targets(options);
  size_t next = 0;
  double lambda = 0;
  double step = targets[0];
  Eigen::VectorXd previous_q = summary.path.back().q;
  double previous_step = 0;
  bool stopped = false;
  while (next < targets.size()) {
    // Land exactly on the target rather than a rounding error short of it.
    const double trial = lambda + step >= targets[next] * (1 - 1e-12) ? targets[next] : lambda + step;
    const double increment = trial - lambda;
    // Secant predictor from the last two converged points, unless it would extrapolate far.
    Eigen::VectorXd q = summary.path.back().q;
    if (previous_step > 0 && increment <= kMaxExtrapolation * previous_step) {
      q += (q - previous_q) * (increment / previous_step);
    }
    StepSolver::Result result;
    try {
      result = solver->Solve(trial, &q);
    } catch (const StopRun& stop) {
      summary.message = stop.reason;
      stopped = true;
      break;
    }
    summary.iterations += result.iterations;
    if (result.status == SolveStatus::kConverged) {
      previous_q = summary.path.back().q;
      previous_step = increment;
      lambda = trial;
      summary.path.push_back({lambda, result.iterations, result.residual_norm, q});
      summary.residual_norm = result.residual_norm;
      summary.force_scale = result.force_scale;
      ++summary.steps;
      if (lambda == targets[next]) ++next;
      if (result.iterations <= kEasyStep) step *= 2;
      if (!observe) continue;
      try {
        observe(summary.path.back());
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

}  // namespace

StaticSummary SolveStatic(const Model& model, const StaticOptions& options, const StaticObserver& observe,
                          const IterationObserver& iterate) {
  options.ValidateFor(model);
  model.RequireStatic();
  const auto start = std::chrono::steady_clock::now();
  std::unique_ptr<StepSolver> solver = options.solver == StaticOptions::Solver::kCeres
                                           ? MakeCeresStepSolver(model, options)
                                           : MakeNewtonStepSolver(model, options);
  solver->set_iteration_observer(iterate);
  const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  StaticSummary summary = FollowLoadPath(model, options, solver.get(), observe);
  summary.wall_time_seconds += setup;  // the solver's pattern and workspace are part of the solve
  summary.warning = model.MembraneLockingWarning();
  const std::string strains = FirstStrainExcess(model, summary.path);
  if (!strains.empty()) summary.warning += (summary.warning.empty() ? "" : "; ") + strains;
  if (model.driven()) {
    const ForceAssembler assembler(model);
    for (PathPoint& point : summary.path) point.reaction = assembler.DrivenReaction(point.q, point.load_factor);
  }
  return summary;
}

}  // namespace ancf
