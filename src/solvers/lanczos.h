#pragma once

// The sparse eigen-solves of modes and buckling: A x = theta B x by Spectra's Lanczos on a
// shifted, factorized operator, the lowest eigenvalues above a shift sigma that lies below
// all of them, checked by the Sylvester inertia. LDL^T(A - s B) = L D L^T has as many negative
// pivots as A - s B has negative eigenvalues; when B (modes: M) or A (buckling: K_A) is
// positive definite that is the number of eigenvalues theta below s (buckling: in (0, s)).

#include <memory>

#include <Eigen/Core>

#include <ancf/solvers/modes.h>

#include "linalg/sparse_ldlt.h"

namespace ancf {

// Dense for small models and for requests Lanczos cannot meet: all modes (count 0) or more than
// half of them.
inline bool DenseEigenSolve(EigenMethod method, int count, int dofs) {
  return method == EigenMethod::kDense || count == 0 || 2 * count > dofs ||
         (method == EigenMethod::kAuto && dofs <= kDenseEigenDofs);
}

// LDL^T of A - s B, for one s at a time, reporting each factorization.
class ShiftedFactor {
 public:
  ShiftedFactor(const SparseMatrix& A, const SparseMatrix& B, EigenProgress* progress, const EigenObserver& observer);
  // False on a zero pivot.
  bool Factorize(double s);
  bool FactorizedAt(double s) const { return factorized_ && shift_ == s; }
  // Negative pivots of the latest factorization: eigenvalues below its shift.
  int Negative() const;
  void Solve(const double* x, double* y) const;
  Eigen::Index size() const { return A_.rows(); }
  void Report(const char* phase) const;
  EigenProgress* progress() const { return progress_; }

 private:
  const SparseMatrix& A_;
  const SparseMatrix& B_;
  std::unique_ptr<SparseLDLT> ldlt_;
  double shift_ = 0;
  bool factorized_ = false;
  EigenProgress* progress_;
  const EigenObserver& observer_;
};

// The number of eigenvalues below s (buckling: in (0, s)). @throws std::runtime_error when
// A - s B and its two perturbed neighbours all have a zero pivot.
int CountBelow(ShiftedFactor* factor, double s);

struct Eigenpairs {
  Eigen::VectorXd values;   // ascending
  Eigen::MatrixXd vectors;  // B-normalized (modes) or A-normalized (buckling)
};

// The `count` lowest eigenvalues above `sigma` (which must have none below it: CountBelow
// == 0). `buckling` selects Spectra's buckling mode, (A - sigma B)^-1 A with A positive
// definite, instead of shift-invert, (A - sigma B)^-1 B with B positive definite. Lanczos is
// repeated with more vectors until the inertia just above the highest value found agrees
// with the number found. @pre 1 <= count <= size / 2. @throws std::runtime_error when it
// does not converge.
Eigenpairs LowestAbove(ShiftedFactor* factor, const SparseMatrix& A, const SparseMatrix& B, int count, double sigma,
                       bool buckling);

}  // namespace ancf
