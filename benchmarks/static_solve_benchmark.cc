// Whole static Newton solves of the scenes of benchmarks/peer_scenes.py (gerstmayr_irschik
// gauss_5_3, clamped at the start): the self-weight cantilever in one load step (32/128/512
// elements) and the tip load 3EI/L^2 in 10 load steps (8/64/256), and the phases of a solve:
// the solver's setup (pattern and slots), one residual and tangent evaluation (kernels and
// scatter), the first factorization (symbolic analysis included) and a refactorization.
// Counter "iterations": Newton iterations per solve.

#include <benchmark/benchmark.h>

#include <ancf/solvers/static_solver.h>

#include "assembly/force_assembler.h"
#include "solvers/step_solver.h"
#include "solvers/tangent_factorization.h"
#include "static_test_scenes.h"

namespace ancf {
namespace {

using testing::BuildModel;
using testing::TestScene;

TestScene PeerCantilever(int elements, double L, double EA, double EI, double rhoA) {
  TestScene scene = testing::Cantilever("gerstmayr_irschik", elements, EA, EI, L);
  scene.beams[0].section.rhoA = rhoA;
  scene.beams[0].section.quadrature = "gauss_5_3";
  return scene;
}

// L = 2, EA = 1e6, EI = 1e6 / 1200, rhoA = 78, g = 9.81: one load step.
TestScene SelfWeight(int elements) {
  TestScene scene = PeerCantilever(elements, 2.0, 1e6, 1e6 / 1200, 78.0);
  LoadSpec gravity;
  gravity.type = LoadSpec::Type::kGravity;
  gravity.value = Eigen::Vector2d(0, -9.81);
  gravity.path = "loads[0]";
  scene.loads.push_back(gravity);
  scene.analysis.load_steps = 1;
  return scene;
}

// L = 2, EA = 2.07e9, EI = 1.725e6, tip load P = 3 EI / L^2 down: 10 load steps.
TestScene TipLoad(int elements) {
  constexpr double L = 2.0, EI = 1.725e6;
  TestScene scene = PeerCantilever(elements, L, 2.07e9, EI, 0.0);
  LoadSpec load;
  load.type = LoadSpec::Type::kForce;
  load.node = testing::Tip(scene);
  load.value = Eigen::Vector2d(0, -3 * EI / (L * L));
  load.path = "loads[0]";
  scene.loads.push_back(load);
  scene.analysis.load_steps = 10;
  return scene;
}

TestScene Scene(benchmark::State& state) {
  return state.range(0) == 0 ? SelfWeight(static_cast<int>(state.range(1))) : TipLoad(static_cast<int>(state.range(1)));
}

void Scenes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"tip_load", "elements"});
  for (int n : {32, 128, 512}) b->Args({0, n});
  for (int n : {8, 64, 256}) b->Args({1, n});
  b->Unit(benchmark::kMicrosecond);
}

// SolveStatic as a scene's run calls it, validation and warnings included.
void BM_SolveStatic(benchmark::State& state) {
  const TestScene scene = Scene(state);
  const Model model = BuildModel(scene);
  int iterations = 0;
  for (auto _ : state) {
    const StaticSummary summary = SolveStatic(model, scene.analysis);
    if (summary.status != SolveStatus::kConverged) state.SkipWithError("not converged");
    iterations = summary.iterations;
  }
  state.counters["iterations"] = iterations;
}
BENCHMARK(BM_SolveStatic)->Apply(Scenes);

// The solver's setup: the assembler's pattern and slots (the symbolic analysis comes with the
// first factorization).
void BM_NewtonSetup(benchmark::State& state) {
  const TestScene scene = Scene(state);
  const Model model = BuildModel(scene);
  for (auto _ : state) benchmark::DoNotOptimize(MakeNewtonStepSolver(model, scene.analysis));
}
BENCHMARK(BM_NewtonSetup)->Apply(Scenes);

// One residual and tangent evaluation at the solution: the kernels and the scatter.
void BM_Evaluate(benchmark::State& state) {
  const TestScene scene = Scene(state);
  const Model model = BuildModel(scene);
  const Eigen::VectorXd q = SolveStatic(model, scene.analysis).q();
  const ForceAssembler assembler(model);
  Eigen::VectorXd R;
  SparseMatrix K;
  for (auto _ : state) benchmark::DoNotOptimize(assembler.Evaluate(q, 1.0, &R, &K));
}
BENCHMARK(BM_Evaluate)->Apply(Scenes);

// The first factorization of a fresh TangentFactorization (symbolic analysis and numeric
// factorization), and a numeric refactorization with the analysis reused.
void Factorizations(benchmark::State& state, bool first) {
  const TestScene scene = Scene(state);
  const Model model = BuildModel(scene);
  const ForceAssembler assembler(model);
  Eigen::VectorXd R;
  SparseMatrix K;
  assembler.Evaluate(SolveStatic(model, scene.analysis).q(), 1.0, &R, &K);
  TangentFactorization reused(model, assembler.symmetric());
  reused.Factorize(K);
  for (auto _ : state) {
    if (first) {
      TangentFactorization fresh(model, assembler.symmetric());
      benchmark::DoNotOptimize(fresh.Factorize(K));
    } else {
      benchmark::DoNotOptimize(reused.Factorize(K));
    }
  }
}
void BM_FirstFactorization(benchmark::State& state) {
  Factorizations(state, true);
}
void BM_Refactorization(benchmark::State& state) {
  Factorizations(state, false);
}
BENCHMARK(BM_FirstFactorization)->Apply(Scenes);
BENCHMARK(BM_Refactorization)->Apply(Scenes);

}  // namespace
}  // namespace ancf
