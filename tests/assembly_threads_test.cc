// Threaded element assembly (ForceAssembler::Evaluate with OpenMP, opt-in with OMP_NUM_THREADS):
// R and K are bit-identical on 1 and 2 threads, since the kernels run in parallel but every
// entry is summed in element order on one thread.

#include <cstdlib>
#include <cstring>
#include <random>

#include <gtest/gtest.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include <ancf/model/model.h>

#include "assembly/force_assembler.h"
#include "static_test_scenes.h"

namespace ancf {

using testing::BuildModel;
using testing::TestScene;
namespace {

#ifdef _OPENMP
bool BitIdentical(const double* a, const double* b, long n) {
  return std::memcmp(a, b, sizeof(double) * static_cast<size_t>(n)) == 0;
}

// A cantilever of 3000 elements (several threaded blocks) along (0.6, 0.8), so its clamp
// writes the first slope as a combination of dofs (the scatter's general path), every dof
// moved off the reference by a random amount, for every formulation and rule.
TEST(AssemblyThreads, ResidualAndTangentBitIdenticalOnOneAndTwoThreads) {
  setenv("OMP_NUM_THREADS", "2", 1);  // threaded assembly is opt-in
  const int default_threads = omp_get_max_threads();
  for (const auto& [formulation, rule] : AvailableFormulations()) {
    TestScene scene = testing::S1(formulation, 3000, 3.0, 1);
    scene.beams[0].direction = Eigen::Vector2d(0.6, 0.8);
    scene.beams[0].section.quadrature = rule;
    const Model model = BuildModel(scene);
    const ForceAssembler system(model);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    Eigen::VectorXd q = model.ReferenceDofs();
    for (int d = 0; d < q.size(); ++d) q(d) += 0.05 * unit(rng);

    Eigen::VectorXd R[2], R_only[2];
    SparseMatrix K[2];
    double scale[2];
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      scale[threads - 1] = system.Evaluate(q, 0.7, &R[threads - 1], &K[threads - 1]);
      system.Evaluate(q, 0.7, &R_only[threads - 1], nullptr);
    }
    omp_set_num_threads(default_threads);
    ASSERT_EQ(K[0].nonZeros(), K[1].nonZeros());
    EXPECT_TRUE(BitIdentical(R[0].data(), R[1].data(), R[0].size())) << formulation << " " << rule;
    EXPECT_TRUE(BitIdentical(R_only[0].data(), R_only[1].data(), R_only[0].size())) << formulation << " " << rule;
    EXPECT_TRUE(BitIdentical(K[0].valuePtr(), K[1].valuePtr(), K[0].nonZeros())) << formulation << " " << rule;
    EXPECT_EQ(scale[0], scale[1]);
    EXPECT_GT(R[0].cwiseAbs().maxCoeff(), 0.0);  // a loaded, deformed state: not trivially equal
  }
}
#else
TEST(AssemblyThreads, ResidualAndTangentBitIdenticalOnOneAndTwoThreads) {
  GTEST_SKIP() << "built without OpenMP: assembly runs on one thread";
}
#endif

}  // namespace
}  // namespace ancf
