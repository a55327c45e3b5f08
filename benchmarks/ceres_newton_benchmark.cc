// Whole static solves (SolveStatic, setup included) with Newton and with Ceres (the default
// energy form, sparse normal Cholesky, LM) on the same scenes, so that the Ceres / Newton
// ratio comes from one run (docs/static-solver.md, "Ceres: where the time goes"). Run with
// --benchmark_enable_random_interleaving=true to spread the machine's load over both.
// Counters: iterations (Newton or Ceres iterations over the path) and steps (converged
// load steps; more than the scene asks for means cut-backs).

#include <string>

#include <benchmark/benchmark.h>

#include <ancf/model/model.h>
#include <ancf/solvers/static_solver.h>

#include "static_test_scenes.h"

namespace ancf {
namespace {

using testing::TestScene;

// The peer's tip-load scene (benchmarks/peer_scenes.py, docs/peer-comparison.md): L = 2,
// EA = 2.07e9, EI = 1.725e6, tip load 3 EI/L^2 in 10 steps.
TestScene PeerTipLoad(int elements) {
  constexpr double kL = 2.0, kEI = 1.725e6;
  TestScene scene = testing::S1("gerstmayr_irschik", elements, 3.0, 10);
  scene.beams[0].length = kL;
  scene.beams[0].section.EA = 2.07e9;
  scene.beams[0].section.EI = kEI;
  scene.loads[0].value = Eigen::Vector2d(0, -3 * kEI / (kL * kL));
  return scene;
}

struct Case {
  const char* name;
  TestScene scene;
};

// S1 and S2 as docs/static-solver.md measures them (gerstmayr_irschik, EA L^2/EI = 1e7
// unless named), and the peer's scene.
Case Cases(int index) {
  switch (index) {
    case 0: return {"S1_alpha3_1step_32el", testing::S1("gerstmayr_irschik", 32, 3.0, 1)};
    case 1: return {"S1_alpha10_10steps_16el_1e5", testing::S1("gerstmayr_irschik", 16, 10.0, 10, 1e5)};
    case 2: return {"S2_k1_8steps_32el", testing::S2("gerstmayr_irschik", 32, 1.0, 8)};
    case 3: return {"S2_k2_16steps_32el", testing::S2("gerstmayr_irschik", 32, 2.0, 16)};
    default: return {"peer_tip_load_10steps_64el", PeerTipLoad(64)};
  }
}
constexpr int kNumCases = 5;

void Solve(benchmark::State& state, const TestScene& scene, StaticOptions::Solver solver) {
  const Model model = testing::BuildModel(scene);
  StaticOptions options = scene.analysis;
  options.solver = solver;
  StaticSummary summary;
  for (auto _ : state) {
    summary = SolveStatic(model, options);
    benchmark::DoNotOptimize(summary.path.back().q.data());
  }
  if (!summary.usable()) state.SkipWithError(summary.BriefReport().c_str());
  state.counters["iterations"] = summary.iterations;
  state.counters["steps"] = summary.steps;
}

const bool kRegistered = [] {
  for (int c = 0; c < kNumCases; ++c) {
    const Case scene = Cases(c);
    for (const auto& [name, solver] :
         {std::pair{"newton", StaticOptions::Solver::kNewton}, std::pair{"ceres", StaticOptions::Solver::kCeres}}) {
      benchmark::RegisterBenchmark(
          (std::string("BM_Static/") + scene.name + "/" + name).c_str(),
          [scene = scene.scene, solver = solver](benchmark::State& state) { Solve(state, scene, solver); })
          ->Unit(benchmark::kMillisecond);
    }
  }
  return true;
}();

}  // namespace
}  // namespace ancf
