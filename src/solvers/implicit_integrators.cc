#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <utility>

#include <ancf/input_error.h>

#include "dynamics/dynamic_system.h"
#include "solvers/error_control.h"
#include "solvers/integrators.h"
#include "solvers/step_solver.h"

namespace ancf {

namespace {

// Where an implicit step evaluates the equations, as an affine function of the step's
// unknown: a change dq of the evaluation point's q comes with dv = (s_C / s) dq and
// da = dq / s, so Newton's matrix, scaled by s, is M + s K + s_C C. The vectors are the
// scheme's own (generalized-alpha: the new state's; midpoint: Workspace::mid_*).
struct EvaluationPoint {
  double t = 0;
  const Eigen::VectorXd *q = nullptr, *v = nullptr, *a = nullptr;
};

// Kept across steps so that a step allocates nothing (K and C keep the pattern), with what
// the reuse of the factorized matrix across steps needs.
struct Workspace {
  Eigen::VectorXd F, r, g, rhs, minus_g, dq, mu, kept_dq, kept_mu;
  Eigen::VectorXd mid_q, mid_v, mid_a, error_q;
  SparseMatrix K, C;
  RowSparseMatrix G;
  double contraction = 1;  // last measured ratio of successive corrections with one matrix
  int matrix_age = 0;      // steps since the matrix was factorized
  int factorizations = 0;
};

// Modified Newton: a matrix is kept while successive corrections shrink by this factor or
// more, and is refreshed after this many steps whatever they do (its age bounds how far the
// state may have moved since it was formed). The contraction grows about linearly with the
// age (the peer's cantilever, 32 elements: 4e-4 fresh, 3e-3 after 10 steps, 5e-3 after 20),
// and each tenfold costs a residual per step: 12 steps took 10 % fewer instructions than 32
// there, 5 % at 128 elements (callgrind; 4 steps 14 % and 15 %, but a matrix every 5 steps
// on D1, where its reuse is tested for one per 10 or fewer).
constexpr double kReuseContraction = 0.1;
constexpr int kMaxMatrixAge = 12;
// A correction from a reused matrix leaves an error of about theta / (1 - theta) times its
// norm, and the steps' errors add up over a run: the iterate is accepted when that error is
// within this fraction of the tolerance (1e-16 of the structure's size at the default 1e-10,
// round-off, as full Newton's quadratic convergence leaves it). Measured at 1e-2: D1 (2000
// steps) ended 2.2e-10 from the converged run, at 1e-6 9.4e-13 (docs/dynamics.md). Where
// round-off keeps the corrections from contracting, the round-off rule below ends the step
// or, when it cannot tell, a full iteration.
constexpr double kErrorLeft = 1e-6;
// Round-off: with one matrix, successive corrections shrink at about one rate once the
// first correction's fast components are gone (the contraction is a property of the matrix,
// and far below the tolerance the equations are linear). A correction that breaks that rate
// by kRoundOffJump or more, at most kRoundOffLevel times the tolerance, is the residual's
// round-off: no iteration, with this matrix or a fresh one, removes it (a fresh one's
// correction there is as large), so the iterate is as converged as it can be and the
// correction is left out. At the default 1e-10 that is 1e-13 of the structure's size; at 128
// elements of the peer's cantilever the floor is ~6e-15, above kErrorLeft's 1e-16, and a
// fresh matrix ended 38 % of its steps before (tests/integrators_test.cc, StoppingRule).
constexpr double kRoundOffJump = 10;
constexpr double kRoundOffLevel = 1e-3;

// Error control: the step grows at most this much per step, and only when it may grow by
// kGrowthBand or more (each new step size costs a factorization).
constexpr double kMaxGrowth = 2;
constexpr double kGrowthBand = 1.25;
// The energy guard: a step whose T + U rose by more than this fraction of the energy in play
// beyond the work of its loads and drives (EnergyBalance::StepRise) is cut.
constexpr double kEnergyJump = 1e-3;

struct NewtonOutcome {
  bool converged = false;
  int iterations = 0;
  int full_iterations = 0;  // those with a fresh matrix
  std::string failure;
};

// Newton on M a + F(q, v, t) + G^T lambda = 0, g(q, t) = 0 at the evaluation point; `move`
// applies a change dq of q (with its v and a). lambda is updated in place.
//
// The matrix factorized for an earlier iteration or step is reused (forces only, no
// stiffness kernels, no factorization) while it contracts fast: with a correction norm n_k
// and contraction theta = n_k / n_(k-1), the error left after applying a correction is about
// theta / (1 - theta) n_k (Hairer & Wanner, IV.8). theta is measured in the step, or carried
// from the last step that measured it. An iterate is accepted, as in full Newton, when its
// correction is within the tolerance, and with a reused matrix only when the error left is
// also within kErrorLeft of it. Otherwise the iterate gets a full Newton iteration.
// What a scheme's step equations evaluate at the evaluation point: F and, for Newton's
// matrix, K and (when `damped`) C.
struct StepForces {
  std::function<void(const EvaluationPoint&, Eigen::VectorXd* F, SparseMatrix* K, SparseMatrix* C)> evaluate;
  bool damped = false;
};

template <typename Move>
NewtonOutcome SolveStep(const DynamicSystem& system, const StepForces& forces, ImplicitStepMatrix* solver,
                        const DynamicOptions& options, const Eigen::VectorXd& scale, double s, double s_C,
                        EvaluationPoint* point, Eigen::VectorXd* lambda, Workspace* w, Move move) {
  const ConstraintSet& constraints = system.constraints();
  const bool constrained = !constraints.empty();
  NewtonOutcome outcome;
  Eigen::VectorXd &F = w->F, &r = w->r, &g = w->g, &dq = w->dq, &mu = w->mu;
  SparseMatrix &K = w->K, &C = w->C;
  RowSparseMatrix& G = w->G;
  auto residual = [&](bool with_tangent) {
    forces.evaluate(*point, &F, with_tangent ? &K : nullptr, with_tangent && forces.damped ? &C : nullptr);
    system.MassTimes(*point->a, &r);
    r += F;
    if (constrained) {
      constraints.Evaluate(*point->q, point->t, &g, &G);
      r += G.transpose() * *lambda;
    }
    return r.allFinite();
  };
  auto solve = [&]() {
    w->rhs = -s * r;
    if (constrained) w->minus_g = -g;
    solver->Solve(w->rhs, w->minus_g, &dq, &mu);
    return dq.allFinite() && mu.allFinite();
  };
  // Applies the correction and returns its scaled norm.
  auto apply = [&]() {
    move(dq);
    if (constrained) *lambda += mu / s;
    return dq.cwiseQuotient(scale).lpNorm<Eigen::Infinity>();
  };
  bool undoable = false;  // the last correction came from a reused matrix, and is kept here
  auto undo = [&]() {
    dq = -w->kept_dq;
    mu = -w->kept_mu;
    apply();
  };
  double last_norm = std::numeric_limits<double>::infinity();  // previous correction in this step
  // The contraction of this step's corrections with this matrix, from its second measure on
  // (the first mixes in the components of the first correction that converge faster).
  double step_theta = std::numeric_limits<double>::quiet_NaN();
  int measures = 0;
  for (outcome.iterations = 1; outcome.iterations <= options.max_iterations; ++outcome.iterations) {
    // Without modified Newton, a matrix factorized in this step only gets the chance to
    // accept the next iterate (forces only), as full Newton's last iteration.
    const bool held = options.modified_newton ? w->matrix_age <= kMaxMatrixAge : std::isfinite(last_norm);
    if (held && solver->Holds(s, s_C)) {
      if (!residual(false) || !solve()) {
        outcome.failure = "the residual is not finite";
        return outcome;
      }
      const double norm = dq.cwiseQuotient(scale).lpNorm<Eigen::Infinity>();
      const bool measured = std::isfinite(last_norm);
      const double theta = measured ? norm / last_norm : w->contraction;
      if (measured && norm <= kRoundOffLevel * options.tolerance && theta >= kRoundOffJump * step_theta) {
        outcome.converged = true;  // the correction is round-off: left out
        return outcome;
      }
      if (measured) {
        w->contraction = theta;
        if (++measures >= 2) step_theta = theta;
      }
      // Within the tolerance, the iterate is accepted once the error it leaves is within
      // kErrorLeft of it; at the last iteration of the budget, as a fallback, once that error
      // is at most the correction (theta <= 1/2).
      const bool settled = theta * norm <= kErrorLeft * options.tolerance * (1 - theta);
      const bool last = outcome.iterations >= options.max_iterations;
      if (norm <= options.tolerance && (settled || (last && theta <= 0.5))) {
        apply();
        outcome.converged = true;
        return outcome;
      }
      // A step's first correction is kept until the next one tells whether the matrix still
      // fits (a correction that the next one exceeds is undone); later ones are kept while
      // the contraction promises convergence within two more, and within the budget.
      const double passes_left = std::log(options.tolerance / norm) / std::log(theta);
      if (options.modified_newton &&
          (!measured ||
           (theta <= kReuseContraction && passes_left <= std::min(2, options.max_iterations - outcome.iterations)))) {
        last_norm = apply();
        w->kept_dq = dq;
        w->kept_mu = mu;
        undoable = true;
        continue;
      }
      if (theta >= 1 && undoable) undo();
      // Too slow to keep: the correction is dropped and this iterate gets a fresh matrix.
    }
    undoable = false;
    if (!residual(true)) {
      outcome.failure = "the residual is not finite";
      return outcome;
    }
    ++w->factorizations;
    ++outcome.full_iterations;
    w->matrix_age = 0;
    step_theta = std::numeric_limits<double>::quiet_NaN();
    measures = 0;
    if (!solver->Factorize(K, forces.damped ? &C : nullptr, s, s_C, *point->q, *lambda, constrained ? &G : nullptr)) {
      outcome.failure = constrained ? "the iteration matrix [M + sK, G^T; G, 0] is singular"
                                    : "the iteration matrix M + s K is singular";
      return outcome;
    }
    if (!solve()) {
      outcome.failure = "the Newton step is not finite";
      return outcome;
    }
    last_norm = apply();
    if (last_norm <= options.tolerance) {
      outcome.converged = true;
      return outcome;
    }
  }
  outcome.iterations = options.max_iterations;
  return outcome;
}

}  // namespace

namespace {

// The equations of motion at the evaluation point (generalized-alpha, midpoint).
StepForces PointForces(const DynamicSystem& system) {
  return {[&system](const EvaluationPoint& p, Eigen::VectorXd* F, SparseMatrix* K, SparseMatrix* C) {
            system.Forces(*p.q, *p.v, p.t, F, K, C);
          },
          system.damped()};
}

// The energy-momentum scheme: the internal force is the discrete gradient between q0 and the
// iterate q1 (DynamicSystem::DiscreteGradientForces), plus, with numerical_dissipation xi,
// a strain-rate damping of xi h at the midpoint (a mode of frequency omega then loses energy
// at the damping ratio xi omega h / 2; rigid motions are not damped).
StepForces EnergyMomentumForces(const DynamicSystem& system, const DynamicOptions& options, const Eigen::VectorXd& q0,
                                const Eigen::VectorXd& q1, double step) {
  const double eta = options.numerical_dissipation * step;
  return {[&system, &q0, &q1, eta](const EvaluationPoint& p, Eigen::VectorXd* F, SparseMatrix* K, SparseMatrix* C) {
            system.DiscreteGradientForces(q0, q1, *p.v, p.t, F, K, C);
            if (eta == 0) return;
            if (C != nullptr && !system.damped()) {  // M's pattern, as Forces sets it with damping
              if (C->nonZeros() != system.mass().nonZeros()) *C = system.mass();
              Eigen::Map<Eigen::VectorXd>(C->valuePtr(), C->nonZeros()).setZero();
            }
            system.forces().AddStrainRateDamping(*p.q, *p.v, eta, F, C);
          },
          system.damped() || eta > 0};
}

// The accepted state's step history that the schemes and the error estimate need.
struct StepHistory {
  double a_step = 0;        // generalized-alpha: the step a was formed for (its lag scales with it)
  double midpoint_lag = 0;  // midpoint: how far before t the acceleration in qdd was taken (h / 2)
};

// Generalized-alpha's a lags the acceleration by (alpha_m - alpha_f) h, to O(h^2) (Arnold &
// Bruls 2007): a step of another size first moves it to that step's lag.
void RescaleAcceleration(double step, DynamicState* state, StepHistory* history) {
  if (history->a_step != step && history->a_step > 0) {
    state->a = state->qdd + (step / history->a_step) * (state->a - state->qdd);
  }
  history->a_step = step;
}

}  // namespace

DynamicSummary IntegrateImplicit(const DynamicSystem& system, const DynamicOptions& options, const Eigen::VectorXd& q0,
                                 const Eigen::VectorXd& v0, const StepObserver& observe, const EnergyRise& rise) {
  const auto start = std::chrono::steady_clock::now();
  const bool energy_momentum = options.integrator == DynamicOptions::Integrator::kEnergyMomentum;
  // The midpoint rule and the energy-momentum scheme share the step: q_{n+1} = q_n + h v_{n+1/2}.
  const bool midpoint = energy_momentum || options.integrator == DynamicOptions::Integrator::kMidpoint;
  const Model& model = system.model();
  const ConstraintSet& constraints = system.constraints();
  if (midpoint && !constraints.empty()) {
    throw InputError(constraints.FirstPath(), std::string("the ") + IntegratorName(options.integrator) +
                                                  " integrator takes no multiplier constraints; "
                                                  "use \"generalized_alpha\"");
  }
  const double rho = options.rho_infinity;
  const double alpha_m = (2 * rho - 1) / (rho + 1), alpha_f = rho / (rho + 1);
  const double gamma = 0.5 + alpha_f - alpha_m, beta = 0.25 * (gamma + 0.5) * (gamma + 0.5);
  const Eigen::VectorXd scale = model.StepScale();
  // Beyond this a converged step whose constraints are still violated has drifted.
  const double drift_tolerance = 1e-6 * model.length_scale();
  const bool adaptive = options.error_controlled();
  const ErrorControl control(options, scale, 2);

  ImplicitStepMatrix solver(system);
  const ConsistentStart consistent = MakeConsistentStart(system, &solver, q0, v0, 0.0);
  DynamicSummary summary;
  summary.error_controlled = adaptive;
  if (!midpoint && !constraints.empty() && rho >= 1) {
    summary.warning =
        "rho_infinity = 1 leaves the index-3 multipliers undamped (Arnold & Bruls): "
        "with multiplier constraints use rho_infinity < 1, e.g. 0.8";
  }
  DynamicState state;
  state.q = q0;
  state.v = consistent.v;
  state.qdd = consistent.qdd;
  state.a = state.qdd;
  state.lambda = consistent.lambda;
  bool stopped = false;
  try {
    observe(&state);
  } catch (const StopRun& stop) {  // e.g. the first row cannot be written
    summary.message = stop.reason;
    stopped = true;
  }

  Workspace workspace;
  DynamicState next;  // the trial step, swapped with state when accepted
  StepHistory history;
  double h = options.time_step;
  StepClock clock;
  auto reject = [&](const std::string& why, double next_step) {
    ++summary.rejected_steps;
    h = next_step;
    if (h >= options.min_time_step) return true;
    std::ostringstream message;
    message << why << " at t = " << state.t << " with the smallest step " << options.min_time_step;
    summary.message = message.str();
    return false;
  };
  while (!stopped && state.t < options.end_time) {
    if (summary.steps >= options.max_steps) {
      summary.message =
          "max_steps (" + std::to_string(options.max_steps) + ") reached at t = " + std::to_string(state.t);
      break;
    }
    const bool last = options.end_time - state.t <= h * (1 + 1e-9);
    const double step = last ? options.end_time - state.t : h;
    if (!midpoint) RescaleAcceleration(step, &state, &history);
    next.t = last ? options.end_time : clock.After(step);  // land on end_time exactly
    next.lambda = state.lambda;
    next.sampled = state.sampled;
    next.energy = state.energy;
    EvaluationPoint point;
    NewtonOutcome outcome;
    Eigen::VectorXd& error_q = workspace.error_q;  // the local error estimate of the positions (error control)
    if (midpoint) {
      // Unknown q_{n+1} (next.q), predicted at constant velocity; the equations hold at the midpoint.
      point = {state.t + step / 2, &workspace.mid_q, &workspace.mid_v, &workspace.mid_a};
      next.q = state.q + step * state.v;
      auto set = [&]() {
        workspace.mid_q = 0.5 * (state.q + next.q);
        workspace.mid_v = (next.q - state.q) / step;
        workspace.mid_a = 2 * (workspace.mid_v - state.v) / step;
      };
      set();
      const StepForces forces =
          energy_momentum ? EnergyMomentumForces(system, options, state.q, next.q, step) : PointForces(system);
      outcome = SolveStep(system, forces, &solver, options, scale, step * step / 4, step / 2, &point, &next.lambda,
                          &workspace, [&](const Eigen::VectorXd& dq) {
                            next.q += 2 * dq;
                            set();
                          });
      next.v = 2 * workspace.mid_v - state.v;
      next.qdd = workspace.mid_a;
      next.a = next.qdd;
      // q_{n+1} = q_n + h v_n + h^2/2 q''(t_n + h/2) + ... leaves h^3/12 q'''; successive
      // steps' midpoint accelerations give q''' (the first step's, with q''(0)).
      const double span = step / 2 + history.midpoint_lag;
      if (adaptive) error_q = (step * step * step / (12 * span)) * (next.qdd - state.qdd);
    } else {
      // Unknown q''_{n+1} (next.qdd), predicted constant; the equations hold at t_{n+1}.
      const double ka = (1 - alpha_f) / (1 - alpha_m);
      auto update = [&]() {  // next's q, v and a from its q''
        next.a = (alpha_f * state.qdd - alpha_m * state.a + (1 - alpha_f) * next.qdd) / (1 - alpha_m);
        next.q = state.q + step * state.v + step * step * ((0.5 - beta) * state.a + beta * next.a);
        next.v = state.v + step * ((1 - gamma) * state.a + gamma * next.a);
      };
      point = {next.t, &next.q, &next.v, &next.qdd};
      next.qdd = state.qdd;
      update();
      const double s = step * step * beta * ka, s_C = step * gamma * ka;
      outcome = SolveStep(system, PointForces(system), &solver, options, scale, s, s_C, &point, &next.lambda,
                          &workspace, [&](const Eigen::VectorXd& dq) {
                            next.qdd += dq / s;
                            update();
                          });
      // With a = q''(t + (alpha_m - alpha_f) h) + O(h^2), the position update leaves
      // h^3 (beta + (alpha_m - alpha_f) / 2 - 1/6) q'''; Zienkiewicz & Xie's estimate for
      // Newmark (1991), with a's lag.
      if (adaptive) error_q = (step * step * (beta + 0.5 * (alpha_m - alpha_f) - 1.0 / 6)) * (next.a - state.a);
    }
    summary.iterations += outcome.iterations;
    std::string failure = outcome.failure;
    if (outcome.converged && !constraints.empty()) {
      Eigen::VectorXd g;
      constraints.Evaluate(next.q, next.t, &g, nullptr);
      Eigen::Index row = 0;
      if (g.cwiseAbs().maxCoeff(&row) > drift_tolerance) {
        std::ostringstream text;
        text << "constraint " << constraints.RowPath(static_cast<int>(row)) << " drifted to " << g(row);
        failure = text.str();
        outcome.converged = false;
      }
    }
    if (!outcome.converged) {
      if (!reject(failure.empty() ? "Newton did not converge" : failure, step / 2)) break;
      continue;
    }
    const double norm = adaptive ? control.Norm(error_q, state.q, next.q) : 0;
    if (adaptive && !(norm <= 1)) {
      if (!reject("the error control wants a smaller step", step * control.Factor(norm))) break;
      continue;
    }
    // A step whose energy rose beyond what its work explains solved the step equations but
    // not the motion (a step far too large for a fast transient): under error control never
    // accepted (a fixed step is the user's to keep).
    if (adaptive && rise && rise(next) > kEnergyJump) {
      ++summary.energy_rejected_steps;
      if (!reject("the energy rose more than the step's work explains", step / 2)) break;
      continue;
    }
    clock.Accept(step, next.t);
    history.midpoint_lag = step / 2;
    std::swap(state, next);
    ++summary.steps;
    summary.smallest_step = summary.steps == 1 ? step : std::min(summary.smallest_step, step);
    summary.largest_step = std::max(summary.largest_step, step);
    ++workspace.matrix_age;
    try {
      observe(&state);
    } catch (const StopRun& stop) {
      summary.message = stop.reason;
      stopped = true;
      break;
    }
    if (last) continue;
    if (adaptive) {
      // Held within a band, so that the factorized matrix (its s depends on h) serves runs of steps.
      const double factor = std::min(kMaxGrowth, control.Factor(norm));
      if (factor < 1 || factor >= kGrowthBand) h = step * factor;
      if (options.max_time_step > 0) h = std::min(h, options.max_time_step);
    } else if (outcome.full_iterations < kEasyStep && h < options.time_step) {
      // Easy as the static solver counts it: few Newton iterations (here the full ones; a
      // full iteration's check by the next residual is part of it).
      h = std::min(2 * h, options.time_step);
    }
  }
  if (state.t == options.end_time && !stopped) summary.status = SolveStatus::kConverged;
  summary.time_reached = state.t;
  summary.factorizations = workspace.factorizations;
  summary.wall_time_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace ancf
