#pragma once

// Stability along a load-controlled path (docs/static-solver.md, "Stability along the path"):
// the tangent's inertia at each converged point, the critical points between points where it
// changes, and a check that a step did not jump across a limit point to another branch.

#include <memory>

#include <ancf/model/model.h>
#include <ancf/solvers/static_solver.h>

#include "solvers/path_corrector.h"
#include "solvers/step_solver.h"

namespace ancf {

class LoadPathStability {
 public:
  LoadPathStability(const Model& model, const StaticOptions& options, StepSolver* solver,
                    const IterationObserver& iterate);
  ~LoadPathStability();

  // The reference point's inertia (path[0]).
  void ExamineStart(PathPoint* start);
  // After the solver converged to summary->path.back(): sets its inertia and examines the step
  // from the point before, adding critical points and warnings to *summary; unless `last`, the
  // tangent there, the next step's reference. May throw StopRun.
  void ExamineStep(StaticSummary* summary, bool last);
  // dq/dlambda at the last examined point from a tangent the solver factorized and found
  // regular (StepSolver::tangent_is_regular); empty when not known so (a driven coordinate, no
  // load, follower loads, Ceres, a tangent at round-off of singular).
  const Eigen::VectorXd& regular_tangent() const { return regular_ ? tangent_ : kNone; }

 private:
  PathCorrector& corrector();  // built on first use: most paths never need it
  int NegativePivotsAt(const PathPoint& point);
  // tangent_ at `point`, from the solver's last factorization (or the corrector's).
  void RememberTangent(const PathPoint& point);
  // The step a -> b (path indices) traced by arc length: did it cross a limit point?
  void CheckContinuity(StaticSummary* summary, int a);
  // How far the step a -> b left the tangent's prediction, relative to the prediction.
  double Deviation(const PathPoint& a, const PathPoint& b) const;

  const Model& model_;
  const StaticOptions options_;
  StepSolver* solver_;
  IterationObserver iterate_;
  const bool symmetric_;
  Eigen::VectorXd scale_;
  std::unique_ptr<PathCorrector> corrector_;
  bool calibrated_ = false;
  Eigen::VectorXd tangent_;  // dq/dlambda at the last converged point; empty if not known
  bool regular_ = false;     // tangent_ is from the solver's factorization, found regular
  static inline const Eigen::VectorXd kNone;
};

}  // namespace ancf
