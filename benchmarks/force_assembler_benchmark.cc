// System level: residual and tangent assembly, and one whole Newton iteration (assembly +
// numeric factorization + solve, symbolic analysis done once outside the loop), for a
// clamped gerstmayr_irschik cantilever of N elements bent into a quarter circle, on 1 and 2
// threads (the second argument, set by omp_set_num_threads; run with OMP_NUM_THREADS=2, as
// threaded assembly is opt-in, and ForceAssembler assembles on one thread below 1000 elements
// whatever the setting); and the parts of the iteration alone: the symbolic analysis, the
// numeric factorization and the solve. Counter "elements" is elements processed per second
// (1/x = time per element per call): constant in N means linear cost. The Newton iteration
// also reports the heap bytes per element (glibc's mallinfo2: bytes in use, measured around
// each construction) held by the model, the assembler, K and R, and the factor.

#include <cmath>
#include <cstdlib>
#include <malloc.h>
#include <memory>
#include <string>
#include <utility>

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

// N = 10 ... 1 000 000 on one thread; from 1000 on, on two as well (with OpenMP).
void Sizes(benchmark::internal::Benchmark* b) {
  for (int n = 10; n <= 1000000; n *= 10) {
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
  system.Evaluate(q, 1.0, &R, nullptr);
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
  system.Evaluate(q, 1.0, &R, &K);  // K's allocation and first touch, not timed (1 call at 10^6)
  for (auto _ : state) {
    system.Evaluate(q, 1.0, &R, &K);
    benchmark::DoNotOptimize(K.valuePtr());
  }
  PerElement(state, n);
}

// The heap bytes in use (all arenas).
double HeapBytes() {
  const struct mallinfo2 info = mallinfo2();
  return static_cast<double>(info.uordblks + info.hblkhd);
}

// What a Newton iteration holds, built in order with the heap bytes each part added.
struct NewtonState {
  explicit NewtonState(int elements) {
    double before = HeapBytes();
    const auto added = [&before]() {
      const double now = HeapBytes();
      return now - std::exchange(before, now);
    };
    model = std::make_unique<Model>(BuildModel(Cantilever(elements)));
    model_bytes = added();
    system = std::make_unique<ForceAssembler>(*model);
    assembler_bytes = added();
    q = QuarterCircle(*model);
    system->Evaluate(q, 1.0, &R, &K);
    tangent_bytes = added();
    ldlt.Analyze(K);  // as the Newton solver: the natural order on this banded tangent
    ldlt.Factorize(K);
    step = ldlt.Solve(-R);
    factor_bytes = added();
  }
  void Report(benchmark::State& state) const {
    const double n = static_cast<double>(model->elements().size());
    state.counters["model_B/el"] = model_bytes / n;
    state.counters["assembler_B/el"] = assembler_bytes / n;
    state.counters["K+R_B/el"] = tangent_bytes / n;
    state.counters["factor_B/el"] = factor_bytes / n;
    state.counters["newton_B/el"] = (assembler_bytes + tangent_bytes + factor_bytes) / n;
  }

  std::unique_ptr<Model> model;
  std::unique_ptr<ForceAssembler> system;
  Eigen::VectorXd q, R, step;
  SparseMatrix K;
  SparseLDLT ldlt;
  double model_bytes = 0, assembler_bytes = 0, tangent_bytes = 0, factor_bytes = 0;
};

void BM_NewtonIteration(benchmark::State& state) {
  const Threads threads(state);
  const int n = static_cast<int>(state.range(0));
  NewtonState s(n);
  for (auto _ : state) {
    s.system->Evaluate(s.q, 1.0, &s.R, &s.K);
    s.ldlt.Factorize(s.K);
    s.step = s.ldlt.Solve(-s.R);
    benchmark::DoNotOptimize(s.step.data());
  }
  PerElement(state, n);
  s.Report(state);
}

// The parts of the factorization alone, on one thread: the symbolic analysis (the setup of a
// one-step solve), the numeric factorization, the solve.
void LdltSizes(benchmark::internal::Benchmark* b) {
  for (int n = 1000; n <= 1000000; n *= 10) b->Args({n});
  b->ArgNames({"N"})->Unit(benchmark::kMicrosecond);
}

void BM_LdltAnalyze(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  NewtonState s(n);
  for (auto _ : state) {
    SparseLDLT ldlt;
    ldlt.Analyze(s.K);
    benchmark::DoNotOptimize(&ldlt);
  }
  PerElement(state, n);
}

void BM_LdltFactorize(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  NewtonState s(n);
  for (auto _ : state) {
    s.ldlt.Factorize(s.K);
    benchmark::ClobberMemory();
  }
  PerElement(state, n);
}

void BM_LdltSolve(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  NewtonState s(n);
  for (auto _ : state) {
    s.step = s.ldlt.Solve(-s.R);
    benchmark::DoNotOptimize(s.step.data());
  }
  PerElement(state, n);
}

BENCHMARK(BM_AssembleResidual)->Apply(Sizes);
BENCHMARK(BM_AssembleResidualTangent)->Apply(Sizes);
BENCHMARK(BM_NewtonIteration)->Apply(Sizes);
BENCHMARK(BM_LdltAnalyze)->Apply(LdltSizes);
BENCHMARK(BM_LdltFactorize)->Apply(LdltSizes);
BENCHMARK(BM_LdltSolve)->Apply(LdltSizes);

}  // namespace
}  // namespace ancf
