#pragma once

// Sparse LDL^T of a symmetric matrix stored in full (both triangles), with the fill-reducing
// ordering chosen once from the pattern: a scene of beams numbered along their length is
// banded, and then the natural order fills no more than AMD would while saving the two
// permutations of every factorization and solve (measured: ~9 % of a dynamic run's time
// went to Eigen permuting the matrix).

#include <Eigen/SparseCholesky>

#include "assembly/static_system.h"

namespace ancf {

class SparseLDLT {
 public:
  // Symbolic analysis; the pattern must stay the same for every later Factorize.
  void Analyze(const SparseMatrix& A);
  bool analyzed() const { return analyzed_; }
  // False when Eigen reports a zero pivot.
  bool Factorize(const SparseMatrix& A);
  Eigen::VectorXd Solve(const Eigen::VectorXd& b) const;
  // D of L D L^T, in factorization order, and the row of A each entry belongs to.
  Eigen::VectorXd D() const;
  int RowOfPivot(int i) const;
  bool natural_order() const { return natural_; }

  // True when the natural order's envelope (the most L can fill) holds at most twice the
  // entries of A's lower triangle: then AMD has little to gain.
  static bool NaturalOrderIsBanded(const SparseMatrix& A);

 private:
  // Upper for the natural order: Eigen then reads A's upper triangle in place (no copy).
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Upper, Eigen::NaturalOrdering<int>> natural_ldlt_;
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> amd_ldlt_;
  bool natural_ = false, analyzed_ = false;
};

}  // namespace ancf
