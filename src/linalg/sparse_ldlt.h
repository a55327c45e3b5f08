#pragma once

// Sparse LDL^T of a symmetric matrix stored in full (both triangles), with the storage chosen
// once from the pattern. A scene of beams numbered along their length is banded: then the
// factor is kept in the matrix's envelope (each row of L from its first nonzero on, the most
// it can fill), with no ordering to compute or apply (measured: Eigen's AMD-ordered LDL^T
// spent ~9 % of a dynamic run permuting, and its simplicial factorization ~100 instructions
// per entry of L). Otherwise Eigen's simplicial LDL^T with AMD ordering.
//
// The envelope is worked on in blocks of up to 4 consecutive rows that start in the same
// column (a beam node's 4 dofs): a block is a dense 4-row panel, column-major, so the updates
// of its rows run side by side on 4 lanes the compiler vectorizes, instead of one short
// dependent dot product per entry (measured: 155 ns per beam element for the row-by-row
// Crout loops, bound by their latency).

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
  // Block b holds rows start_[b] .. start_[b + 1] - 1, which all start in column first_[b]:
  // a panel of kLanes x (start_[b] + kLanes - first_[b]), column-major, at
  // panels_[offset_[b]]; column c for column first_[b] + c of L, lane r for row start_[b] + r.
  // Lanes past the block's rows are zero left of the block; within the block only the
  // entries below the diagonal are L's.
  static constexpr int kLanes = 4;
  // The rows' entries of A (lower triangle) into the panel, zeros elsewhere.
  void Load(const SparseMatrix& A, int block);
  // L and D of a block's rows, from the blocks above it; false on a zero pivot.
  bool FactorizeBlock(int block);
  void SolveLower(Eigen::VectorXd* x) const;
  void SolveUpper(Eigen::VectorXd* x) const;

  std::vector<int> start_, first_, block_of_row_;
  std::vector<int> lower_end_;  // per row i: the end of column i's entries up to the diagonal in A
  std::vector<long> offset_;
  std::vector<double> panels_;
  Eigen::VectorXd diagonal_;
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> amd_ldlt_;
  bool natural_ = false, analyzed_ = false;
};

}  // namespace ancf
