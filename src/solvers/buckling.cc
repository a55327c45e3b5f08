#include "ancf/solvers/buckling.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Eigenvalues>

#include <ancf/input_error.h>

#include "assembly/force_assembler.h"
#include "common/format.h"
#include "solvers/lanczos.h"

namespace ancf {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

SparseMatrix Tangent(const ForceAssembler& system, const Eigen::VectorXd& q, double lambda) {
  Eigen::VectorXd R;
  SparseMatrix K;
  system.Evaluate(q, lambda, &R, &K);
  return K;
}

Eigen::VectorXd Residual(const ForceAssembler& system, const Eigen::VectorXd& q, double lambda) {
  Eigen::VectorXd R;
  system.Evaluate(q, lambda, &R, nullptr);
  return R;
}

// The largest raw-coordinate change per unit of load factor along the path tangent, each
// against its size: positions the structure's, slopes and angles 1.
double ScaledRate(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  const Eigen::VectorXd rate = model.ExpandVelocity(v) + model.Expand(q, 1) - model.Expand(q, 0);
  double largest = 0;
  for (int i = 0; i < model.num_raw(); ++i) {
    const RawKind kind = model.Kind(i);
    const bool position = kind == RawKind::kPosition || kind == RawKind::kBodyPosition;
    largest = std::max(largest, std::abs(rate(i)) / (position ? model.length_scale() : 1.0));
  }
  return largest;
}

// K_B by a fourth-order central difference along the path tangent (v, 1). The loads are
// dead, so K depends on lambda through the state only and changes by a relative O(1) when the
// scaled state does. The step moves the scaled state by h m = 1e-3 (~eps^(1/5)): the
// truncation error is then ~(h m)^4 = 1e-12, and the round-off, eps / (h m) for K's largest
// entries, is amplified for a smooth buckling shape by the ratio of the bending entries
// (EI/h_e^3) to the load's (P/h_e), ~N^2 for N elements. Measured on columns of 160
// elements (docs/eigen-analyses.md): 4e-8 relative at h m = 1e-2 (truncation), <= 3e-9
// (EA L^2/EI = 1e5) to 1e-7 (1e3, round-off) at 1e-3, 1e-6 at 1e-5.
SparseMatrix PathDerivative(const ForceAssembler& system, const SparseLDLT& KA, const Eigen::VectorXd& q, double lambda,
                            double* step) {
  const double h0 = 1e-3 * std::max(1.0, std::abs(lambda));
  const Eigen::VectorXd dR = (Residual(system, q, lambda + h0) - Residual(system, q, lambda - h0)) / (2 * h0);
  const Eigen::VectorXd v = -KA.Solve(dR);
  const double rate = ScaledRate(system.model(), q, v);
  const double h = rate > 0 ? 1e-3 / rate : h0;
  *step = h;
  auto at = [&](double t) { return Tangent(system, q + t * v, lambda + t); };
  const SparseMatrix near = at(h) - at(-h), far = at(2 * h) - at(-2 * h);
  return (8 * near - far) / (12 * h);
}

// Dense: K_B phi = theta K_A phi, mu = -1/theta; theta at round-off (|theta| <= 100 eps
// max|theta|) is no buckling.
void DenseBuckling(const SparseMatrix& KA, const SparseMatrix& KB, int count, Buckling* b) {
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver{Eigen::MatrixXd(KB), Eigen::MatrixXd(KA)};
  const Eigen::VectorXd theta = solver.eigenvalues();  // ascending: the most negative first
  const double zero = 100 * kEps * theta.cwiseAbs().maxCoeff();
  int positive = 0;
  while (positive < theta.size() && theta(positive) < -zero) ++positive;
  const int found = std::min(count, positive);
  b->factors = -theta.head(found).cwiseInverse();
  b->shapes = solver.eigenvectors().leftCols(found);
  if (found == 0) return;
  const double top = b->factors(found - 1);
  for (Eigen::Index k = theta.size() - 1; k >= 0 && theta(k) > zero && 1 / theta(k) < top; --k) ++b->reversed;
}

// Sparse: Spectra's buckling mode on K_A x = mu K_G x, K_G = -K_B, the shift below the lowest
// mu: from an upper bound on it, the Rayleigh quotient x^T K_A x / -x^T K_B x of a few inverse
// iterates x <- K_A^-1 (-K_B) x (they turn to the smallest |mu|), halved, then divided by 8
// until the inertia of K_A + sigma K_B finds no mu below it, then bisected up to within 10 %
// of the lowest mu.
void SparseBuckling(const SparseMatrix& KA, const SparseLDLT& KA_ldlt, const SparseMatrix& KB, int count,
                    const BucklingOptions& options, EigenProgress* progress, Buckling* b) {
  double bound = std::numeric_limits<double>::infinity();
  Eigen::VectorXd x(KA.rows());
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = std::sin(1.0 + 0.7 * static_cast<double>(i));
  for (int k = 0; k < 6; ++k) {
    x = KA_ldlt.Solve(-(KB * x));
    x /= x.norm();
    const double curvature = -x.dot(KB * x);
    if (curvature > 0) bound = std::min(bound, x.dot(KA * x) / curvature);
  }
  b->factors.resize(0);
  b->shapes.resize(KA.rows(), 0);
  if (!std::isfinite(bound)) return;
  const SparseMatrix KG = -KB;
  ShiftedFactor factor(KA, KG, progress, options.observer);
  double sigma = bound / 2, above = bound;
  for (; CountBelow(&factor, sigma) > 0; sigma /= 8) above = sigma;
  // Lanczos converges to a relative tolerance on theta / (theta - sigma): a shift within 10 %
  // of the lowest factor keeps the factors' errors at that tolerance (bisection by inertia).
  while (above > 1.1 * sigma) {
    const double middle = std::sqrt(sigma * above);
    (CountBelow(&factor, middle) > 0 ? above : sigma) = middle;
  }
  const Eigenpairs pairs = LowestAbove(&factor, KA, KG, count, sigma, true);
  b->shapes = pairs.vectors;
  // Rayleigh quotients: second-order in the Lanczos vectors' error (which the tolerance on
  // theta / (theta - sigma) leaves at ~1e-9 of mu).
  b->factors.resize(count);
  for (int k = 0; k < count; ++k) {
    const Eigen::VectorXd phi = pairs.vectors.col(k);
    b->factors(k) = phi.dot(KA * phi) / -phi.dot(KB * phi);
  }
  ShiftedFactor reversed(KA, KB, progress, options.observer);
  b->reversed = CountBelow(&reversed, b->factors(count - 1));
}

}  // namespace

