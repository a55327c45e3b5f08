// The generated gerstmayr_irschik (gauss_5_3) kernels against the ways other codes get the
// same derivatives, all evaluated at the same strongly deformed state:
//   (a) forward-mode automatic differentiation with Ceres Jets: Jet<8> over the energy for
//       the gradient, and Jet<8> over a hand-written internal force for the tangent (the
//       approach Exudyn takes);
//   (b) central finite differences of the (generated) internal force: 16 force calls for
//       the tangent, the approach of Chrono's ANCF cable;
//   (c) the same SymPy derivation without its structure: the energy written directly in the
//       8 nodal coordinates, sympy.diff, one CSE (generated/expanded_reference.h), also for
//       chord_frame; "flops" is its emitted operation count over the time.
// Compare with BM_<formulation>_<rule>/* from element_kernels_benchmark.cc in the same run.
// Each alternative is checked against the generated kernel before it is timed.

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <benchmark/benchmark.h>
#include <ceres/jet.h>

#include <ancf/element/beam_element.h>
#include <ancf/generated/expanded_reference.h>

#include "test_support.h"

namespace ancf {
namespace {

constexpr double kL = 0.5, kEA = 1e4, kEI = 10;

Vector8 State() {
  Vector8 e = RigidPlacement(0.1, -0.2, 0.3, kL);
  Vector8 delta;
  delta << 0.0, 0.0, -0.05, 0.22, 0.015, 0.004, 0.07, -0.25;
  return e + delta;
}

BeamElement Element(const char* formulation = "gerstmayr_irschik", const char* rule = "gauss_5_3") {
  return BeamElement::Create(testing::Parameters(formulation, rule, kL, kEA, kEI));
}

generated::KernelInput Input() {
  generated::KernelInput in;
  in.l = kL;
  in.EA = kEA;
  in.EI = kEI;
  return in;
}

// Shape-function derivatives at the Gauss points, computed once, as the AD code would.
struct Rule {
  std::vector<std::pair<testing::Hermite, double>> axial, bending;
  Rule() {
    for (const auto& [xi, w] : testing::GaussLegendreUnit(5)) axial.emplace_back(testing::Hermite(xi, kL), w);
    for (const auto& [xi, w] : testing::GaussLegendreUnit(3)) bending.emplace_back(testing::Hermite(xi, kL), w);
  }
};
const Rule& GaussRule() {
  static const Rule rule;
  return rule;
}

// The gerstmayr_irschik energy written directly, for any scalar type.
template <typename T>
T Energy(const T* e) {
  using std::sqrt;
  T U = T(0);
  for (const auto& [H, w] : GaussRule().axial) {
    T x = T(0), y = T(0);
    for (int k = 0; k < 4; ++k) {
      x += H.dN[k] * e[2 * k];
      y += H.dN[k] * e[2 * k + 1];
    }
    const T eps = sqrt(x * x + y * y) - 1.0;
    U += 0.5 * kEA * w * kL * eps * eps;
  }
  for (const auto& [H, w] : GaussRule().bending) {
    T x = T(0), y = T(0), xx = T(0), yy = T(0);
    for (int k = 0; k < 4; ++k) {
      x += H.dN[k] * e[2 * k];
      y += H.dN[k] * e[2 * k + 1];
      xx += H.ddN[k] * e[2 * k];
      yy += H.ddN[k] * e[2 * k + 1];
    }
    const T K = (x * yy - y * xx) / (x * x + y * y);
    U += 0.5 * kEI * w * kL * K * K;
  }
  return U;
}

// The gerstmayr_irschik internal force dU/de written by hand, for any scalar type.
template <typename T>
void Force(const T* e, T* f) {
  using std::sqrt;
  for (int k = 0; k < 8; ++k) f[k] = T(0);
  for (const auto& [H, w] : GaussRule().axial) {
    T x = T(0), y = T(0);
    for (int k = 0; k < 4; ++k) {
      x += H.dN[k] * e[2 * k];
      y += H.dN[k] * e[2 * k + 1];
    }
    const T norm = sqrt(x * x + y * y);
    const T s = kEA * w * kL * (norm - 1.0) / norm;  // EA eps d|r'|/dr'
    for (int k = 0; k < 4; ++k) {
      f[2 * k] += s * x * H.dN[k];
      f[2 * k + 1] += s * y * H.dN[k];
    }
  }
  for (const auto& [H, w] : GaussRule().bending) {
    T x = T(0), y = T(0), xx = T(0), yy = T(0);
    for (int k = 0; k < 4; ++k) {
      x += H.dN[k] * e[2 * k];
      y += H.dN[k] * e[2 * k + 1];
      xx += H.ddN[k] * e[2 * k];
      yy += H.ddN[k] * e[2 * k + 1];
    }
    const T n2 = x * x + y * y;
    const T K = (x * yy - y * xx) / n2;
    const T m = kEI * w * kL * K;  // EI K, times dK/d(r', r'')
    const T dx = m * (yy - 2.0 * x * K) / n2, dy = m * (-xx - 2.0 * y * K) / n2;
    const T dxx = -m * y / n2, dyy = m * x / n2;
    for (int k = 0; k < 4; ++k) {
      f[2 * k] += dx * H.dN[k] + dxx * H.ddN[k];
      f[2 * k + 1] += dy * H.dN[k] + dyy * H.ddN[k];
    }
  }
}

using Jet = ceres::Jet<double, 8>;

double JetGradient(const Vector8& e, Vector8* gradient) {
  Jet x[8];
  for (int k = 0; k < 8; ++k) x[k] = Jet(e(k), k);
  const Jet U = Energy(x);
  *gradient = U.v;
  return U.a;
}

void JetStiffness(const Vector8& e, Vector8* force, Matrix8* stiffness) {
  Jet x[8], f[8];
  for (int k = 0; k < 8; ++k) x[k] = Jet(e(k), k);
  Force(x, f);
  for (int i = 0; i < 8; ++i) {
    (*force)(i) = f[i].a;
    stiffness->row(i) = f[i].v.transpose();
  }
}

void FiniteDifferenceStiffness(const BeamElement& element, const Vector8& e, Matrix8* stiffness) {
  const double h = 1e-6;
  Vector8 plus, minus;
  for (int k = 0; k < 8; ++k) {
    Vector8 a = e, b = e;
    a(k) += h;
    b(k) -= h;
    element.EnergyForce(a, &plus);
    element.EnergyForce(b, &minus);
    stiffness->col(k) = (plus - minus) / (2 * h);
  }
}

// The alternatives compute what the generated kernel computes (else the timing means nothing).
const bool kChecked = [] {
  const BeamElement element = Element();
  const Vector8 e = State();
  Vector8 f, f_jet, f_hand;
  Matrix8 K, K_jet, K_fd;
  element.EnergyForceStiffness(e, &f, &K);
  JetGradient(e, &f_jet);
  JetStiffness(e, &f_hand, &K_jet);
  FiniteDifferenceStiffness(element, e, &K_fd);
  const double scale = K.cwiseAbs().maxCoeff();
  // The expanded references, for both formulations they exist for.
  Vector8 f_gi, f_cf, f_cf_expanded;
  Matrix8 K_gi, K_cf, K_cf_expanded;
  generated::GerstmayrIrschikGauss53ExpandedEnergyGradientHessian(e, Input(), &f_gi, &K_gi);
  const BeamElement chord_frame = Element("chord_frame", "exact");
  chord_frame.EnergyForceStiffness(e, &f_cf, &K_cf);
  generated::ChordFrameExactExpandedEnergyGradientHessian(e, Input(), &f_cf_expanded, &K_cf_expanded);
  if ((f - f_jet).cwiseAbs().maxCoeff() > 1e-10 * f.cwiseAbs().maxCoeff() ||
      (f - f_hand).cwiseAbs().maxCoeff() > 1e-10 * f.cwiseAbs().maxCoeff() ||
      (f - f_gi).cwiseAbs().maxCoeff() > 1e-10 * f.cwiseAbs().maxCoeff() ||
      (f_cf - f_cf_expanded).cwiseAbs().maxCoeff() > 1e-10 * f_cf.cwiseAbs().maxCoeff() ||
      (K - K_jet).cwiseAbs().maxCoeff() > 1e-10 * scale || (K - K_gi).cwiseAbs().maxCoeff() > 1e-10 * scale ||
      (K_cf - K_cf_expanded).cwiseAbs().maxCoeff() > 1e-10 * K_cf.cwiseAbs().maxCoeff() ||
      (K - K_fd).cwiseAbs().maxCoeff() > 1e-6 * scale) {
    std::fprintf(stderr, "kernel_alternatives_benchmark: an alternative disagrees with the kernel\n");
    std::abort();
  }
  return true;
}();

void BM_gerstmayr_irschik_gauss_5_3_JetGradient(benchmark::State& state) {
  Vector8 e = State(), gradient;
  for (auto _ : state) {
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(JetGradient(e, &gradient));
    benchmark::ClobberMemory();
  }
}

void BM_gerstmayr_irschik_gauss_5_3_JetOverHandForceStiffness(benchmark::State& state) {
  Vector8 e = State(), force;
  Matrix8 stiffness;
  for (auto _ : state) {
    benchmark::DoNotOptimize(e);
    JetStiffness(e, &force, &stiffness);
    benchmark::ClobberMemory();
  }
}

void BM_gerstmayr_irschik_gauss_5_3_FiniteDifferenceStiffness(benchmark::State& state) {
  const BeamElement element = Element();
  Vector8 e = State();
  Matrix8 stiffness;
  for (auto _ : state) {
    benchmark::DoNotOptimize(e);
    FiniteDifferenceStiffness(element, e, &stiffness);
    benchmark::ClobberMemory();
  }
}

void ExpandedForceStiffness(benchmark::State& state, generated::EnergyGradientHessianKernel kernel, int flops) {
  Vector8 e = State(), force;
  Matrix8 stiffness;
  const generated::KernelInput in = Input();
  for (auto _ : state) {
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(kernel(e, in, &force, &stiffness));
    benchmark::ClobberMemory();
  }
  state.counters["flops"] = benchmark::Counter(flops, benchmark::Counter::kIsIterationInvariantRate);
}

const bool kExpandedRegistered = [] {
  benchmark::RegisterBenchmark("BM_gerstmayr_irschik_gauss_5_3_ExpandedForceStiffness", ExpandedForceStiffness,
                               &generated::GerstmayrIrschikGauss53ExpandedEnergyGradientHessian,
                               generated::kGerstmayrIrschikGauss53ExpandedFlops);
  benchmark::RegisterBenchmark("BM_chord_frame_exact_ExpandedForceStiffness", ExpandedForceStiffness,
                               &generated::ChordFrameExactExpandedEnergyGradientHessian,
                               generated::kChordFrameExactExpandedFlops);
  return true;
}();

BENCHMARK(BM_gerstmayr_irschik_gauss_5_3_JetGradient);
BENCHMARK(BM_gerstmayr_irschik_gauss_5_3_JetOverHandForceStiffness);
BENCHMARK(BM_gerstmayr_irschik_gauss_5_3_FiniteDifferenceStiffness);

}  // namespace
}  // namespace ancf
