#include "solvers/path_stability.h"

#include <optional>

#include "assembly/force_assembler.h"
#include "common/format.h"
#include "solvers/arc_length.h"
#include "solvers/critical_points.h"
#include "solvers/tangent_factorization.h"

namespace ancf {
namespace {

// A step that lands farther from the tangent's prediction than the prediction's own length is
// checked by tracing it (a smooth branch leaves it by O(step x curvature)).
constexpr double kSuspectDeviation = 1;
// The arc-length trace of a checked step: sub-steps and how close it must come to the state
// load control found (scaled coordinates) for the two to be one branch.
constexpr int kCheckSteps = 64;
constexpr double kSameState = 1e-6;

}  // namespace

LoadPathStability::LoadPathStability(const Model& model, const StaticOptions& options, StepSolver* solver,
                                     const IterationObserver& iterate)
    : model_(model),
      options_(options),
      solver_(solver),
      iterate_(iterate),
      symmetric_(model.FirstFollowerLoad().empty()),
      scale_(model.StepScale()) {}

LoadPathStability::~LoadPathStability() = default;

PathCorrector& LoadPathStability::corrector() {
  if (!corrector_) {
    corrector_ = std::make_unique<PathCorrector>(model_, options_);
    corrector_->set_iteration_observer(iterate_);
  }
  return *corrector_;
}

int LoadPathStability::NegativePivotsAt(const PathPoint& point) {
  const int own = solver_->NegativePivotsAt(point.load_factor, point.q);
  if (own >= 0 || !symmetric_) return own;
  return corrector().FactorizeAt({point.q, point.load_factor}) ? corrector().NegativePivots() : -1;
}

void LoadPathStability::ExamineStart(PathPoint* start) {
  if (!symmetric_) return;
  start->negative_pivots = NegativePivotsAt(*start);
  RememberTangent(*start);
}

void LoadPathStability::RememberTangent(const PathPoint& point) {
  tangent_.resize(0);
  regular_ = false;
  if (model_.driven()) return;
  const Eigen::VectorXd Q = LoadVector(model_, point.q, point.load_factor);
  if (Q.lpNorm<Eigen::Infinity>() == 0) return;  // no load: lambda moves nothing
  if (const TangentFactorization* factorization = solver_->tangent()) {
    tangent_ = factorization->Solve(Q);
    regular_ = solver_->tangent_is_regular();
  } else if (corrector().FactorizeAt({point.q, point.load_factor})) {
    tangent_ = corrector().Tangent();
  }
}

double LoadPathStability::Deviation(const PathPoint& a, const PathPoint& b) const {
  const Eigen::VectorXd predicted = (b.load_factor - a.load_factor) * tangent_;
  const double size = predicted.cwiseQuotient(scale_).lpNorm<Eigen::Infinity>();
  const double off = (b.q - a.q - predicted).cwiseQuotient(scale_).lpNorm<Eigen::Infinity>();
  // A step that moved the state by no more than Newton's tolerance went nowhere to jump to.
  if (off <= options_.tolerance) return 0;
  return off / std::max(size, 1e-300);
}

void LoadPathStability::ExamineStep(StaticSummary* summary, bool last) {
  if (!symmetric_) return;
  std::vector<PathPoint>& path = summary->path;
  const int b_index = static_cast<int>(path.size()) - 1;
  PathPoint& b = path[b_index];
  const PathPoint& a = path[b_index - 1];
  const TangentFactorization* factorization = solver_->tangent();
  b.negative_pivots = factorization != nullptr ? factorization->NegativePivots() : NegativePivotsAt(b);
  bool suspect = false;
  if (a.negative_pivots >= 0 && b.negative_pivots >= 0 && a.negative_pivots != b.negative_pivots) {
    const std::optional<CriticalPoint> critical =
        LocateCriticalPoint(&corrector(), a, b, /*on_plane=*/false, b_index - 1);
    // Load control passes a bifurcation on its branch; a limit point only by jumping.
    if (critical && (critical->kind == CriticalPoint::Kind::kBifurcation || model_.driven())) {
      summary->critical_points.push_back(*critical);
    } else {
      suspect = !model_.driven();
    }
  } else if (!model_.driven() && tangent_.size() > 0) {
    suspect = Deviation(a, b) > kSuspectDeviation;
  }
  if (suspect) CheckContinuity(summary, b_index - 1);
  if (!last) RememberTangent(summary->path[b_index]);
}

void LoadPathStability::CheckContinuity(StaticSummary* summary, int a_index) {
  PathCorrector& c = corrector();
  const PathPoint a = summary->path[a_index], b = summary->path[a_index + 1];
  const std::string step = "the load step from load factor " + Show(a.load_factor) + " to " + Show(b.load_factor);
  if (!calibrated_ && !(calibrated_ = c.Calibrate({model_.ReferenceDofs(), 0.0}))) {
    const std::string why = c.message().empty() ? "the loads move no free coordinate" : c.message();
    AppendWarning(&summary->warning, "could not check that " + step + " stayed on one branch: " + why);
    return;
  }
  StaticSummary trace;
  trace.path.push_back(a);
  ArcLengthLimits limits;
  limits.target = b.load_factor;
  limits.max_steps = kCheckSteps;
  limits.steps_are_a_stop = false;
  limits.first_step = limits.max_step = c.Length({b.q - a.q, b.load_factor - a.load_factor}) / 8;
  limits.min_step = limits.first_step / 1024;
  TraceArcLength(&c, limits, nullptr, &trace);
  summary->iterations += trace.iterations;
  for (CriticalPoint& critical : trace.critical_points) {
    if (critical.kind != CriticalPoint::Kind::kLimit) continue;
    critical.after = a_index;
    summary->critical_points.push_back(critical);
    AppendWarning(&summary->warning, step + " jumped across a limit point at load factor " +
                                         Show(critical.load_factor) +
                                         ": the state reached is on another branch of the path (a snap; arc-length "
                                         "continuation, \"control\": \"arc_length\", traces it)");
    return;
  }
  if (trace.status != SolveStatus::kConverged) {
    AppendWarning(&summary->warning, "could not check that " + step + " stayed on one branch: " + trace.message);
  } else if ((trace.q() - b.q).cwiseQuotient(scale_).lpNorm<Eigen::Infinity>() > kSameState) {
    AppendWarning(&summary->warning, step +
                                         " jumped to another equilibrium branch (tracing the path from the first state "
                                         "reaches a different state at the second load factor)");
  }
}

}  // namespace ancf
