#include "solvers/tangent_factorization.h"

#include <algorithm>
#include <cmath>

namespace ancf {

bool TangentFactorization::Factorize(const SparseMatrix& K, bool check_pivots) {
  message_.clear();
  if (!analyzed_) {
    if (symmetric_) {
      ldlt_.Analyze(K);
    } else {
      lu_.analyzePattern(K);
    }
    analyzed_ = true;
  }
  if (!symmetric_) {
    lu_.factorize(K);
    if (lu_.info() == Eigen::Success) return true;
    message_ =
        "the tangent is singular (" + lu_.lastErrorMessage() + "): the structure is a mechanism or lacks supports";
    return false;
  }
  const bool factorized = ldlt_.Factorize(K);
  const int worst = factorized && check_pivots ? WorstPivot(K) : -1;
  if (factorized && worst < 0) return true;
  std::string where;
  if (worst >= 0) where = " at " + model_.DescribeRaw(model_.DofRaw(worst));
  message_ = "the tangent is singular" + where + ": the structure is a mechanism or lacks supports";
  return false;
}

int TangentFactorization::WorstPivot(const SparseMatrix& K) const {
  const Eigen::VectorXd D = ldlt_.D();
  const Eigen::VectorXd diagonal = K.diagonal().cwiseAbs();
  const double largest = diagonal.maxCoeff();
  double worst_ratio = 1;
  int worst = -1;
  for (int i = 0; i < D.size(); ++i) {
    const int dof = ldlt_.RowOfPivot(i);
    const double own = std::abs(D(i)) / std::max(diagonal(dof), 1e-300);
    const double global = std::abs(D(i)) / largest;
    if ((own < kOwnPivotRatio || global < kGlobalPivotRatio) && own < worst_ratio) {
      worst_ratio = own;
      worst = dof;
    }
  }
  return worst;
}

Eigen::VectorXd TangentFactorization::Solve(const Eigen::VectorXd& b) const {
  return symmetric_ ? ldlt_.Solve(b) : Eigen::VectorXd(lu_.solve(b));
}

int TangentFactorization::NegativePivots() const {
  return symmetric_ ? ldlt_.NegativePivots() : -1;
}

}  // namespace ancf
