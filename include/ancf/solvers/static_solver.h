#pragma once

// Static equilibrium of a Model along a load path (docs/static-solver.md).
//
// SolveStatic follows the load factor lambda from 0 to 1 through the options' steps, with a
// secant predictor, cutting a failed step back by halves (down to min_step) and doubling the
// step after easy ones. At each step it finds equilibrium with Newton-Raphson on the exact
// sparse tangent (the default and the reference) or with Ceres' Levenberg-Marquardt on the
// energy written as a sum of squares (the independent cross-check). Load control scales every
// load by lambda; a model with a driven coordinate (ModelBuilder::DriveCoordinate) moves it
// with lambda too: displacement control.
//
// A solve never throws on numerical trouble: it returns a StaticSummary whose status says what
// happened and which keeps every converged step. Options that break their rules throw
// InputError naming the field (StaticOptions::Validate).

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <ancf/model/model.h>
#include <ancf/solvers/solve_status.h>

namespace ancf {

// How Ceres is set up (solver "ceres" only; docs/static-solver.md has the measurements that
// chose the defaults). Energy form: residuals are the strain residuals and the load
// potential, so J^T J is the material stiffness. Equilibrium form: the residual is R and
// its Jacobian the exact tangent K, so J^T J = K^2 (the condition number squared).
struct CeresOptions {
  enum class Form { kEnergy, kEquilibrium };
  enum class LinearSolver { kSparseNormalCholesky, kDenseQr, kDenseNormalCholesky, kCgnr };
  enum class TrustRegion { kLevenbergMarquardt, kDogleg };
  Form form = Form::kEnergy;
  LinearSolver linear_solver = LinearSolver::kSparseNormalCholesky;
  TrustRegion trust_region = TrustRegion::kLevenbergMarquardt;
};

// Arc-length continuation (Riks' normal plane with Ramm's update, docs/static-solver.md "Arc
// length"): the load factor becomes an unknown, and each step advances a given distance along
// the equilibrium path in (q, lambda), so the path goes through limit points and snap-backs
// that load control cannot pass. Distances are measured in load factor at the initial
// stiffness: a short step from the reference along the tangent, of length s, raises lambda by s.
// The first step is target_load_factor / load_steps long; a failed step is halved down to
// min_step, and a step after an easy one doubles up to max_step.
struct ArcLengthOptions {
  double target_load_factor = 1;  // stop on reaching it, landing on it exactly; nonzero, |.| <= 1e6
  int max_steps = 0;              // stop after this many steps; 0: no stop of its own (kMaxArcSteps)
  double max_path_length = 0;     // stop once the path is this long; 0: no stop of its own
  double max_step = 0;            // longest step; 0: the first step's length
};

// The load path and the equilibrium iteration. Defaults give converged digits: the step test
// of 1e-10 (relative to the structure's size) leaves an error far below it, because Newton
// converges quadratically (docs/static-solver.md).
struct StaticOptions {
  enum class Solver { kNewton, kCeres };
  Solver solver = Solver::kNewton;
  // kLoad: lambda follows load_steps or load_factors (also displacement control, when the model
  // drives a coordinate). kArcLength: arc-length continuation, load_steps giving the first step
  // (Newton only; not with a driven coordinate or load_factors).
  enum class Control { kLoad, kArcLength };
  Control control = Control::kLoad;
  ArcLengthOptions arc_length;       // control kArcLength only
  std::vector<double> load_factors;  // increasing, in (0, 1], ending at 1; empty: uniform load_steps
  int load_steps = 1;                // more steps: more robust on strongly nonlinear paths, slower
  double min_step = 1e-4;            // smallest load-factor step before the solve gives up
  int max_iterations = 50;           // per step, Newton iterations or Ceres iterations / 20
  double tolerance = 1e-10;          // relative step size at convergence (docs/static-solver.md)
  CeresOptions ceres;                // solver kCeres only

