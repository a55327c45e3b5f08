// Batched element kernels (docs/kernels.md, "Batched kernels"), one benchmark per path this
// CPU supports, formulation, rule, reference and variant:
//   build/benchmarks/ancf_benchmarks --benchmark_filter='^BM_batch_'
// BM_batch_<isa>_<formulation>_<rule>_<straight|curved>/<variant>: each iteration evaluates one
// batch (the path's width of elements, each lane a different strongly deformed state);
// "per_element" is the time per element, "flops" the emitted operations per element over it,
// "cycles" the cycles per element; BM_machine_clock gives the clock (machine_clock.h).

#include <cmath>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include <ancf/element/beam_element.h>
#include <ancf/element/kernel_isa.h>

#include "element/batch_inputs.h"
#include "element/batch_kernels.h"
#include "machine_clock.h"

namespace ancf {
namespace {

constexpr const char* kVariants[] = {"Energy", "EnergyForce", "EnergyForceStiffness", "StrainResiduals",
                                     "StrainResidualsJacobian"};

// Lane j: an element of length l along x, its slopes turned by 0.25 and -0.2 rad and its end
// moved, by amounts that differ from lane to lane; curved: measured from an arc of 0.6 rad.
struct BatchData {
  std::vector<double> e, in, out;
};

BatchData Batch(const generated::FormulationKernels& f, bool curved, int w) {
  const double l = 0.5;
  BatchData d{std::vector<double>(8 * w), std::vector<double>(kBatchInputs * w),
              std::vector<double>(kBatchMaxOutputs * w)};
  for (int j = 0; j < w; ++j) {
    const double s = 1 + 0.01 * j;
    const double state[8] = {0,        0,        std::cos(0.25 * s), std::sin(0.25 * s),
                             1.02 * l, 0.05 * s, std::cos(0.2 * s),  -std::sin(0.2 * s)};
    generated::KernelInput in;
    in.l = l;
    in.EA = 1e4;
    in.EI = 10;
    if (curved) {
      const double a = 0.6;
      Vector8 e0;
      e0 << 0, 0, 1, 0, l * std::sin(a) / a, l * (1 - std::cos(a)) / a, std::cos(a), std::sin(a);
      f.strains(e0, in, in.reference_strains);
    }
    for (int k = 0; k < 8; ++k) d.e[k * w + j] = state[k];
    PackBatchInput(in, j, w, d.in.data());
  }
  return d;
}

// "cycles" is CPU time per element times the clock measured right after: the figure that
// does not move with the clock.
void RunBatch(benchmark::State& state, generated::BatchKernel kernel, BatchData d, int w, int flops) {
  const double t0 = bench::ThreadSeconds();
  for (auto _ : state) {
    benchmark::DoNotOptimize(d.e.data());
    kernel(d.e.data(), d.in.data(), d.out.data());
    benchmark::ClobberMemory();
  }
  const double seconds = (bench::ThreadSeconds() - t0) / static_cast<double>(state.iterations()) / w;
  state.counters["cycles"] = seconds * bench::CyclesPerSecond();
  state.counters["per_element"] =
      benchmark::Counter(w, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["flops"] = benchmark::Counter(flops * w, benchmark::Counter::kIsIterationInvariantRate);
}

// The clock the kernel times were taken at (machine_clock.h).
void BM_machine_clock(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(bench::CyclesPerSecond());
  state.counters["GHz"] = bench::CyclesPerSecond() * 1e-9;
}
BENCHMARK(BM_machine_clock);

const bool kRegistered = [] {
  for (KernelIsa isa : {KernelIsa::kScalar, KernelIsa::kSse2, KernelIsa::kAvx2, KernelIsa::kAvx512}) {
    if (!KernelIsaSupported(isa)) continue;
    const BatchKernelSet& set = BatchKernels(isa);
    for (int f = 0; f < generated::kNumFormulationKernels; ++f) {
      const generated::FormulationKernels& kernels = generated::kFormulationKernels[f];
      for (const bool curved : {false, true}) {
        const std::string name = std::string("BM_batch_") + KernelIsaName(isa) + "_" + kernels.formulation + "_" +
                                 kernels.rule + (curved ? "_curved/" : "_straight/");
        const generated::KernelVariants& variants = curved ? kernels.curved : kernels.straight;
        for (int v = 0; v < 5; ++v) {
          benchmark::RegisterBenchmark((name + kVariants[v]).c_str(), RunBatch, set.kernels[f][curved][v],
                                       Batch(kernels, curved, set.width), set.width, variants.flops[v]);
        }
      }
    }
  }
  return true;
}();

}  // namespace
}  // namespace ancf
