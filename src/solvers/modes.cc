#include "ancf/solvers/modes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <ancf/input_error.h>

#include "assembly/force_assembler.h"
#include "assembly/mass_matrix.h"
#include "common/format.h"
#include "solvers/lanczos.h"

namespace ancf {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// The translations in x and y and the infinitesimal rotation about the origin at raw state x:
// positions (1, 0), (0, 1), (-y, x); slopes 0, 0, (-s_y, s_x); bodies' angles 0, 0, 1.
Eigen::MatrixXd RawRigidMotions(const Model& model, const Eigen::VectorXd& x) {
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(model.num_raw(), 3);
  auto point = [&](int v, bool translates) {
    if (translates) R(v, 0) = R(v + 1, 1) = 1;
    R(v, 2) = -x(v + 1);
    R(v + 1, 2) = x(v);
  };
  for (size_t b = 0; b < model.beams().size(); ++b) {
    for (int node = 0; node <= model.beams()[b].elements; ++node) {
      point(model.RawIndex(static_cast<int>(b), node, 0), true);
      point(model.RawIndex(static_cast<int>(b), node, 2), false);
    }
  }
  for (size_t b = 0; b < model.bodies().size(); ++b) {
    point(model.BodyRawIndex(static_cast<int>(b), 0), true);
    R(model.BodyRawIndex(static_cast<int>(b), 2), 2) = 1;
  }
  return R;
}

// An M-orthonormal basis of the rigid motions seen in the free coordinates (each dof takes
// its raw coordinate's value); empty when the supports leave none.
Eigen::MatrixXd RigidBasis(const Model& model, const Eigen::VectorXd& x, const SparseMatrix& M) {
  const Eigen::MatrixXd raw = RawRigidMotions(model, x);
  Eigen::MatrixXd R(model.num_dofs(), 3);
  for (int d = 0; d < model.num_dofs(); ++d) R.row(d) = raw.row(model.DofRaw(d));
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> gram(R.transpose() * (M * R));
  const Eigen::VectorXd g = gram.eigenvalues();
  std::vector<int> kept;
  for (int k = 0; k < 3; ++k) {
    if (g(k) > 1e-12 * g(2)) kept.push_back(k);
  }
  Eigen::MatrixXd Q(model.num_dofs(), kept.size());
  for (size_t k = 0; k < kept.size(); ++k) Q.col(k) = R * gram.eigenvectors().col(kept[k]) / std::sqrt(g(kept[k]));
  return Q;
}

// Kinds from omega^2; the zero-energy ones (a contiguous block, as the values ascend) split
// into rigid motions and mechanisms: the block's basis is rotated so that its first vectors
// span its intersection with the rigid motions (singular values of Z^T M Q at 1), each
// vector's omega^2 then its Rayleigh quotient.
void Classify(const Model& model, const Eigen::VectorXd& x, const SparseMatrix& K, const SparseMatrix& M, double zero,
              Modes* modes) {
  const Eigen::Index n = modes->omega_squared.size();
  modes->kinds.assign(n, ModeKind::kVibration);
  Eigen::Index first = 0, last = 0;  // the zero block [first, last)
  while (first < n && modes->omega_squared(first) < -zero) modes->kinds[first++] = ModeKind::kUnstable;
  for (last = first; last < n && std::abs(modes->omega_squared(last)) <= zero; ++last) {
    modes->kinds[last] = ModeKind::kMechanism;
  }
  if (last > first) {
    const Eigen::MatrixXd Q = RigidBasis(model, x, M);
    Eigen::MatrixXd Z = modes->shapes.middleCols(first, last - first);
    if (Q.cols() > 0) {
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Z.transpose() * (M * Q), Eigen::ComputeFullU);
      Z = Z * svd.matrixU();
      for (Eigen::Index k = 0; k < svd.singularValues().size(); ++k) {
        if (svd.singularValues()(k) >= 1 - 1e-6) modes->kinds[first + k] = ModeKind::kRigidBody;
      }
    }
    modes->shapes.middleCols(first, last - first) = Z;
    for (Eigen::Index k = first; k < last; ++k) {
      modes->omega_squared(k) = Z.col(k - first).dot(K * Z.col(k - first));
    }
  }
  modes->omega.resize(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double w2 = modes->omega_squared(k);
    modes->omega(k) = std::copysign(std::sqrt(std::abs(w2)), w2);
  }
}

