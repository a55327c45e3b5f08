#include "linalg/sparse_ldlt.h"

#include <algorithm>

namespace ancf {

namespace {

using Lanes = Eigen::Array<double, 4, 1>;

// The first (smallest) row index of column j, at most j (Eigen keeps each column's row indices
// ascending, which Analyze relies on); by symmetry the first entry of row j.
int FirstRow(const SparseMatrix& A, int j) {
  SparseMatrix::InnerIterator it(A, j);
  return it ? std::min(j, static_cast<int>(it.row())) : j;
}

}  // namespace

bool SparseLDLT::NaturalOrderIsBanded(const SparseMatrix& A) {
  long envelope = 0, lower = 0;
  for (int j = 0; j < A.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(A, j); it; ++it) lower += it.row() > j;
    envelope += j - FirstRow(A, j);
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
  start_.clear();
  first_.clear();
  offset_.assign(1, 0);
  block_of_row_.resize(n);
  lower_end_.resize(n);
  for (int i = 0; i < n; ++i) {
    const int end = A.isCompressed() ? A.outerIndexPtr()[i + 1] : A.outerIndexPtr()[i] + A.innerNonZeroPtr()[i];
    lower_end_[i] = A.outerIndexPtr()[i];
    while (lower_end_[i] < end && A.innerIndexPtr()[lower_end_[i]] <= i) ++lower_end_[i];
  }
  for (int i = 0; i < n;) {
    const int first = FirstRow(A, i);
    start_.push_back(i);
    first_.push_back(first);
    for (const int r0 = i; i < n && i - r0 < kLanes && (i == r0 || FirstRow(A, i) == first); ++i) {
      block_of_row_[i] = static_cast<int>(start_.size()) - 1;
    }
    offset_.push_back(offset_.back() + kLanes * (start_.back() + kLanes - first));
  }
  start_.push_back(n);
  panels_.resize(offset_.back());
  diagonal_.resize(n);
}

bool SparseLDLT::Factorize(const SparseMatrix& A) {
  if (!natural_) {
    amd_ldlt_.factorize(A);
    return amd_ldlt_.info() == Eigen::Success;
  }
  // Block by block, each loaded just before it is factorized (while in cache).
  for (int b = 0; b + 1 < static_cast<int>(start_.size()); ++b) {
    Load(A, b);
    if (!FactorizeBlock(b)) return false;
  }
  return true;
}

void SparseLDLT::Load(const SparseMatrix& A, int block) {
  double* panel = panels_.data() + offset_[block];
  std::fill(panel, panels_.data() + offset_[block + 1], 0.0);
  const int first = first_[block], start = start_[block], rows = start_[block + 1] - start;
  // Row i of A's lower triangle is column i up to the diagonal (A is stored in full).
  const int* index = A.innerIndexPtr();
  const double* value = A.valuePtr();
  for (int r = 0; r < rows; ++r) {
    const int i = start + r;
    for (int p = A.outerIndexPtr()[i]; p < lower_end_[i]; ++p) panel[kLanes * (index[p] - first) + r] = value[p];
  }
  // Lanes past the rows get pivot 1 and no coupling: the block's 4 x 4 part is then always
  // factorized whole, with loops of fixed length.
  for (int r = rows; r < kLanes; ++r) panel[kLanes * (start - first + r) + r] = 1;
}

bool SparseLDLT::FactorizeBlock(int block) {
  double* panel = panels_.data() + offset_[block];
  const int first = first_[block], start = start_[block], rows = start_[block + 1] - start;
  const int outer = start - first;  // columns of L left of the block
  const auto column = [panel](int c) { return Eigen::Map<Lanes>(panel + kLanes * c); };
  // Left of the block, for all its rows at once (Crout): u_ij = a_ij - sum_k u_ik l_jk, over
  // the span row j shares with them, and l_ij = u_ij / d_j.
  for (int c = 0; c < outer; ++c) {
    const int j = first + c, bj = block_of_row_[j];
    const double* row_j = panels_.data() + offset_[bj] + (j - start_[bj]);
    for (int k = std::max(first, first_[bj]); k < j; ++k) {
      column(c) -= column(k - first) * row_j[kLanes * (k - first_[bj])];
    }
  }
  // Within the block: a_ij - sum_k u_ik l_jk over the columns left of it, for all pairs ...
  Eigen::Map<Eigen::Matrix4d> inner(panel + kLanes * outer);
  Eigen::Matrix4d reduced = inner;
  for (int c = 0; c < outer; ++c) {
    const Lanes u = column(c);
    column(c) /= diagonal_(first + c);
    reduced.noalias() -= u.matrix() * column(c).matrix().transpose();
  }
  // ... then the rest of Crout on the block's 4 x 4 lower triangle.
  Lanes d;
  for (int i = 0; i < kLanes; ++i) {
    for (int m = 0; m < i; ++m) {
      for (int k = 0; k < m; ++k) reduced(i, m) -= reduced(i, k) * reduced(m, k);
    }
    d(i) = reduced(i, i);
    for (int m = 0; m < i; ++m) {
      const double u = reduced(i, m);
      reduced(i, m) = u / d(m);
      d(i) -= u * reduced(i, m);
    }
  }
  inner = reduced;
  if ((d.head(rows) == 0).any()) return false;
  diagonal_.segment(start, rows) = d.head(rows);
  return true;
}

void SparseLDLT::SolveLower(Eigen::VectorXd* x) const {
  for (int b = 0; b + 1 < static_cast<int>(start_.size()); ++b) {
    const double* panel = panels_.data() + offset_[b];
    const int first = first_[b], start = start_[b], rows = start_[b + 1] - start, outer = start - first;
    Eigen::Vector4d y = Eigen::Vector4d::Zero();
    for (int r = 0; r < rows; ++r) y(r) = (*x)(start + r);
    for (int c = 0; c < outer; ++c) y -= Eigen::Map<const Eigen::Vector4d>(panel + kLanes * c) * (*x)(first + c);
    const double* inner = panel + kLanes * outer;
    for (int i = 1; i < kLanes; ++i) {
      for (int m = 0; m < i; ++m) y(i) -= inner[kLanes * m + i] * y(m);
    }
    for (int r = 0; r < rows; ++r) (*x)(start + r) = y(r);
  }
}

void SparseLDLT::SolveUpper(Eigen::VectorXd* x) const {
  for (int b = static_cast<int>(start_.size()) - 2; b >= 0; --b) {
    const double* panel = panels_.data() + offset_[b];
    const int first = first_[b], start = start_[b], rows = start_[b + 1] - start, outer = start - first;
    Eigen::Vector4d y = Eigen::Vector4d::Zero();
    for (int r = 0; r < rows; ++r) y(r) = (*x)(start + r);
    const double* inner = panel + kLanes * outer;
    for (int i = kLanes - 1; i > 0; --i) {
      for (int m = 0; m < i; ++m) y(m) -= inner[kLanes * m + i] * y(i);
    }
    for (int r = 0; r < rows; ++r) (*x)(start + r) = y(r);
    for (int c = 0; c < outer; ++c) (*x)(first + c) -= Eigen::Map<const Eigen::Vector4d>(panel + kLanes * c).dot(y);
  }
}
Eigen::VectorXd SparseLDLT::Solve(const Eigen::VectorXd& b) const {
  if (!natural_) return amd_ldlt_.solve(b);
  Eigen::VectorXd x = b;
  SolveLower(&x);
  x.array() /= diagonal_.array();
  SolveUpper(&x);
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
