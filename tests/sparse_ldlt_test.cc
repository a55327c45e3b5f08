// The LDL^T wrapper's ordering choice, its solutions against a dense factorization, and its
// pivots against a textbook unpivoted LDL^T.

#include "linalg/sparse_ldlt.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <ancf/model/model.h>

#include "assembly/force_assembler.h"
#include "static_test_scenes.h"

namespace ancf {

using testing::BuildModel;
using testing::TestScene;
namespace {

// Solves A x = b with the wrapper and checks x against a dense LDL^T to round-off.
void ExpectSolvesLikeDense(const SparseMatrix& A, bool natural) {
  SparseLDLT ldlt;
  ldlt.Analyze(A);
  EXPECT_EQ(ldlt.natural_order(), natural);
  ASSERT_TRUE(ldlt.Factorize(A));
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(A.rows(), -1, 2);
  const Eigen::MatrixXd dense(A);
  const Eigen::VectorXd expected = dense.ldlt().solve(b);
  // Both solve a well-conditioned SPD system: agreement to ~cond * eps.
  EXPECT_LT((ldlt.Solve(b) - expected).norm(), 1e-10 * expected.norm());
  // D's pivots, mapped back to rows, are positive for an SPD matrix.
  for (int i = 0; i < A.rows(); ++i) {
    EXPECT_GT(ldlt.D()(i), 0);
    EXPECT_GE(ldlt.RowOfPivot(i), 0);
    EXPECT_LT(ldlt.RowOfPivot(i), A.rows());
  }
}

// D of A = L D L^T without pivoting, by the textbook recurrence on the dense matrix.
Eigen::VectorXd TextbookPivots(const SparseMatrix& A) {
  Eigen::MatrixXd L = Eigen::MatrixXd::Identity(A.rows(), A.cols());
  const Eigen::MatrixXd a(A);
  Eigen::VectorXd d(A.rows());
  for (int i = 0; i < A.rows(); ++i) {
    for (int j = 0; j < i; ++j) {
      L(i, j) =
          (a(i, j) - (L.row(i).head(j).array() * L.row(j).head(j).array() * d.head(j).transpose().array()).sum()) /
          d(j);
    }
    d(i) = a(i, i) - (L.row(i).head(i).array().square() * d.head(i).transpose().array()).sum();
  }
  return d;
}

// The natural order's pivots equal the textbook ones to round-off of the largest.
void ExpectTextbookPivots(const SparseMatrix& A) {
  SparseLDLT ldlt;
  ldlt.Analyze(A);
  ASSERT_TRUE(ldlt.natural_order());
  ASSERT_TRUE(ldlt.Factorize(A));
  const Eigen::VectorXd expected = TextbookPivots(A);
  EXPECT_LT((ldlt.D() - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff());
}

// A symmetric banded matrix whose rows start in irregular columns, as couplings at joints
// make them: mostly groups of 4 rows starting in the same column (nodes), some rows starting
// elsewhere (splitting their group), and zeros inside the envelope. Diagonal `shift` moves
// the spectrum (indefinite for large shifts).
SparseMatrix IrregularBand(int n, double shift) {
  std::vector<Eigen::Triplet<double>> entries;
  for (int i = 0; i < n; ++i) {
    const int group_first = 4 * (i / 4) - 3 - (i / 4) % 3;
    const int first = std::clamp(i % 5 == 2 ? i - 1 : group_first, 0, i);
    for (int j = first; j < i; ++j) {
      if ((i + 2 * j) % 5 == 0 && j > first) continue;  // a hole, not at the envelope's start
      const double v = std::sin(1.0 + i + 0.5 * j);
      entries.emplace_back(i, j, v);
      entries.emplace_back(j, i, v);
    }
    entries.emplace_back(i, i, 6.0 + shift * std::cos(3.0 * i));
  }
  SparseMatrix A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  return A;
}

// A cantilever's tangent is banded when its nodes are numbered along the beam: the natural
// order is kept.
TEST(SparseLDLT, BeamTangentKeepsTheNaturalOrder) {
  const TestScene scene = testing::S1("gerstmayr_irschik", 16, 0.0, 1);
  const Model model = BuildModel(scene);
  const ForceAssembler system(model);
  Eigen::VectorXd R;
  SparseMatrix K;
  system.Evaluate(model.ReferenceDofs(), 0.0, &R, &K);
  ExpectSolvesLikeDense(K, true);
  ExpectTextbookPivots(K);
}

TEST(SparseLDLT, IrregularBandSolvesAndPivotsLikeDense) {
  for (int n : {1, 3, 4, 5, 30, 41}) {
    const SparseMatrix A = IrregularBand(n, 0.0);
    ExpectSolvesLikeDense(A, true);
    ExpectTextbookPivots(A);
  }
}

// An indefinite band: the negative pivots count A's negative eigenvalues (Sylvester), and the
// solve still matches a dense one.
TEST(SparseLDLT, IndefiniteBandHasItsInertia) {
  const SparseMatrix A = IrregularBand(37, 9.0);
  const Eigen::VectorXd eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(A)).eigenvalues();
  ASSERT_GT(eigenvalues.cwiseAbs().minCoeff(), 1e-3);  // nonsingular, or the count is ill-posed
  SparseLDLT ldlt;
  ldlt.Analyze(A);
  ASSERT_TRUE(ldlt.Factorize(A));
  const int negative = static_cast<int>((eigenvalues.array() < 0).count());
  EXPECT_GT(negative, 0);
  EXPECT_EQ(ldlt.NegativePivots(), negative);
  ExpectTextbookPivots(A);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(A.rows(), -1, 2);
  const Eigen::VectorXd expected = Eigen::MatrixXd(A).lu().solve(b);
  EXPECT_LT((ldlt.Solve(b) - expected).norm(), 1e-10 * expected.norm());
}

// A pivot that cancels exactly: [1 1; 1 1] in the middle of a band.
TEST(SparseLDLT, ZeroPivotIsReported) {
  std::vector<Eigen::Triplet<double>> entries;
  for (int i = 0; i < 7; ++i) entries.emplace_back(i, i, i == 3 || i == 4 ? 1.0 : 2.0);
  entries.emplace_back(3, 4, 1.0);
  entries.emplace_back(4, 3, 1.0);
  SparseMatrix A(7, 7);
  A.setFromTriplets(entries.begin(), entries.end());
  SparseLDLT ldlt;
  ldlt.Analyze(A);
  ASSERT_TRUE(ldlt.natural_order());
  EXPECT_FALSE(ldlt.Factorize(A));
  A.coeffRef(4, 4) = 3.0;  // then d = 2
  EXPECT_TRUE(ldlt.Factorize(A));
  EXPECT_DOUBLE_EQ(ldlt.D()(4), 2.0);
}

// An "arrow" whose first row and column are full: in the natural order the first unknown
// couples to all, its envelope is n^2/2 and L would fill completely; AMD puts it last.
TEST(SparseLDLT, ArrowPatternGetsAFillReducingOrder) {
  const int n = 40;
  std::vector<Eigen::Triplet<double>> entries;
  for (int i = 0; i < n; ++i) {
    entries.emplace_back(i, i, 4.0 + n * (i == 0));
    if (i > 0) {
      entries.emplace_back(0, i, 1.0);
      entries.emplace_back(i, 0, 1.0);
    }
  }
  SparseMatrix A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  EXPECT_FALSE(SparseLDLT::NaturalOrderIsBanded(A));
  ExpectSolvesLikeDense(A, false);
}

}  // namespace
}  // namespace ancf
