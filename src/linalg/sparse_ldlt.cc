#include "linalg/sparse_ldlt.h"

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
  analyzed_ = true;
  if (!natural_) {
    amd_ldlt_.analyzePattern(A);
    return;
  }
  const int n = static_cast<int>(A.cols());
  first_.assign(n, 0);
  begin_.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) {
    first_[i] = i;
    for (SparseMatrix::InnerIterator it(A, i); it; ++it) first_[i] = std::min(first_[i], static_cast<int>(it.row()));
    begin_[i + 1] = begin_[i] + (i - first_[i]);
  }
  envelope_.resize(begin_[n]);
  diagonal_.resize(n);
}

bool SparseLDLT::Factorize(const SparseMatrix& A) {
  if (!natural_) {
    amd_ldlt_.factorize(A);
    return amd_ldlt_.info() == Eigen::Success;
  }
  const int n = static_cast<int>(A.cols());
  std::fill(envelope_.begin(), envelope_.end(), 0.0);
  diagonal_.setZero();
  // Row i of A's lower triangle is column i above the diagonal (A is stored in full).
  for (int i = 0; i < n; ++i) {
    for (SparseMatrix::InnerIterator it(A, i); it; ++it) {
      const int j = static_cast<int>(it.row());
      if (j < i) envelope_[begin_[i] + (j - first_[i])] = it.value();
      if (j == i) diagonal_(i) = it.value();
    }
  }
  // Row by row (Crout): first u_ij = a_ij - sum_k u_ik l_jk = l_ij d_j over the rows' common
  // span, then l_ij = u_ij / d_j and d_i = a_ii - sum_j u_ij l_ij.
  for (int i = 0; i < n; ++i) {
    double* row = envelope_.data() + begin_[i];
    const int fi = first_[i];
    for (int j = fi; j < i; ++j) {
      const double* other = envelope_.data() + begin_[j];
      const int start = std::max(fi, first_[j]);
      double u = row[j - fi];
      for (int k = start; k < j; ++k) u -= row[k - fi] * other[k - first_[j]];
      row[j - fi] = u;
    }
    double d = diagonal_(i);
    for (int j = fi; j < i; ++j) {
      const double u = row[j - fi];
      row[j - fi] = u / diagonal_(j);
      d -= u * row[j - fi];
    }
    if (d == 0) return false;
    diagonal_(i) = d;
  }
  return true;
}

Eigen::VectorXd SparseLDLT::Solve(const Eigen::VectorXd& b) const {
  if (!natural_) return amd_ldlt_.solve(b);
  const int n = static_cast<int>(b.size());
  Eigen::VectorXd x = b;
  for (int i = 0; i < n; ++i) {
    const double* row = envelope_.data() + begin_[i];
    double sum = x(i);
    for (int k = first_[i]; k < i; ++k) sum -= row[k - first_[i]] * x(k);
    x(i) = sum;
  }
  x.array() /= diagonal_.array();
  for (int i = n - 1; i >= 0; --i) {
    const double* row = envelope_.data() + begin_[i];
    const double xi = x(i);
    for (int k = first_[i]; k < i; ++k) x(k) -= row[k - first_[i]] * xi;
  }
  return x;
}

Eigen::VectorXd SparseLDLT::D() const {
  return natural_ ? diagonal_ : amd_ldlt_.vectorD();
}

int SparseLDLT::NegativePivots() const {
  return static_cast<int>((D().array() < 0).count());
}

int SparseLDLT::RowOfPivot(int i) const {
  return natural_ ? i : amd_ldlt_.permutationPinv().indices()(i);
}

}  // namespace ancf
