// Generalized-alpha with huge steps, every formulation (label `stress`,
// docs/stress-matrix.md). generalized_alpha_test covers gerstmayr_irschik at 5 000 times the
// explicit limit; here every (formulation, rule) of AvailableFormulations() goes further, to
// steps longer than the lowest period, where only the method's stability and its spectral
// radius at infinity are left to check, against closed forms: the linear static deflection
// that a dissipative run must settle to, and the energy a non-dissipative run must keep.

#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include <ancf/element/beam_element.h>
#include <ancf/model/model.h>

#include "assembly/force_assembler.h"
#include "assembly/mass_matrix.h"
#include "stress_support.h"
#include "test_scene.h"

namespace ancf {

using testing::BuildModel;
using testing::FixedStepOptions;
using testing::TestScene;
namespace {

using testing::Name;

// A clamped cantilever, L = 1, 16 elements, EA = 1e9, EI = 1, rhoA = 1 (EA L^2/EI = 1e9:
// highest frequency ~1e6 rad/s, explicit limit ~2e-6 s; lowest period 2 pi / 3.516 = 1.787 s),
// released at rest under gravity g.
TestScene SlenderCantilever(const std::pair<std::string, std::string>& formulation, double g) {
  TestScene scene;
  BeamSpec beam;
  beam.name = "slender";
  beam.length = 1;
  beam.elements = 16;
  beam.section.EA = 1e9;
  beam.section.EI = 1;
  beam.section.rhoA = 1;
  beam.section.formulation = formulation.first;
  beam.section.quadrature = formulation.second;
  beam.path = "beams[0]";
  scene.beams.push_back(beam);
  SupportSpec clamp;
  clamp.node = {0, 0, "supports[0]"};
  scene.supports.push_back(clamp);
  LoadSpec gravity;
  gravity.type = LoadSpec::Type::kGravity;
  gravity.value = Eigen::Vector2d(0, g);
  scene.loads.push_back(gravity);
  return scene;
}

struct RunResult {
  DynamicSummary summary;
  double tip_y = NAN;       // at the end
  double lowest_tip = 0;    // over the run
  double energy_drift = 0;  // max |E - E0|, E = kinetic + strain - work of gravity
  bool finite = true;
};

RunResult Release(const TestScene& scene, double end_time, double h, double rho) {
  const Model model = BuildModel(scene);
  const ForceAssembler system(model);
  const SparseMatrix M = AssembleMassMatrix(model);
  const int tip = model.RawIndex(0, scene.beams[0].elements, kY);
  DynamicOptions options = FixedStepOptions();
  options.end_time = end_time;
  options.time_step = h;
  options.rho_infinity = rho;
  RunResult run;
  double E0 = NAN;
  run.summary = testing::RunGeneralizedAlpha(model, options, [&](const DynamicState& s) {
    run.finite = run.finite && s.q.allFinite() && s.v.allFinite() && s.qdd.allFinite();
    run.tip_y = model.Expand(s.q, 1.0)(tip);
    run.lowest_tip = std::min(run.lowest_tip, run.tip_y);
    const double E = 0.5 * s.v.dot(M * s.v) + system.TotalPotential(s.q, 1.0, model.reference());
    if (std::isnan(E0)) E0 = E;
    run.energy_drift = std::max(run.energy_drift, std::abs(E - E0));
  });
  return run;
}

// Linear Euler-Bernoulli tip deflection under a uniform load q: q L^4 / (8 EI). Cubic
// Hermite elements with consistent loads give it exactly at the nodes; at g = -1e-2 the
// deflection is 1.25e-3 L, so geometric nonlinearity changes it by ~(w/L)^2 ~ 2e-6 relative
// and the axial effect by ~1e-9.
constexpr double kG = -1e-2;
constexpr double kStaticTip = kG * 1.0 / 8.0;

// Steps of 10 s (5.6 lowest periods, 5e6 times the explicit limit), 10 of them, with
// numerical dissipation: every mode sits far past omega h = 1 where the spectral radius is
// rho_inf, so the released vibration decays by ~rho_inf per step and the tip settles at the
// static deflection: within 1e-4 relative for rho_inf = 0, 2e-3 for 0.5 (0.5^10 = 1e-3 of
// the initial amplitude, plus the radius at omega h = 35 being slightly above rho_inf).
TEST(StressDynamic, StepsLongerThanTheLowestPeriodSettleToStatics) {
  for (const auto& formulation : AvailableFormulations()) {
    for (double rho : {0.0, 0.5}) {
      const RunResult run = Release(SlenderCantilever(formulation, kG), 100.0, 10.0, rho);
      std::printf(
          "%-28s rho_inf %.1f h = 10: %s, %d steps (%d rejected), %d iterations, tip %.9f (static %.9f, rel %.1e)\n",
          Name(formulation).c_str(), rho, StatusName(run.summary.status), run.summary.steps, run.summary.rejected_steps,
          run.summary.iterations, run.tip_y, kStaticTip, std::abs(run.tip_y / kStaticTip - 1));
      ASSERT_TRUE(run.summary.usable()) << Name(formulation) << ": " << run.summary.message;
      EXPECT_TRUE(run.finite);
      EXPECT_NEAR(run.tip_y / kStaticTip, 1.0, rho == 0 ? 1e-4 : 2e-3) << Name(formulation) << " rho " << rho;
    }
  }
}

// The same huge steps (over 40 s) without dissipation (rho_inf = 1: the trapezoidal rule), which
// conserves the energy of a linear system exactly at any step. Two consequences, checked:
//  - the total energy stays at its initial value, to 1e-3 of the work W that gravity does
//    down to the static state (measured 1.9e-5 .. 4.2e-5: the 1.25e-3 L deflection is only
//    nearly linear);
//  - the tip stays within the energy bound: with y = q - q_static, y^T K y <= W, and by
//    Cauchy-Schwarz in the K-norm |w_tip - w_static| <= sqrt(W c), c = L^3/(3 EI) the tip
//    compliance; here 2.033 x the static deflection (measured 2.026 .. 2.028: the suddenly
//    applied load's amplification, above 2 because the modes' contributions have mixed signs).
// Newton does not converge at h = 10 without dissipation: the step is cut and regrown, and
// the run takes 433 .. 954 steps (docs/stress-matrix.md).
TEST(StressDynamic, StepsLongerThanTheLowestPeriodKeepTheEnergy) {
  for (const auto& formulation : AvailableFormulations()) {
    const TestScene scene = SlenderCantilever(formulation, kG);
    const RunResult run = Release(scene, 40.0, 10.0, 1.0);
    // W = q times the area under the static shape w(x) = q x^2 (6L^2 - 4Lx + x^2)/(24 EI),
    // whose integral is q L^5/(20 EI) = (2/5) L w_tip.
    const double work = std::abs(kG) * 0.4 * std::abs(kStaticTip);
    const double bound = std::abs(kStaticTip) + std::sqrt(work / 3.0);
    std::printf(
        "%-28s rho_inf 1.0 h = 10: %s, %d steps (%d rejected), energy drift %.2e of W = %.2e, lowest tip %.4f x static "
        "(bound %.4f)\n",
        Name(formulation).c_str(), StatusName(run.summary.status), run.summary.steps, run.summary.rejected_steps,
        run.energy_drift, work, run.lowest_tip / kStaticTip, bound / std::abs(kStaticTip));
    ASSERT_TRUE(run.summary.usable()) << Name(formulation) << ": " << run.summary.message;
    EXPECT_TRUE(run.finite);
    EXPECT_LT(run.energy_drift, 1e-3 * work) << Name(formulation);
    EXPECT_LT(-run.lowest_tip, bound * (1 + 1e-3)) << Name(formulation);
  }
}

// Large deflection at 5 000 times the explicit limit (h = 1e-2 against 2e-3; gravity 100x
// that above, tip near 0.23 L at 1 s), every formulation, rho_inf 0 and 1: the tip at 1 s
// agrees with h = 2e-3 to 5e-3 of its value, the bound generalized_alpha_test sets for
// gerstmayr_irschik alone against h = 1e-3 (second order: the h = 2e-3 run's own error is
// 1/25 of the coarse one's; measured 9.9e-5 .. 1.5e-3, the larger with rho_inf = 0).
TEST(StressDynamic, LargeDeflectionCoarseStepsAgreeWithFine) {
  for (const auto& formulation : AvailableFormulations()) {
    for (double rho : {0.0, 1.0}) {
      const TestScene scene = SlenderCantilever(formulation, -1.0);
      const RunResult fine = Release(scene, 1.0, 2e-3, rho);
      const RunResult coarse = Release(scene, 1.0, 1e-2, rho);
      std::printf("%-28s rho_inf %.1f: tip at 1 s: h = 1e-2 %.6f, h = 2e-3 %.6f (rel %.1e)\n",
                  Name(formulation).c_str(), rho, coarse.tip_y, fine.tip_y, std::abs(coarse.tip_y / fine.tip_y - 1));
      ASSERT_TRUE(fine.summary.usable() && coarse.summary.usable()) << Name(formulation);
      EXPECT_TRUE(fine.finite && coarse.finite);
      EXPECT_LT(fine.tip_y, -0.05);  // it moved: the static tip is at -0.125 (linear)
      EXPECT_NEAR(coarse.tip_y, fine.tip_y, 5e-3 * std::abs(fine.tip_y)) << Name(formulation) << " rho " << rho;
    }
  }
}

}  // namespace
}  // namespace ancf
