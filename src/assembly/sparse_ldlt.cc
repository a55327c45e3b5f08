#include "assembly/sparse_ldlt.h"

#include <algorithm>

namespace ancf {

bool SparseLDLT::NaturalOrderIsBanded(const SparseMatrix& A) {
  // By symmetry the first entry of row i is the first (smallest) row index of column i.
  long envelope = 0, lower = 0;
  for (int j = 0; j < A.outerSize(); ++j) {
    int first = j;
    for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
      first = std::min(first, static_cast<int>(it.row()));
      if (it.row() > j) ++lower;
    }
    envelope += j - first;
  }
  return envelope <= 2 * std::max(lower, 1L);
}

void SparseLDLT::Analyze(const SparseMatrix& A) {
  natural_ = NaturalOrderIsBanded(A);
  if (natural_) {
    natural_ldlt_.analyzePattern(A);
  } else {
    amd_ldlt_.analyzePattern(A);
  }
  analyzed_ = true;
}

bool SparseLDLT::Factorize(const SparseMatrix& A) {
  if (natural_) {
    natural_ldlt_.factorize(A);
    return natural_ldlt_.info() == Eigen::Success;
  }
  amd_ldlt_.factorize(A);
  return amd_ldlt_.info() == Eigen::Success;
}

Eigen::VectorXd SparseLDLT::Solve(const Eigen::VectorXd& b) const {
  return natural_ ? Eigen::VectorXd(natural_ldlt_.solve(b)) : Eigen::VectorXd(amd_ldlt_.solve(b));
}

Eigen::VectorXd SparseLDLT::D() const { return natural_ ? natural_ldlt_.vectorD() : amd_ldlt_.vectorD(); }

int SparseLDLT::RowOfPivot(int i) const { return natural_ ? i : amd_ldlt_.permutationPinv().indices()(i); }

}  // namespace ancf
