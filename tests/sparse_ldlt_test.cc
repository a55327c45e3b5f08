// The LDL^T wrapper's ordering choice and its solutions against a dense factorization.

#include "linalg/sparse_ldlt.h"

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
