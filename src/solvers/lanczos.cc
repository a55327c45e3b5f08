#include "solvers/lanczos.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>

namespace ancf {

ShiftedFactor::ShiftedFactor(const SparseMatrix& A, const SparseMatrix& B, EigenProgress* progress,
                             const EigenObserver& observer)
    : A_(A), B_(B), progress_(progress), observer_(observer) {}

bool ShiftedFactor::Factorize(double s) {
  const SparseMatrix shifted = A_ - s * B_;
  // A fresh analysis per shift: the union pattern is the same, and the analysis is cheap
  // next to the factorization.
  ldlt_ = std::make_unique<SparseLDLT>();
  ldlt_->Analyze(shifted);
  shift_ = s;
  ++progress_->factorizations;
  progress_->shift = s;
  Report("factorization");
  factorized_ = ldlt_->Factorize(shifted);
  return factorized_;
}

int ShiftedFactor::Negative() const {
  return ldlt_->NegativePivots();
}

void ShiftedFactor::Solve(const double* x, double* y) const {
  Eigen::Map<Eigen::VectorXd>(y, size()) = ldlt_->Solve(Eigen::Map<const Eigen::VectorXd>(x, size()));
  ++progress_->operations;
  Report("lanczos");
}

void ShiftedFactor::Report(const char* phase) const {
  progress_->phase = phase;
  if (observer_) observer_(*progress_);
}

int CountBelow(ShiftedFactor* factor, double s) {
  // An eigenvalue exactly at s gives a zero pivot: one a relative 1e-12 away does not.
  for (const double t : {s, s + 1e-12 * std::abs(s), s - 1e-12 * std::abs(s)}) {
    if (factor->Factorize(t)) return factor->Negative();
  }
  throw std::runtime_error("eigen-solve: A - s B is singular at s = " + std::to_string(s));
}

namespace {

// Spectra's operator (A - s B)^-1 x on the shared factorization.
class ShiftSolve {
 public:
  using Scalar = double;
  explicit ShiftSolve(ShiftedFactor* factor) : factor_(factor) {}
  Eigen::Index rows() const { return factor_->size(); }
  Eigen::Index cols() const { return factor_->size(); }
  void set_shift(double s) {
    if (factor_->FactorizedAt(s)) return;
    if (!factor_->Factorize(s)) throw std::runtime_error("eigen-solve: the shifted operator is singular");
  }
  void perform_op(const double* x, double* y) const { factor_->Solve(x, y); }

 private:
  ShiftedFactor* factor_;
};

using MatProd = Spectra::SparseSymMatProd<double>;

template <Spectra::GEigsMode Mode>
Eigenpairs Lanczos(ShiftedFactor* factor, const SparseMatrix& Bop_matrix, int nev, int ncv, double sigma) {
  ShiftSolve op(factor);
  MatProd Bop(Bop_matrix);
  Spectra::SymGEigsShiftSolver<ShiftSolve, MatProd, Mode> solver(op, Bop, nev, ncv, sigma);
  solver.init();
  // Shift-invert: the largest 1 / (theta - sigma); buckling: the largest theta / (theta -
  // sigma), theta > sigma > 0. Either way the eigenvalues just above sigma.
  constexpr Spectra::SortRule rule =
      Mode == Spectra::GEigsMode::Buckling ? Spectra::SortRule::LargestAlge : Spectra::SortRule::LargestMagn;
  solver.compute(rule, 1000, 1e-12);
  Eigenpairs pairs;
  if (solver.info() != Spectra::CompInfo::Successful) return pairs;
  const Eigen::VectorXd values = solver.eigenvalues();
  const Eigen::MatrixXd vectors = solver.eigenvectors();
  std::vector<int> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return values(a) < values(b); });
  pairs.values.resize(values.size());
  pairs.vectors.resize(vectors.rows(), vectors.cols());
  for (size_t k = 0; k < order.size(); ++k) {
    pairs.values(k) = values(order[k]);
    const Eigen::VectorXd v = vectors.col(order[k]);
    pairs.vectors.col(k) = v / std::sqrt(v.dot(Bop_matrix * v));
  }
  return pairs;
}

}  // namespace

Eigenpairs LowestAbove(ShiftedFactor* factor, const SparseMatrix& A, const SparseMatrix& B, int count, double sigma,
                       bool buckling) {
  const int n = static_cast<int>(factor->size());
  int nev = count;
  for (int attempt = 0; attempt < 4; ++attempt) {
    // Spectra's advice, ncv >= 2 nev, with room for Lanczos to separate close values.
    const int ncv = std::min(n, std::max(2 * nev + 1, nev + 20));
    if (!factor->Factorize(sigma)) throw std::runtime_error("eigen-solve: the shifted operator is singular");
    Eigenpairs pairs = buckling ? Lanczos<Spectra::GEigsMode::Buckling>(factor, A, nev, ncv, sigma)
                                : Lanczos<Spectra::GEigsMode::ShiftInvert>(factor, B, nev, ncv, sigma);
    if (pairs.values.size() < count) {
      nev = std::min(n / 2, nev + count);  // not converged: more vectors
      continue;
    }
    // Every eigenvalue below c must be among those found: the inertia counts them.
    const double top = pairs.values(count - 1);
    const double c = top + 1e-6 * (top - sigma);
    factor->Report("inertia check");
    const int below = CountBelow(factor, c);
    const int found = static_cast<int>((pairs.values.array() < c).count());
    if (below == found) {
      pairs.values.conservativeResize(count);
      pairs.vectors.conservativeResize(Eigen::NoChange, count);
      return pairs;
    }
    if (below < found || below >= n / 2) break;
    nev = below + 1;  // Lanczos skipped some: ask for all the inertia counts
  }
  throw std::runtime_error("eigen-solve: Lanczos did not find every eigenvalue below the highest asked for");
}

}  // namespace ancf