Buckling ComputeBuckling(const Model& model, const Eigen::VectorXd& q, double lambda, const BucklingOptions& options) {
  if (const std::string follower = model.FirstFollowerLoad(); !follower.empty()) {
    throw InputError(follower, "a follower load makes the tangent unsymmetric: no linear buckling analysis");
  }
  if (model.loads().empty() && !model.driven()) {
    throw InputError("loads", "a buckling analysis needs a load: none given");
  }
  const ForceAssembler system(model);
  const SparseMatrix KA = Tangent(system, q, lambda);
  SparseLDLT KA_ldlt;
  KA_ldlt.Analyze(KA);
  const bool regular = KA_ldlt.Factorize(KA);
  const int negative = regular ? KA_ldlt.NegativePivots() : 0;
  if (!regular || negative > 0) {
    throw InputError("analysis", "the tangent at the base state (load factor " + std::to_string(lambda) + ") is " +
                                     (regular ? "indefinite, " + std::to_string(negative) +
                                                    " unstable modes: the state is not stable"
                                              : "singular: a rigid motion or a mechanism") +
                                     "; linear buckling needs a stable base state");
  }
  EigenProgress progress;
  progress.phase = "tangent derivative";
  if (options.observer) options.observer(progress);
  Buckling b;
  b.base_load_factor = lambda;
  const SparseMatrix KB = PathDerivative(system, KA_ldlt, q, lambda, &b.step);
  const int dofs = model.num_dofs();
  const int count = std::min(options.count, dofs);
  const bool dense = DenseEigenSolve(options.method, count, dofs);
  b.method = dense ? "dense" : "sparse";
  if (dense) {
    progress.phase = "dense";
    if (options.observer) options.observer(progress);
    DenseBuckling(KA, KB, count, &b);
  } else {
    SparseBuckling(KA, KA_ldlt, KB, count, options, &progress, &b);
  }
  b.load_factors = b.factors.array() + lambda;
  if (b.factors.size() < options.count) {
    b.warning = std::to_string(options.count) + " buckling factors asked for; " + std::to_string(b.factors.size()) +
                " found (the load does not buckle the model in the others)";
  }
  if (b.reversed > 0) {
    AppendWarning(&b.warning, "the reversed load buckles too: " + std::to_string(b.reversed) + " factors in (-" +
                                  std::to_string(b.factors(b.factors.size() - 1)) + ", 0)");
  }
  return b;
}

}  // namespace ancf
