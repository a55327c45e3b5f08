#include <chrono>
#include <cmath>
#include <random>
#include <sstream>

#include <ancf/input_error.h>

#include "dynamics/dynamic_system.h"
#include "linalg/sparse_ldlt.h"
#include "solvers/error_control.h"
#include "solvers/integrators.h"

namespace ancf {
namespace {

// h omega beyond which the scheme amplifies an undamped mode: RK4 is stable on the
// imaginary axis up to 2 sqrt(2); Dormand-Prince's region meets the axis only near 0, and
// |R(i h omega)| reaches 1.44 at h omega = 3, beyond which its error control cannot keep up.
constexpr double kRk4Limit = 2.828;
constexpr double kDopriLimit = 3.0;

std::string Show(double value) {
  std::ostringstream out;
  out.precision(3);
  out << value;
  return out.str();
}

// The largest eigenvalue of M^-1 K at q (K applied as a central difference of forces, so no
// stiffness kernel runs), by power iteration: its square root is the highest frequency.
template <typename Solve>
double HighestFrequency(const DynamicSystem& system, const Eigen::VectorXd& q, const Solve& solve, long* evaluations) {
  const int n = static_cast<int>(q.size());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n), scale = system.model().StepScale();
  std::mt19937 random(12345);  // fixed: the estimate, and so the refusal, is reproducible
  std::uniform_real_distribution<double> uniform(-1, 1);
  Eigen::VectorXd x(n), Fp, Fm;
  for (int i = 0; i < n; ++i) x(i) = uniform(random) * scale(i);
  double lambda = 0;
  for (int k = 0; k < 60; ++k) {
    x /= x.cwiseQuotient(scale).lpNorm<Eigen::Infinity>();
    const double eps = 1e-6;
    system.Forces(q + eps * x, zero, 0, &Fp, nullptr, nullptr);
    system.Forces(q - eps * x, zero, 0, &Fm, nullptr, nullptr);
    *evaluations += 2;
    const Eigen::VectorXd y = solve((Fp - Fm) / (2 * eps));
    const double next = y.dot(system.mass() * x) / x.dot(system.mass() * x);  // Rayleigh quotient
    x = y;
    if (k > 10 && std::abs(next - lambda) <= 1e-4 * std::abs(next)) {
      lambda = next;
      break;
    }
    lambda = next;
  }
  return std::sqrt(std::max(lambda, 0.0));
}

}  // namespace

