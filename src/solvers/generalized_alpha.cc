#include "solvers/generalized_alpha.h"

#include <Eigen/SparseCholesky>
#include <chrono>
#include <cmath>
#include <sstream>

#include "assembly/mass_matrix.h"
#include "assembly/static_system.h"
#include "common/input_error.h"

namespace ancf {

Eigen::VectorXd InitialVelocities(const Model& model) {
  const InitialMotion& m = model.scene().initial;
  const Eigen::VectorXd& x = model.reference();
  Eigen::VectorXd v(model.num_dofs());
  for (int d = 0; d < model.num_dofs(); ++d) {
    const int raw = model.DofRaw(d), c = raw % 4, base = raw - c;
    // Positions move with the rigid field; slopes turn with it (no translation).
    const Eigen::Vector2d p = c < 2 ? Eigen::Vector2d(x.segment<2>(base) - m.center) : Eigen::Vector2d(x.segment<2>(base + 2));
    const Eigen::Vector2d turn(-m.angular_velocity * p.y(), m.angular_velocity * p.x());
    v(d) = turn(c % 2) + (c < 2 ? m.velocity(c) : 0.0);
  }
  return v;
}

DynamicSummary IntegrateGeneralizedAlpha(const Model& model, const DynamicOptions& options,
                                         const Eigen::VectorXd& q0, const Eigen::VectorXd& v0,
                                         const std::function<void(const DynamicState&)>& observe) {
  const auto start = std::chrono::steady_clock::now();
  if (const std::string follower = model.FirstFollowerLoad(); !follower.empty()) {
    throw InputError(follower, "follower loads are not supported in dynamics yet");
  }
  const StaticSystem system(model);

  const double rho = options.rho_infinity;
  const double alpha_m = (2 * rho - 1) / (rho + 1), alpha_f = rho / (rho + 1);
  const double gamma = 0.5 + alpha_f - alpha_m, beta = 0.25 * (gamma + 0.5) * (gamma + 0.5);
  const double beta_prime = beta * (1 - alpha_f) / (1 - alpha_m);

  // M in K's pattern (M's entries are a subset), so the iteration matrix is a value-wise sum.
  const SparseMatrix M = SparseMatrix(system.pattern() * 0.0 + AssembleMassMatrix(model));
  ANCF_CHECK(M.nonZeros() == system.pattern().nonZeros());
  const Eigen::VectorXd scale = model.StepScale();

  DynamicSummary summary;
  DynamicState state;
  state.q = q0;
  state.v = v0;
  Eigen::VectorXd R, r, dq;
  SparseMatrix K, S = M;  // S = M + c K, value by value: one pattern for M, K and S
  system.Evaluate(q0, 1.0, &R, nullptr);
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
  ldlt.compute(M);  // also the symbolic analysis of every iteration matrix to come
  state.qdd = ldlt.solve(-R);
  state.a = state.qdd;
  observe(state);

  double h = options.time_step;
  while (state.t < options.end_time) {
    const bool last = options.end_time - state.t <= h * (1 + 1e-9);
    const double step = last ? options.end_time - state.t : h;
    const double c = step * step * beta_prime;  // dq / dqdd_{n+1}
    DynamicState next = state;
    next.t = last ? options.end_time : state.t + step;  // land on end_time exactly
    bool converged = false;
    std::string failure;
    // Predictor: q''_{n+1} = q''_n.
    auto update = [&](const Eigen::VectorXd& qdd) {
      next.qdd = qdd;
      next.a = (alpha_f * state.qdd - alpha_m * state.a + (1 - alpha_f) * qdd) / (1 - alpha_m);
      next.q = state.q + step * state.v + step * step * ((0.5 - beta) * state.a + beta * next.a);
      next.v = state.v + step * ((1 - gamma) * state.a + gamma * next.a);
    };
    update(state.qdd);
    int iteration = 0;
    for (iteration = 1; iteration <= options.max_iterations; ++iteration) {
      system.Evaluate(next.q, 1.0, &R, &K);
      r = M * next.qdd + R;
      if (!r.allFinite()) {
        failure = "the residual is not finite";
        break;
      }
      Eigen::Map<Eigen::VectorXd>(S.valuePtr(), S.nonZeros()) =
          Eigen::Map<const Eigen::VectorXd>(M.valuePtr(), M.nonZeros()) +
          c * Eigen::Map<const Eigen::VectorXd>(K.valuePtr(), K.nonZeros());
      ldlt.factorize(S);
      if (ldlt.info() != Eigen::Success) {
        failure = "the iteration matrix M + h^2 beta' K is singular";
        break;
      }
      dq = ldlt.solve(-c * r);
      if (!dq.allFinite()) {
        failure = "the Newton step is not finite";
        break;
      }
      update(next.qdd + dq / c);
      if (dq.cwiseQuotient(scale).lpNorm<Eigen::Infinity>() <= options.tolerance) {
        converged = true;
        break;
      }
    }
    summary.iterations += std::min(iteration, options.max_iterations);
    if (!converged) {
      ++summary.rejected_steps;
      h = step / 2;
      if (h < options.min_time_step) {
        std::ostringstream message;
        message << (failure.empty() ? "Newton did not converge" : failure) << " at t = " << state.t
                << " with the smallest step " << options.min_time_step;
        summary.message = message.str();
        summary.status = StaticSummary::Status::kNotConverged;
        break;
      }
      continue;
    }
    state = next;
    ++summary.steps;
    observe(state);
    if (iteration <= kEasyStep && h < options.time_step) h = std::min(2 * h, options.time_step);
  }
  if (state.t == options.end_time) summary.status = StaticSummary::Status::kConverged;
  summary.time_reached = state.t;
  summary.wall_time_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace ancf
