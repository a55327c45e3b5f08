#pragma once

// The factorization of a tangent K = dR/dq that the static solvers share: LDL^T when K is
// symmetric (with its inertia, the stability of the state), sparse LU when follower loads make
// it unsymmetric. The symbolic analysis is done on the first factorization and reused.

#include <string>

#include <Eigen/Core>
#include <Eigen/SparseLU>

#include <ancf/model/model.h>

#include "linalg/sparse_ldlt.h"
#include "linalg/sparse_matrix.h"

namespace ancf {

class TangentFactorization {
 public:
  TangentFactorization(const Model& model, bool symmetric) : model_(model), symmetric_(symmetric) {}

  // False, with `message` naming the coordinate where it can, when K is singular: a zero pivot,
  // or (`check_pivots`) a pivot at round-off of its row's diagonal or of the largest one. The
  // check is for solves; locating a critical point factorizes next to a singular K on purpose.
  bool Factorize(const SparseMatrix& K, bool check_pivots = true);
  const std::string& message() const { return message_; }
  Eigen::VectorXd Solve(const Eigen::VectorXd& b) const;
  // The number of negative pivots of LDL^T: by Sylvester's law of inertia, the number of
  // negative eigenvalues of K (0: a stable equilibrium). -1 for an unsymmetric K.
  int NegativePivots() const;

 private:
  // A pivot at round-off marks a singular tangent. Measured: an exact mechanism leaves
  // pivots of 1e-21..5e-18 of the largest diagonal entry (or ~eps of its own); the
  // smallest legitimate ones, at EA L^2/EI = 1e9 or 10 000 elements, are 4e-14.
  static constexpr double kOwnPivotRatio = 1e-14;
  static constexpr double kGlobalPivotRatio = 1e-15;
  // The coordinate with a pivot at round-off, or -1.
  int WorstPivot(const SparseMatrix& K) const;

  const Model& model_;
  const bool symmetric_;
  SparseLDLT ldlt_;
  Eigen::SparseLU<SparseMatrix, Eigen::COLAMDOrdering<int>> lu_;
  bool analyzed_ = false;
  std::string message_;
};

}  // namespace ancf