// Every mode; `zero` becomes 100 eps max |omega^2|.
Modes DenseModes(const SparseMatrix& K, const SparseMatrix& M, const EigenOptions& options, EigenProgress* progress,
                 double* zero) {
  progress->phase = "dense";
  if (options.observer) options.observer(*progress);
  // Only the lower triangles are read; K's is exact (the kernels fill both from one value).
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver{Eigen::MatrixXd(K), Eigen::MatrixXd(M)};
  Modes modes;
  modes.method = "dense";
  modes.omega_squared = solver.eigenvalues();
  modes.shapes = solver.eigenvectors();
  *zero = 100 * kEps * modes.omega_squared.cwiseAbs().maxCoeff();
  modes.unstable = static_cast<int>((modes.omega_squared.array() < -*zero).count());
  return modes;
}

// The `count` lowest modes by shift-invert Lanczos. The shift starts just below the zero
// modes' round-off band (-zero) and moves down tenfold until the inertia says no eigenvalue
// lies below it (unstable modes). `zero` is 100 eps max_i K_ii / M_ii: each ratio is the
// Rayleigh quotient of a unit vector, so a lower bound on the largest omega^2.
Modes SparseModes(const SparseMatrix& K, const SparseMatrix& M, int count, const EigenOptions& options,
                  EigenProgress* progress, double* zero) {
  double largest = 0;
  for (Eigen::Index i = 0; i < K.rows(); ++i) largest = std::max(largest, std::abs(K.coeff(i, i)) / M.coeff(i, i));
  *zero = 100 * kEps * largest;
  ShiftedFactor factor(K, M, progress, options.observer);
  Modes modes;
  modes.method = "sparse";
  double sigma = -std::max(*zero, std::numeric_limits<double>::min());
  modes.unstable = CountBelow(&factor, sigma);
  for (int below = modes.unstable; below > 0; below = CountBelow(&factor, sigma)) sigma *= 10;
  const Eigenpairs pairs = LowestAbove(&factor, K, M, count, sigma, false);
  modes.omega_squared = pairs.values;
  modes.shapes = pairs.vectors;
  return modes;
}

// DenseEigenSolve, saying so when the sparse method was asked for.
bool UseDense(const EigenOptions& options, int dofs, std::string* warning) {
  const bool dense = DenseEigenSolve(options.method, options.count, dofs);
  if (options.method == EigenMethod::kSparse && dense) {
    AppendWarning(warning, "the sparse method gives at most half the modes (" + std::to_string(dofs / 2) + " of " +
                               std::to_string(dofs) + "): dense used");
  }
  return dense;
}

}  // namespace

Modes ComputeModes(const Model& model, const Eigen::VectorXd& q, double lambda, const EigenOptions& options) {
  const SparseMatrix M = AssembleMassMatrix(model);
  if (const std::string follower = model.FirstFollowerLoad(); !follower.empty()) {
    throw InputError(follower, "a follower load makes the tangent unsymmetric: no real modes");
  }
  const ForceAssembler system(model);
  Eigen::VectorXd R;
  SparseMatrix K;
  system.Evaluate(q, lambda, &R, &K);
  const int dofs = model.num_dofs();
  std::string warning;
  if (options.count > dofs) {
    warning =
        std::to_string(options.count) + " modes asked for; the model has " + std::to_string(dofs) + " dofs, all given";
  }
  EigenProgress progress;
  double zero = 0;
  Modes modes;
  if (UseDense(options, dofs, &warning)) {
    modes = DenseModes(K, M, options, &progress, &zero);
    const int count = options.count == 0 ? dofs : std::min(options.count, dofs);
    modes.omega_squared.conservativeResize(count);
    modes.shapes.conservativeResize(Eigen::NoChange, count);
  } else {
    modes = SparseModes(K, M, options.count, options, &progress, &zero);
  }
  modes.warning = warning;
  Classify(model, model.Expand(q, lambda), K, M, zero, &modes);
  return modes;
}

}  // namespace ancf
