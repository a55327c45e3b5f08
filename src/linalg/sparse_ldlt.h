#pragma once

// Sparse LDL^T of a symmetric matrix stored in full (both triangles), with the storage chosen
// once from the pattern. A scene of beams numbered along their length is banded: then the
// factor is kept in the matrix's envelope (each row of L from its first nonzero on, the most
// it can fill) and factorized and solved by plain loops over contiguous rows, with no ordering
// to compute or apply (measured: Eigen's AMD-ordered LDL^T spent ~9 % of a dynamic run
// permuting, and its simplicial factorization ~100 instructions per entry of L). Otherwise
// Eigen's simplicial LDL^T with AMD ordering.

#include <vector>

#include <Eigen/SparseCholesky>

#include "linalg/sparse_matrix.h"

namespace ancf {

class SparseLDLT {
 public:
  // Symbolic analysis; the pattern must stay the same for every later Factorize.
  void Analyze(const SparseMatrix& A);
  bool analyzed() const { return analyzed_; }
  // False on a zero pivot.
  bool Factorize(const SparseMatrix& A);
  Eigen::VectorXd Solve(const Eigen::VectorXd& b) const;
  // D of L D L^T, in factorization order, and the row of A each entry belongs to.
  Eigen::VectorXd D() const;
  int RowOfPivot(int i) const;
  // The number of negative pivots: by Sylvester's law of inertia, of negative eigenvalues of A.
  int NegativePivots() const;
  bool natural_order() const { return natural_; }

  // True when the natural order's envelope holds at most twice the entries of A's lower
  // triangle: then a fill-reducing order has little to gain.
  static bool NaturalOrderIsBanded(const SparseMatrix& A);

 private:
  // Envelope storage: row i of L holds columns first_[i] .. i-1 at envelope_[begin_[i]...].
  std::vector<int> first_;
  std::vector<long> begin_;
  std::vector<double> envelope_;
  Eigen::VectorXd diagonal_;
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> amd_ldlt_;
  bool natural_ = false, analyzed_ = false;
};

}  // namespace ancf
