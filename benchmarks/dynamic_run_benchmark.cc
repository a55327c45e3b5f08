// Whole dynamic runs: the peer's self-weight cantilever released from straight
// (benchmarks/peer_scenes.py: L = 2, rhoA = 78, EA = 1e6, EI = 1e6/1200, gravity,
// gerstmayr_irschik gauss_5_3, clamped at its start), generalized-alpha rho_inf = 0.9 at the
// fixed step h = 1e-4 (the peer's fixed steps), the tip sampled every 0.01 s in memory as the
// Python package records it. Arguments: elements, and the run's length in ms (1000: the
// peer's 1 s, 10 000 steps; 100: a quick tenth of it). Counters: Newton iterations per step
// and factorizations per run; the time is Integrate's (setup, steps, energy balance, samples).

#include <string>

#include <benchmark/benchmark.h>

#include <ancf/io/dynamic_output.h>
#include <ancf/io/scene_reader.h>
#include <ancf/solvers/time_integration.h>

namespace ancf {
namespace {

Scene PeerCantilever(int elements, double end_time) {
  const std::string json = R"({
    "beams": [{"name": "c", "start": [0, 0], "direction": [1, 0], "length": 2.0,
               "elements": )" +
                           std::to_string(elements) +
                           R"(, "EA": 1e6, "EI": 833.3333333333334, "rhoA": 78.0,
               "formulation": "gerstmayr_irschik", "quadrature": "gauss_5_3"}],
    "supports": [{"type": "clamp", "beam": "c", "node": "start"}],
    "loads": [{"type": "gravity", "value": [0, -9.81]}],
    "analysis": {"type": "dynamic", "end_time": )" +
                           std::to_string(end_time) +
                           R"(, "time_step": 1e-4, "rho_infinity": 0.9,
                 "output_interval": 0.01, "step_control": "fixed"},
    "output": {"nodes": [{"beam": "c", "node": "end"}]}
  })";
  return ParseScene(json, "peer cantilever");
}

void BM_PeerCantileverRun(benchmark::State& state) {
  const Scene scene = PeerCantilever(static_cast<int>(state.range(0)), static_cast<double>(state.range(1)) / 1000);
  DynamicSummary summary;
  for (auto _ : state) {
    DynamicRecorder recorder(scene.model, scene.output);
    summary = Integrate(scene.model, scene.analysis.dynamic, scene.analysis.initial,
                        [&](const DynamicState& s) { recorder.Observe(s); });
    benchmark::DoNotOptimize(recorder.rows().data());
  }
  if (!summary.usable()) state.SkipWithError(summary.message.c_str());
  state.counters["iterations_per_step"] = static_cast<double>(summary.iterations) / summary.steps;
  state.counters["factorizations"] = summary.factorizations;
}
BENCHMARK(BM_PeerCantileverRun)
    ->ArgNames({"elements", "ms"})
    ->Args({32, 100})
    ->Args({128, 100})
    ->Args({32, 1000})
    ->Args({128, 1000})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ancf
