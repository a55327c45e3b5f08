// Element kernels, one benchmark per formulation, rule and variant:
//   build/benchmarks/ancf_benchmarks --benchmark_repetitions=9 --benchmark_report_aggregates_only
// Each iteration evaluates one element at a fixed, strongly deformed state; the counter
// "flops" is the kernel's emitted operation count divided by its time.

#include <string>

#include <benchmark/benchmark.h>

#include <ancf/element/beam_element.h>

namespace ancf {
namespace {

Vector8 State() {
  Vector8 e = RigidPlacement(0.1, -0.2, 0.3, 0.5);
  Vector8 delta;
  delta << 0.0, 0.0, -0.05, 0.22, 0.015, 0.004, 0.07, -0.25;
  return e + delta;
}

BeamElement Element(const std::string& formulation, const std::string& rule) {
  ElementParameters p;
  p.length = 0.5;
  p.EA = 1e4;
  p.EI = 10;
  p.rhoA = 1;
  p.formulation = formulation;
  p.quadrature = rule;
  return BeamElement::Create(p);
}

// Printed as e.g. "flops=6.8G/s": 6.8 emitted operations per nanosecond.
void SetFlopRate(benchmark::State& state, int flops) {
  state.counters["flops"] = benchmark::Counter(flops, benchmark::Counter::kIsIterationInvariantRate);
}

void Energy(benchmark::State& state, const BeamElement& element) {
  Vector8 e = State();
  for (auto _ : state) {
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(element.Energy(e));
  }
  SetFlopRate(state, element.variants().flops[0]);
}

void EnergyForce(benchmark::State& state, const BeamElement& element) {
  Vector8 e = State();
  Vector8 force;
  for (auto _ : state) {
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(element.EnergyForce(e, &force));
    benchmark::ClobberMemory();
  }
  SetFlopRate(state, element.variants().flops[1]);
}

void EnergyForceStiffness(benchmark::State& state, const BeamElement& element) {
  Vector8 e = State();
  Vector8 force;
  Matrix8 stiffness;
  for (auto _ : state) {
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(element.EnergyForceStiffness(e, &force, &stiffness));
    benchmark::ClobberMemory();
  }
  SetFlopRate(state, element.variants().flops[2]);
}

void StrainResiduals(benchmark::State& state, const BeamElement& element) {
  Vector8 e = State();
  double r[generated::kMaxStrainResiduals];
  for (auto _ : state) {
    benchmark::DoNotOptimize(e);
    element.StrainResiduals(e, r);
    benchmark::ClobberMemory();
  }
  SetFlopRate(state, element.variants().flops[3]);
}

void StrainResidualsJacobian(benchmark::State& state, const BeamElement& element) {
  Vector8 e = State();
  double r[generated::kMaxStrainResiduals], J[8 * generated::kMaxStrainResiduals];
  for (auto _ : state) {
    benchmark::DoNotOptimize(e);
    element.StrainResidualsJacobian(e, r, J);
    benchmark::ClobberMemory();
  }
  SetFlopRate(state, element.variants().flops[4]);
}

// Registers BM_<formulation>_<rule>/<variant> for every generated formulation and kernel
// variant, so a new formulation is benchmarked without editing this file.
const bool kRegistered = [] {
  for (const auto& [formulation, rule] : AvailableFormulations()) {
    const std::string name = "BM_" + formulation + "_" + rule + "/";
    const BeamElement element = Element(formulation, rule);
    benchmark::RegisterBenchmark((name + "Energy").c_str(), Energy, element);
    benchmark::RegisterBenchmark((name + "EnergyForce").c_str(), EnergyForce, element);
    benchmark::RegisterBenchmark((name + "EnergyForceStiffness").c_str(), EnergyForceStiffness, element);
    benchmark::RegisterBenchmark((name + "StrainResiduals").c_str(), StrainResiduals, element);
    benchmark::RegisterBenchmark((name + "StrainResidualsJacobian").c_str(), StrainResidualsJacobian, element);
  }
  return true;
}();

}  // namespace
}  // namespace ancf