DynamicSummary IntegrateExplicit(const DynamicSystem& system, const DynamicOptions& options, const Eigen::VectorXd& q0,
                                 const Eigen::VectorXd& v0, const StepObserver& observe) {
  const auto start = std::chrono::steady_clock::now();
  const bool adaptive = options.integrator == DynamicOptions::Integrator::kDopri5;
  const char* name = adaptive ? "dopri5" : "rk4";
  const Model& model = system.model();
  if (!system.constraints().empty()) {
    throw InputError(system.constraints().FirstPath(), std::string("needs multipliers, which the explicit ") + name +
                                                           " integrator does not take; use \"generalized_alpha\"");
  }
  SparseLDLT mass;
  mass.Analyze(system.mass());
  if (!mass.Factorize(system.mass())) throw InputError("beams", "the mass matrix is singular");
  DynamicSummary summary;
  summary.error_controlled = adaptive;
  auto solve = [&](const Eigen::VectorXd& f) -> Eigen::VectorXd { return mass.Solve(f); };

  // Refuse a step or a run that stiffness makes absurd.
  summary.omega_max = HighestFrequency(system, q0, solve, &summary.force_evaluations);
  const double limit = adaptive ? kDopriLimit : kRk4Limit;
  const double stable_step = summary.omega_max > 0 ? limit / summary.omega_max : options.end_time;
  const double needed = options.end_time / std::min(stable_step, adaptive ? options.end_time : options.time_step);
  if (!adaptive && options.time_step > stable_step) {
    throw InputError("analysis.time_step",
                     "rk4 is unstable at this step: h omega_max = " + Show(options.time_step * summary.omega_max) +
                         " > 2.83 (omega_max ~ " + Show(summary.omega_max) + " rad/s); the largest stable step is ~" +
                         Show(stable_step) + ", " + Show(options.end_time / stable_step) +
                         " steps; a stiff scene wants \"generalized_alpha\"");
  }
  if (needed > static_cast<double>(options.max_steps)) {
    throw InputError("analysis.max_steps", std::string(name) + " would need ~" + Show(needed) + " steps (omega_max ~ " +
                                               Show(summary.omega_max) + " rad/s, stable step ~" + Show(stable_step) +
                                               "), more than max_steps " + std::to_string(options.max_steps) +
                                               "; a stiff scene wants \"generalized_alpha\"");
  }
  if (adaptive && needed > 1e5) {
    summary.warning = "stiffness holds the step near " + Show(stable_step) + " (omega_max ~ " +
                      Show(summary.omega_max) + " rad/s): ~" + Show(needed) +
                      " steps; \"generalized_alpha\" takes far larger steps";
  }

  const int n = model.num_dofs();
  auto accel = [&](double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v) -> Eigen::VectorXd {
    Eigen::VectorXd F;
    system.Forces(q, v, t, &F, nullptr, nullptr);
    ++summary.force_evaluations;
    return solve(-F);
  };
  DynamicState state;
  state.q = q0;
  state.v = v0;
  state.qdd = accel(0, q0, v0);
  state.a = state.qdd;
  std::string failure;
  try {
    observe(&state);
  } catch (const StopRun& stop) {  // e.g. the first row cannot be written
    failure = stop.reason;
  }

  const ErrorControl control(options, model.StepScale(), 4);
  double h = options.time_step;
  StepClock clock;
  while (failure.empty() && state.t < options.end_time) {
    if (summary.steps >= options.max_steps) {
      failure = "max_steps (" + std::to_string(options.max_steps) + ") reached";
      break;
    }
    const bool last = options.end_time - state.t <= h * (1 + 1e-9);
    const double step = last ? options.end_time - state.t : h;
    const double t = state.t;
    const Eigen::VectorXd &q = state.q, &v = state.v;
    DynamicState next;
    next.t = last ? options.end_time : clock.After(step);
    if (!adaptive) {
      // Classical RK4 on (q, v); k_i = (v_i, a_i).
      const Eigen::VectorXd& a1 = state.qdd;
      const Eigen::VectorXd v2 = v + 0.5 * step * a1, q2 = q + 0.5 * step * v;
      const Eigen::VectorXd a2 = accel(t + step / 2, q2, v2);
      const Eigen::VectorXd v3 = v + 0.5 * step * a2, q3 = q + 0.5 * step * v2;
      const Eigen::VectorXd a3 = accel(t + step / 2, q3, v3);
      const Eigen::VectorXd v4 = v + step * a3, q4 = q + step * v3;
      const Eigen::VectorXd a4 = accel(t + step, q4, v4);
      next.q = q + step / 6 * (v + 2 * v2 + 2 * v3 + v4);
      next.v = v + step / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
      next.qdd = accel(next.t, next.q, next.v);  // the next step's first stage
    } else {
      // Dormand-Prince 5(4) with the first-same-as-last stage.
      static const double c[7] = {0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1, 1};
      static const double A[7][6] = {{0},
                                     {1.0 / 5},
                                     {3.0 / 40, 9.0 / 40},
                                     {44.0 / 45, -56.0 / 15, 32.0 / 9},
                                     {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
                                     {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
                                     {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
      static const double e[7] = {71.0 / 57600,      0,          -71.0 / 16695, 71.0 / 1920,
                                  -17253.0 / 339200, 22.0 / 525, -1.0 / 40};
      Eigen::VectorXd kq[7], kv[7];
      kq[0] = v;
      kv[0] = state.qdd;
      for (int i = 1; i < 7; ++i) {
        Eigen::VectorXd qi = q, vi = v;
        for (int j = 0; j < i; ++j) {
          if (A[i][j] == 0) continue;
          qi += step * A[i][j] * kq[j];
          vi += step * A[i][j] * kv[j];
        }
        kq[i] = vi;
        kv[i] = accel(t + c[i] * step, qi, vi);
        if (i == 6) {
          next.q = std::move(qi);
          next.v = std::move(vi);
        }
      }
      Eigen::VectorXd err_q = Eigen::VectorXd::Zero(n), err_v = Eigen::VectorXd::Zero(n);
      for (int i = 0; i < 7; ++i) {
        err_q += step * e[i] * kq[i];
        err_v += step * e[i] * kv[i];
      }
      const double norm = control.Norm(err_q, err_v, q, next.q, v, next.v);
      if (!std::isfinite(norm)) {
        failure = "the state is not finite";
        break;
      }
      const double factor = control.Factor(norm);
      if (norm > 1) {
        ++summary.rejected_steps;
        h = step * factor;
        if (h < options.min_time_step) {
          failure = "the error control wants a step below min_time_step " + Show(options.min_time_step);
          break;
        }
        continue;
      }
      next.qdd = kv[6];
      if (!last) h = step * factor;
    }
    if (!next.q.allFinite() || !next.v.allFinite() || !next.qdd.allFinite()) {
      failure = "the state is not finite";
      break;
    }
    next.a = next.qdd;
    clock.Accept(step, next.t);
    state = std::move(next);
    ++summary.steps;
    summary.smallest_step = summary.steps == 1 ? step : std::min(summary.smallest_step, step);
    summary.largest_step = std::max(summary.largest_step, step);
    try {
      observe(&state);
    } catch (const StopRun& stop) {
      summary.message = stop.reason;  // it says when
      break;
    }
  }
  if (!failure.empty()) {
    std::ostringstream message;
    message << failure << " at t = " << state.t;
    summary.message = message.str();
  }
  if (state.t == options.end_time && summary.message.empty()) summary.status = SolveStatus::kConverged;
  summary.time_reached = state.t;
  summary.wall_time_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace ancf