  // Throws InputError("<path>.<field>", ...) naming the first field that breaks its rule
  // (docs/scene-format.md, "Ranges").
  void Validate(const std::string& path = "static_options") const;
  // Validate, and the memory the path keeps on `model`: one state per step (8 bytes a dof)
  // within 1 GiB (1.07 GB), else load_steps (load_factors) is named with the estimate. SolveStatic
  // calls this; so does the scene reader, with the JSON path.
  void ValidateFor(const Model& model, const std::string& path = "static_options") const;
};

// One converged point of the load path.
struct PathPoint {
  double load_factor = 0;
  int iterations = 0;
  double residual_norm = 0;  // max-norm of R at the accepted point
  Eigen::VectorXd q;
  double reaction = 0;  // a model with a driven coordinate: the force the drive applies there
  // The tangent's inertia there: its number of negative eigenvalues, counted as the negative
  // pivots of LDL^T (Sylvester). 0: stable; -1: not known (follower loads: K unsymmetric).
  int negative_pivots = -1;
  double path_length = 0;  // arc-length paths: the distance travelled (ArcLengthOptions)
};

// A point where the tangent turns singular between two converged points of the path, located
// to round-off by regula falsi on the eigenvalue of K that crosses zero. A limit point: the
// load factor has a maximum or minimum along the path there (the critical mode does work
// against the load: phi . Q != 0). A bifurcation point: another equilibrium branch crosses the
// path (phi . Q = 0, e.g. a straight column at its Euler load).
struct CriticalPoint {
  enum class Kind { kLimit, kBifurcation };
  Kind kind = Kind::kLimit;
  double load_factor = 0;
  int after = 0;  // index in StaticSummary::path of the converged point before it
  int negative_pivots_before = 0, negative_pivots_after = 0;
  Eigen::VectorXd q;          // the state there
  Eigen::VectorXd mode;       // the critical mode (K phi = 0), in the free coordinates, |phi|_inf = 1
  double load_alignment = 0;  // |phi . Q| / (|phi| |Q|) in the scaled coordinates: 0 at a bifurcation
};
inline constexpr const char* kCriticalPointNames[] = {"limit", "bifurcation"};

struct StaticSummary {
  SolveStatus status = SolveStatus::kNotConverged;
  std::string message;
  std::string solver;
  double load_factor = 0;        // last converged load factor
  int steps = 0;                 // converged steps
  int rejected_steps = 0;        // attempts that were cut back
  int iterations = 0;            // Newton (or Ceres) iterations, all attempts
  double residual_norm = 0;      // at the last converged point
  double force_scale = 0;        // largest internal or external force entry there
  double wall_time_seconds = 0;  // the solve, the solver's setup included
  // A rule that locks (Model::MembraneLockingWarning); the first converged point with a strain
  // outside the elements' range (|strain| > 0.1, model/beam_sampling.h), naming the beam,
  // element and value; a load step that jumped across a limit point to another branch (load
  // control: arc-length continuation traces the snap); the first unstable state of the path;
  // joined by "; ".
  std::string warning;
  std::vector<PathPoint> path;                 // starts with the reference state at lambda = 0
  std::vector<CriticalPoint> critical_points;  // in path order

  bool usable() const { return status == SolveStatus::kConverged; }
  const Eigen::VectorXd& q() const { return path.back().q; }
  // Two lines: status and figures.
  std::string BriefReport() const;
};

// Sees each converged point of the path as it is reached; may throw StopRun to end the solve
// there (e.g. on Ctrl-C), keeping the path so far.
using StaticObserver = std::function<void(const PathPoint&)>;

// One equilibrium iteration as it is made: progress within a load step (a stiff step can take
// many Ceres iterations).
struct IterationReport {
  double load_factor = 0;    // the one being tried
  int iteration = 0;         // within this attempt, from 1
  double residual_norm = 0;  // Newton: max-norm of R before the iteration; Ceres: max-norm of the gradient
};
// Sees each iteration; may throw StopRun, which ends the solve at the last converged point.
using IterationObserver = std::function<void(const IterationReport&)>;

// The load path with the solver the options name. @throws InputError for invalid options,
// and for a model that statics cannot solve (rigid bodies, joints with points or drives,
// time functions: those need Integrate), naming the item.
StaticSummary SolveStatic(const Model& model, const StaticOptions& options = {},
                          const StaticObserver& observe = nullptr, const IterationObserver& iterate = nullptr);

}  // namespace ancf
