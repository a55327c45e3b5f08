#pragma once

// Static equilibrium of a Model along a load path (docs/static-solver.md).
//
// SolveStatic follows the load factor lambda from 0 to 1 through the scene's steps, with
// a secant predictor, cutting a failed step back by halves (down to min_step) and doubling
// the step after easy ones. At each step a StepSolver finds equilibrium: NewtonStepSolver
// (Newton-Raphson on the exact sparse tangent; the default and the reference) or
// CeresStepSolver (Levenberg-Marquardt on the energy written as a sum of squares).
//
// A solve never throws on numerical trouble: it returns a StaticSummary whose status says
// what happened and which keeps every converged step.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/model.h"

namespace ancf {

// One converged point of the load path.
struct PathPoint {
  double load_factor = 0;
  int iterations = 0;
  double residual_norm = 0;  // max-norm of R at the accepted point
  Eigen::VectorXd q;
};

struct StaticSummary {
  enum class Status {
    kConverged,     // reached load factor 1
    kNotConverged,  // a step failed at the smallest allowed size
    kSingular,      // the tangent is singular: a mechanism or missing supports
    kNonFinite,     // NaN or infinity in the residual
  };
  Status status = Status::kNotConverged;
  std::string message;
  std::string solver;
  double load_factor = 0;    // last converged load factor
  int steps = 0;             // converged steps
  int rejected_steps = 0;    // attempts that were cut back
  int iterations = 0;        // Newton (or Ceres) iterations, all attempts
  double residual_norm = 0;  // at the last converged point
  double force_scale = 0;    // largest internal or external force entry there
  double wall_time_seconds = 0;  // the solve; with SolveStatic(model, options), the solver's setup too
  std::vector<PathPoint> path;  // starts with the reference state at lambda = 0

  bool usable() const { return status == Status::kConverged; }
  const Eigen::VectorXd& q() const { return path.back().q; }
  // Two lines: status and figures.
  std::string BriefReport() const;
};

const char* StatusName(StaticSummary::Status status);

// Newton iterations at or below which a step counts as easy: the next step may double (the
// load step of the static path, the time step of the dynamic one).
constexpr int kEasyStep = 4;

// Finds equilibrium at one load factor, starting from *q (overwritten with the result).
class StepSolver {
 public:
  struct Result {
    StaticSummary::Status status = StaticSummary::Status::kNotConverged;
    int iterations = 0;
    double residual_norm = 0;
    double force_scale = 0;
    std::string message;  // why it failed
  };
  virtual ~StepSolver() = default;
  virtual const char* name() const = 0;
  virtual Result Solve(double lambda, Eigen::VectorXd* q) = 0;
};

// @pre options were validated (the scene reader does).
std::unique_ptr<StepSolver> MakeNewtonStepSolver(const Model& model, const StaticOptions& options);

StaticSummary SolveStatic(const Model& model, const StaticOptions& options, StepSolver* solver);
// With the solver the options name.
StaticSummary SolveStatic(const Model& model, const StaticOptions& options);

}  // namespace ancf
