// The lowest ten modes of a clamped-free beam (gerstmayr_irschik, EA L^2/EI = 1e6): dense
// (every mode, ~dofs^3) against sparse shift-invert Lanczos (~dofs). The table is in
// benchmarks/README.md; it chose kDenseEigenDofs.

#include <benchmark/benchmark.h>

#include <ancf/solvers/modes.h>

#include "static_test_scenes.h"

namespace ancf {
namespace {

void Modes(benchmark::State& state, EigenMethod method) {
  testing::TestScene scene = testing::Cantilever("gerstmayr_irschik", static_cast<int>(state.range(0)), 1e6, 1.0);
  scene.beams[0].section.rhoA = 1;
  const Model model = testing::BuildModel(scene);
  EigenOptions options;
  options.count = 10;
  options.method = method;
  for (auto _ : state) benchmark::DoNotOptimize(ComputeModes(model, model.ReferenceDofs(), 0.0, options));
  state.counters["dofs"] = model.num_dofs();
}

void BM_ModesDense(benchmark::State& state) {
  Modes(state, EigenMethod::kDense);
}
void BM_ModesSparse(benchmark::State& state) {
  Modes(state, EigenMethod::kSparse);
}

BENCHMARK(BM_ModesDense)->Arg(25)->Arg(50)->Arg(75)->Arg(100)->Arg(250)->Arg(500)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ModesSparse)
    ->Arg(25)
    ->Arg(50)
    ->Arg(75)
    ->Arg(100)
    ->Arg(250)
    ->Arg(500)
    ->Arg(2500)
    ->Arg(25000)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ancf
