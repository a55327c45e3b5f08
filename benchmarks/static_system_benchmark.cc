// System level: residual and tangent assembly, and one whole Newton iteration (assembly +
// numeric factorization + solve, symbolic analysis done once outside the loop), for a
// clamped gerstmayr_irschik cantilever of N elements bent into a quarter circle.
// Counter "elements" is elements processed per second (1/x = time per element per call):
// constant in N means linear cost.

#include <cmath>
#include <string>

#include <Eigen/SparseCholesky>
#include <benchmark/benchmark.h>

#include "assembly/static_system.h"
#include "model/model.h"
#include "static_test_scenes.h"

namespace ancf {
namespace {

// The S1 cantilever (gerstmayr_irschik, EA L^2/EI = 1e7, tip load alpha = 3).
Scene Cantilever(int elements) { return testing::S1("gerstmayr_irschik", elements, 3.0, 1); }

// The dofs of the beam bent into a quarter circle (a strongly deformed state).
Eigen::VectorXd QuarterCircle(const Model& model) {
  Eigen::VectorXd x = model.reference();
  const int n = model.scene().beams[0].elements;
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

void BM_AssembleResidual(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Model model = Model::Build(Cantilever(n));
  const StaticSystem system(model);
  const Eigen::VectorXd q = QuarterCircle(model);
  Eigen::VectorXd R;
  for (auto _ : state) {
    system.Evaluate(q, 1.0, &R, nullptr);
    benchmark::DoNotOptimize(R.data());
  }
  PerElement(state, n);
}

void BM_AssembleResidualTangent(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Model model = Model::Build(Cantilever(n));
  const StaticSystem system(model);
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
  const int n = static_cast<int>(state.range(0));
  const Model model = Model::Build(Cantilever(n));
  const StaticSystem system(model);
  const Eigen::VectorXd q = QuarterCircle(model);
  Eigen::VectorXd R, step;
  SparseMatrix K;
  system.Evaluate(q, 1.0, &R, &K);
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
  ldlt.analyzePattern(K);
  for (auto _ : state) {
    system.Evaluate(q, 1.0, &R, &K);
    ldlt.factorize(K);
    step = ldlt.solve(-R);
    benchmark::DoNotOptimize(step.data());
  }
  PerElement(state, n);
}

BENCHMARK(BM_AssembleResidual)->RangeMultiplier(10)->Range(10, 100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AssembleResidualTangent)->RangeMultiplier(10)->Range(10, 100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NewtonIteration)->RangeMultiplier(10)->Range(10, 100000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ancf
