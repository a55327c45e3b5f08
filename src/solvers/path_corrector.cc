#include "solvers/path_corrector.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/check.h"

namespace ancf {
namespace {

StepSolver::Result Failure(SolveStatus status, const std::string& message, StepSolver::Result result) {
  result.status = status;
  result.message = message;
  return result;
}

}  // namespace

PathCorrector::PathCorrector(const Model& model, const StaticOptions& options)
    : system_(model), options_(options), scale_(model.StepScale()), factorization_(model, system_.symmetric()) {}

bool PathCorrector::Calibrate(const PathVector& reference) {
  if (!FactorizeAt(reference)) return false;
  const double psi = Tangent().cwiseQuotient(scale_).norm();
  if (!(psi > 0) || !std::isfinite(psi)) return false;  // message() empty: the loads move nothing
  psi_squared_ = psi * psi;
  norm_ = 1 / (2 * psi_squared_);
  return true;
}

double PathCorrector::Inner(const PathVector& a, const PathVector& b) const {
  return norm_ * (a.q.cwiseQuotient(scale_).dot(b.q.cwiseQuotient(scale_)) + psi_squared_ * a.lambda * b.lambda);
}

StepSolver::Result PathCorrector::Correct(const Constraint& constraint, PathVector* z, bool near_critical) {
  using Kind = Constraint::Kind;
  StepSolver::Result result;
  Eigen::VectorXd R;
  PathVector normal = constraint.normal;
  if (constraint.kind == Kind::kFixedPlane) {
    const double length = Length(normal);
    normal.q /= length;
    normal.lambda /= length;
  }
  for (int iteration = 1; iteration <= options_.max_iterations; ++iteration) {
    result.force_scale = system_.Evaluate(z->q, z->lambda, &R, &K_);
    result.residual_norm = R.lpNorm<Eigen::Infinity>();
    if (observer_) observer_({z->lambda, iteration, result.residual_norm});
    if (!std::isfinite(result.residual_norm)) {
      return Failure(SolveStatus::kNonFinite, "the residual is not finite", result);
    }
    // The constraint's value and normal at z, in the metric (unit normal: g is a distance).
    PathVector offset{z->q - constraint.point.q, z->lambda - constraint.point.lambda};
    double g = 0;
    if (constraint.kind == Kind::kLoadFactor) {
      g = offset.lambda;
    } else if (constraint.kind == Kind::kFixedPlane) {
      g = Inner(normal, offset);
    } else {
      normal = offset;  // the increment so far: the correction stays orthogonal to it
    }
    const bool balanced = result.residual_norm <= options_.tolerance * result.force_scale &&
                          std::abs(g) <= options_.tolerance * std::max(1.0, std::abs(z->lambda));
    if (!factorization_.Factorize(K_, !near_critical))
      return Failure(SolveStatus::kSingular, factorization_.message(), result);
    const Eigen::VectorXd dq_R = factorization_.Solve(-R);
    const Eigen::VectorXd dq_Q = factorization_.Solve(LoadVector(system_.model(), z->q, z->lambda));
    double dl = -g;
    if (constraint.kind != Kind::kLoadFactor) {
      const double along = Inner(normal, {dq_Q, 1.0});
      if (!(std::abs(along) > 0)) {
        return Failure(SolveStatus::kSingular, "the arc-length constraint is tangent to no direction of the path",
                       result);
      }
      dl = -(g + Inner(normal, {dq_R, 0.0})) / along;
    }
    const Eigen::VectorXd step = dq_R + dl * dq_Q;
    if (!step.allFinite() || !std::isfinite(dl)) {
      return Failure(SolveStatus::kSingular, "the Newton step is not finite: singular tangent", result);
    }
    z->q += step;
    z->lambda += dl;
    result.iterations = iteration;
    // A balanced state still takes the correction it implies: with quadratic convergence the
    // error after it is the square of what the residual test let through.
    const bool small = step.cwiseQuotient(scale_).lpNorm<Eigen::Infinity>() <= options_.tolerance &&
                       std::abs(dl) <= options_.tolerance * std::max(1.0, std::abs(z->lambda));
    if (balanced || small) {
      result.force_scale = system_.Evaluate(z->q, z->lambda, &R, nullptr);
      result.residual_norm = R.lpNorm<Eigen::Infinity>();
      if (!std::isfinite(result.residual_norm)) {
        return Failure(SolveStatus::kNonFinite, "the residual is not finite", result);
      }
      result.status = SolveStatus::kConverged;
      return result;
    }
  }
  std::ostringstream message;
  message << "Newton did not converge in " << options_.max_iterations << " iterations (residual "
          << result.residual_norm << ")";
  return Failure(SolveStatus::kNotConverged, message.str(), result);
}

bool PathCorrector::FactorizeAt(const PathVector& z) {
  Eigen::VectorXd R;
  system_.Evaluate(z.q, z.lambda, &R, &K_);
  Q_ = LoadVector(system_.model(), z.q, z.lambda);
  return factorization_.Factorize(K_, /*check_pivots=*/false);
}

Eigen::VectorXd PathCorrector::Tangent() const {
  return factorization_.Solve(Q_);
}

double PathCorrector::NearestZeroEigenvalue(Eigen::VectorXd* phi) const {
  ANCF_CHECK(system_.symmetric());
  const Eigen::Index n = scale_.size();
  // A fixed start, rich in every component, so the result is the same run to run.
  Eigen::VectorXd x(n);
  for (Eigen::Index i = 0; i < n; ++i) x(i) = 1 + 0.5 * std::sin(1.7 * static_cast<double>(i) + 0.3);
  x.normalize();
  double mu = 0;
  for (int k = 0; k < 200; ++k) {
    // y = (S K S)^-1 x = S^-1 K^-1 S^-1 x
    Eigen::VectorXd y = factorization_.Solve(x.cwiseQuotient(scale_)).cwiseQuotient(scale_);
    x = y / y.norm();
    const Eigen::VectorXd v = x.cwiseProduct(scale_);
    const double next = v.dot(K_ * v);
    const bool settled = k > 2 && std::abs(next - mu) <= 1e-14 * std::abs(next);
    mu = next;
    if (settled) break;
  }
  *phi = x.cwiseProduct(scale_);
  *phi /= phi->lpNorm<Eigen::Infinity>();
  return mu;
}

double PathCorrector::LoadAlignment(const Eigen::VectorXd& phi) const {
  const Eigen::VectorXd a = phi.cwiseQuotient(scale_), b = Q_.cwiseProduct(scale_);
  return std::abs(a.dot(b)) / (a.norm() * b.norm());
}

}  // namespace ancf
