// Element kernels, one benchmark per formulation, rule, reference (straight or curved) and
// variant:
//   build/benchmarks/ancf_benchmarks --benchmark_filter='_(straight|curved)/'
//       --benchmark_repetitions=9 --benchmark_report_aggregates_only
// Each iteration evaluates one element at a fixed, strongly deformed state; the counter
// "flops" is the kernel's emitted operation count divided by its time, "cycles" its cycles.

#include <cmath>
#include <string>

#include <Eigen/Geometry>
#include <benchmark/benchmark.h>

#include <ancf/element/beam_element.h>

#include "machine_clock.h"

namespace ancf {
namespace {

constexpr double kLength = 0.5;

// A circular arc of length l turning by 0.6 rad: the curved elements' reference shape.
Vector8 Arc(double l) {
  const double a = 0.6;
  Vector8 e0;
  e0 << 0, 0, 1, 0, l * std::sin(a) / a, l * (1 - std::cos(a)) / a, std::cos(a), std::sin(a);
  return e0;
}

// The element's reference shape (straight: [0, l] on the x axis) rotated by 0.3 rad and moved
// to (0.1, -0.2), plus a strong deformation. Straight, this is RigidPlacement(0.1, -0.2, 0.3, l).
Vector8 State(const BeamElement& element) {
  const ElementParameters& p = element.parameters();
  const Vector8 e0 = p.reference_shape.value_or(RigidPlacement(0, 0, 0, p.length));
  const Eigen::Rotation2Dd rotation(0.3);
  Vector8 e;
  for (int k = 0; k < 4; ++k) e.segment<2>(2 * k) = rotation * e0.segment<2>(2 * k);
  for (int k : {0, 4}) e.segment<2>(k) += Eigen::Vector2d(0.1, -0.2);
  Vector8 delta;
  delta << 0.0, 0.0, -0.05, 0.22, 0.015, 0.004, 0.07, -0.25;
  return e + delta;
}

BeamElement Element(const std::string& formulation, const std::string& rule, bool curved) {
  ElementParameters p;
  p.length = kLength;
  if (curved) p.reference_shape = Arc(kLength);
  p.EA = 1e4;
  p.EI = 10;
  p.rhoA = 1;
  p.formulation = formulation;
  p.quadrature = rule;
  return BeamElement::Create(p);
}

// Runs `kernel` in the benchmark loop. Printed as e.g. "flops=6.8G/s": 6.8 emitted operations
// per nanosecond; "cycles": CPU time per call times the clock measured right after
// (machine_clock.h), the figure that does not move with the clock.
template <typename Kernel>
void Time(benchmark::State& state, int flops, const Kernel& kernel) {
  const double t0 = bench::ThreadSeconds();
  for (auto _ : state) {
    kernel();
    benchmark::ClobberMemory();
  }
  const double seconds = (bench::ThreadSeconds() - t0) / static_cast<double>(state.iterations());
  state.counters["cycles"] = seconds * bench::CyclesPerSecond();
  state.counters["flops"] = benchmark::Counter(flops, benchmark::Counter::kIsIterationInvariantRate);
}

void Energy(benchmark::State& state, const BeamElement& element) {
  Vector8 e = State(element);
  Time(state, element.variants().flops[0], [&] {
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(element.Energy(e));
  });
}

void EnergyForce(benchmark::State& state, const BeamElement& element) {
  Vector8 e = State(element);
  Vector8 force;
  Time(state, element.variants().flops[1], [&] {
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(element.EnergyForce(e, &force));
  });
}

void EnergyForceStiffness(benchmark::State& state, const BeamElement& element) {
  Vector8 e = State(element);
  Vector8 force;
  Matrix8 stiffness;
  Time(state, element.variants().flops[2], [&] {
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(element.EnergyForceStiffness(e, &force, &stiffness));
  });
}

void StrainResiduals(benchmark::State& state, const BeamElement& element) {
  Vector8 e = State(element);
  double r[generated::kMaxStrainResiduals];
  Time(state, element.variants().flops[3], [&] {
    benchmark::DoNotOptimize(e);
    element.StrainResiduals(e, r);
  });
}

void StrainResidualsJacobian(benchmark::State& state, const BeamElement& element) {
  Vector8 e = State(element);
  double r[generated::kMaxStrainResiduals], J[8 * generated::kMaxStrainResiduals];
  Time(state, element.variants().flops[4], [&] {
    benchmark::DoNotOptimize(e);
    element.StrainResidualsJacobian(e, r, J);
  });
}

// Registers BM_<formulation>_<rule>_<straight|curved>/<variant> for every generated
// formulation, reference and kernel variant, so a new formulation is benchmarked without
// editing this file.
const bool kRegistered = [] {
  for (const auto& [formulation, rule] : AvailableFormulations()) {
    for (const bool curved : {false, true}) {
      const std::string name = "BM_" + formulation + "_" + rule + (curved ? "_curved/" : "_straight/");
      const BeamElement element = Element(formulation, rule, curved);
      benchmark::RegisterBenchmark((name + "Energy").c_str(), Energy, element);
      benchmark::RegisterBenchmark((name + "EnergyForce").c_str(), EnergyForce, element);
      benchmark::RegisterBenchmark((name + "EnergyForceStiffness").c_str(), EnergyForceStiffness, element);
      benchmark::RegisterBenchmark((name + "StrainResiduals").c_str(), StrainResiduals, element);
      benchmark::RegisterBenchmark((name + "StrainResidualsJacobian").c_str(), StrainResidualsJacobian, element);
    }
  }
  return true;
}();

}  // namespace
}  // namespace ancf
