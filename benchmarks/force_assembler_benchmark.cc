// System level: residual and tangent assembly, and one whole Newton iteration (assembly +
// numeric factorization + solve, symbolic analysis done once outside the loop), for a
// clamped gerstmayr_irschik cantilever of N elements bent into a quarter circle, on 1 and 2
// threads (the second argument, set by omp_set_num_threads; run with OMP_NUM_THREADS=2, as
// threaded assembly is opt-in, and ForceAssembler assembles on one thread below 1000 elements
// whatever the setting). Counter "elements" is elements processed per second (1/x = time per
// element per call): constant in N means linear cost.

#include <cmath>
#include <cstdlib>
#include <string>

#include <benchmark/benchmark.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include <ancf/model/model.h>

#include "assembly/force_assembler.h"
#include "linalg/sparse_ldlt.h"
#include "static_test_scenes.h"

namespace ancf {

using testing::BuildModel;
using testing::TestScene;
namespace {

// The S1 cantilever (gerstmayr_irschik, EA L^2/EI = 1e7, tip load alpha = 3).
TestScene Cantilever(int elements) {
  return testing::S1("gerstmayr_irschik", elements, 3.0, 1);
}

// The dofs of the beam bent into a quarter circle (a strongly deformed state).
Eigen::VectorXd QuarterCircle(const Model& model) {
  Eigen::VectorXd x = model.reference();
  const int n = model.beams()[0].elements;
  const double radius = 2 / M_PI;
  for (int node = 0; node <= n; ++node) {
    const double phi = -M_PI / 2 * node / n;
    const int v = model.RawIndex(0, node, 0);
    x.segment<4>(v) << -radius * std::sin(phi), radius * (std::cos(phi) - 1), std::cos(phi), std::sin(phi);
  }
  Eigen::VectorXd q(model.num_dofs());
  for (int d = 0; d < model.num_dofs(); ++d) q(d) = x(model.DofRaw(d));
  return q;
}

void PerElement(benchmark::State& state, int elements) {
  state.counters["elements"] = benchmark::Counter(elements, benchmark::Counter::kIsIterationInvariantRate);
}

// Sets the assembly's thread count (range(1)) for one benchmark, and restores the default.
// Threaded assembly is opt-in (ForceAssembler): without OMP_NUM_THREADS the 2-thread runs skip.
class Threads {
 public:
  explicit Threads(benchmark::State& state) {
#ifdef _OPENMP
    if (state.range(1) > 1 && std::getenv("OMP_NUM_THREADS") == nullptr) {
      state.SkipWithError("set OMP_NUM_THREADS (threaded assembly is opt-in)");
    }
    omp_set_num_threads(static_cast<int>(state.range(1)));
#else
    (void)state;
#endif
  }
#ifdef _OPENMP
  ~Threads() {
    omp_set_num_threads(default_);
  }

 private:
  const int default_ = omp_get_max_threads();
#endif
};

// N = 10 ... 100 000 on one thread; from 1000 on, on two as well (with OpenMP).
void Sizes(benchmark::internal::Benchmark* b) {
  for (int n = 10; n <= 100000; n *= 10) {
    b->Args({n, 1});
#ifdef _OPENMP
    if (n >= 1000) b->Args({n, 2});
#endif
  }
  b->ArgNames({"N", "threads"})->Unit(benchmark::kMicrosecond)->UseRealTime();  // wall time: threads
}

void BM_AssembleResidual(benchmark::State& state) {
  const Threads threads(state);
  const int n = static_cast<int>(state.range(0));
  const Model model = BuildModel(Cantilever(n));
  const ForceAssembler system(model);
  const Eigen::VectorXd q = QuarterCircle(model);
  Eigen::VectorXd R;
  for (auto _ : state) {
    system.Evaluate(q, 1.0, &R, nullptr);
    benchmark::DoNotOptimize(R.data());
  }
  PerElement(state, n);
}

void BM_AssembleResidualTangent(benchmark::State& state) {
  const Threads threads(state);
  const int n = static_cast<int>(state.range(0));
  const Model model = BuildModel(Cantilever(n));
  const ForceAssembler system(model);
  const Eigen::VectorXd q = QuarterCircle(model);
  Eigen::VectorXd R;
  SparseMatrix K;
  for (auto _ : state) {
    system.Evaluate(q, 1.0, &R, &K);
    benchmark::DoNotOptimize(K.valuePtr());
  }
  PerElement(state, n);
}

void BM_NewtonIteration(benchmark::State& state) {
  const Threads threads(state);
  const int n = static_cast<int>(state.range(0));
  const Model model = BuildModel(Cantilever(n));
  const ForceAssembler system(model);
  const Eigen::VectorXd q = QuarterCircle(model);
  Eigen::VectorXd R, step;
  SparseMatrix K;
  system.Evaluate(q, 1.0, &R, &K);
  SparseLDLT ldlt;  // as the Newton solver: the natural order on this banded tangent
  ldlt.Analyze(K);
  for (auto _ : state) {
    system.Evaluate(q, 1.0, &R, &K);
    ldlt.Factorize(K);
    step = ldlt.Solve(-R);
    benchmark::DoNotOptimize(step.data());
  }
  PerElement(state, n);
}

BENCHMARK(BM_AssembleResidual)->Apply(Sizes);
BENCHMARK(BM_AssembleResidualTangent)->Apply(Sizes);
BENCHMARK(BM_NewtonIteration)->Apply(Sizes);

}  // namespace
}  // namespace ancf
