// Which Ceres configuration the static solver should use: one run over the forms, linear
// solvers and trust-region strategies on the S1 cantilever (alpha = 3, 32 elements,
// gerstmayr_irschik, one load step) from EA L^2/EI = 1e3 to 1e9, against Newton.
//
//   build/benchmarks/ancf_ceres_configurations > table.md     (about a minute)
//
// Prints a markdown table: status, Ceres iterations, wall time, and the tip-deflection
// difference from Newton. docs/static-solver.md quotes its latest output.

#include <cmath>
#include <cstdio>

#include <ancf/model/model.h>
#include <ancf/solvers/static_solver.h>

#include "static_test_scenes.h"

namespace {

using ancf::CeresOptions;

ancf::testing::TestScene Cantilever(double ratio) {
  return ancf::testing::S1("gerstmayr_irschik", 32, 3.0, 1, ratio);
}

struct Configuration {
  const char* name;
  CeresOptions options;
};

}  // namespace

int main() {
  using F = CeresOptions::Form;
  using L = CeresOptions::LinearSolver;
  using T = CeresOptions::TrustRegion;
  const Configuration configurations[] = {
      {"energy, sparse_normal_cholesky, LM (default)", {F::kEnergy, L::kSparseNormalCholesky, T::kLevenbergMarquardt}},
      {"energy, dense_qr, LM", {F::kEnergy, L::kDenseQr, T::kLevenbergMarquardt}},
      {"energy, dense_normal_cholesky, LM", {F::kEnergy, L::kDenseNormalCholesky, T::kLevenbergMarquardt}},
      {"energy, cgnr, LM", {F::kEnergy, L::kCgnr, T::kLevenbergMarquardt}},
      {"energy, sparse_normal_cholesky, dogleg", {F::kEnergy, L::kSparseNormalCholesky, T::kDogleg}},
      {"equilibrium, sparse_normal_cholesky, LM", {F::kEquilibrium, L::kSparseNormalCholesky, T::kLevenbergMarquardt}},
      {"equilibrium, dense_qr, LM", {F::kEquilibrium, L::kDenseQr, T::kLevenbergMarquardt}},
      {"equilibrium, sparse_normal_cholesky, dogleg", {F::kEquilibrium, L::kSparseNormalCholesky, T::kDogleg}},
  };
  const double ratios[] = {1e3, 1e5, 1e7, 1e9};
  std::printf("| configuration |");
  for (double r : ratios) std::printf(" EA L²/EI = %.0e |", r);
  std::printf("\n|---|");
  for (size_t k = 0; k < sizeof ratios / sizeof *ratios; ++k) std::printf("---|");
  std::printf("\n");
  double w_newton[4];
  double t_newton[4];
  int it_newton[4];
  for (int k = 0; k < 4; ++k) {
    const ancf::testing::TestScene scene = Cantilever(ratios[k]);
    const ancf::Model model = ancf::testing::BuildModel(scene);
    const ancf::StaticSummary summary = ancf::SolveStatic(model, scene.analysis);
    w_newton[k] = -model.Expand(summary.q(), 1.0)(model.RawIndex(0, 32, 1));
    t_newton[k] = summary.wall_time_seconds;
    it_newton[k] = summary.iterations;
  }
  std::printf("| Newton (reference) |");
  for (int k = 0; k < 4; ++k) std::printf(" %d it, %.2f ms |", it_newton[k], t_newton[k] * 1e3);
  std::printf("\n");
  for (const Configuration& c : configurations) {
    std::printf("| %s |", c.name);
    for (int k = 0; k < 4; ++k) {
      ancf::testing::TestScene scene = Cantilever(ratios[k]);
      scene.analysis.solver = ancf::StaticOptions::Solver::kCeres;
      scene.analysis.ceres = c.options;
      scene.analysis.min_step = 1;  // one attempt: measure the configuration, not the cut-backs
      const ancf::Model model = ancf::testing::BuildModel(scene);
      const ancf::StaticSummary summary = ancf::SolveStatic(model, scene.analysis);
      if (!summary.usable()) {
        std::printf(" no convergence (%d it, %.0f ms) |", summary.iterations, summary.wall_time_seconds * 1e3);
        continue;
      }
      const double w = -model.Expand(summary.q(), 1.0)(model.RawIndex(0, 32, 1));
      std::printf(" %d it, %.1f ms, Δw %.0e |", summary.iterations, summary.wall_time_seconds * 1e3,
                  std::abs(w - w_newton[k]));
    }
    std::printf("\n");
    std::fflush(stdout);
  }
}
