// Generalized-alpha time integration on the dynamic reference problems of
// docs/reference-problems.md: D1 (flexible pendulum: energy) and D3 (free spinning
// beam: momentum).

#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include <ancf/io/dynamic_output.h>
#include <ancf/model/model.h>
#include <ancf/solvers/time_integration.h>

#include "assembly/force_assembler.h"
#include "assembly/mass_matrix.h"
#include "dynamics/dynamic_system.h"
#include "test_scene.h"

namespace ancf {

using testing::BuildModel;
using testing::FixedStepOptions;
using testing::TestScene;
namespace {

// D1: L = 1.2, EA = 1260, EI = 8.505e-3, rhoA = 5540 * 0.0018, pinned at one end, straight
// and horizontal at rest, gravity 9.81 down.
TestScene Pendulum(int elements) {
  TestScene scene;
  BeamSpec beam;
  beam.name = "pendulum";
  beam.length = 1.2;
  beam.elements = elements;
  beam.section.EA = 0.7e6 * 0.0018;
  beam.section.EI = 0.7e6 * 1.215e-8;
  beam.section.rhoA = 5540 * 0.0018;
  beam.section.formulation = "gerstmayr_irschik";
  beam.path = "beams[0]";
  scene.beams.push_back(beam);
  SupportSpec pin;
  pin.type = SupportSpec::Type::kPin;
  pin.node = {0, 0, "supports[0]"};
  scene.supports.push_back(pin);
  LoadSpec gravity;
  gravity.type = LoadSpec::Type::kGravity;
  gravity.value = Eigen::Vector2d(0, -9.81);
  scene.loads.push_back(gravity);
  return scene;
}

// Kinetic + strain + gravity energy; the potential is measured from the reference state.
double TotalEnergy(const Model& model, const ForceAssembler& system, const SparseMatrix& M, const DynamicState& s) {
  return 0.5 * s.v.dot(M * s.v) + system.TotalPotential(s.q, 1.0, model.reference());
}

// The total energy of the pendulum stays within 1e-3 of the largest kinetic energy over 1 s
// (h = 5e-4, 8 elements; measured 5.3e-5 with rho_inf = 1, no numerical dissipation, where
// the drift is the trapezoidal rule's error on nonlinear forces; 7.2e-5 with rho_inf = 0.6,
// whose dissipation acts on modes this step resolves only at second order).
TEST(GeneralizedAlpha, FlexiblePendulumConservesEnergy) {
  const Model model = BuildModel(Pendulum(8));
  const ForceAssembler system(model);
  const SparseMatrix M = AssembleMassMatrix(model);
  for (double rho : {1.0, 0.6}) {
    DynamicOptions options = FixedStepOptions();
    options.end_time = 1.0;
    options.time_step = 5e-4;
    options.rho_infinity = rho;
    double E0 = 0, drift = 0, largest_kinetic = 0;
    bool first = true;
    const DynamicSummary summary = Integrate(model, options, InitialMotion{}, [&](const DynamicState& s) {
      const double E = TotalEnergy(model, system, M, s);
      if (first) E0 = E;
      first = false;
      drift = std::max(drift, std::abs(E - E0));
      largest_kinetic = std::max(largest_kinetic, 0.5 * s.v.dot(M * s.v));
    });
    ASSERT_TRUE(summary.usable()) << summary.message;
    std::printf(
        "rho_inf %.1f: %d steps, %d iterations, energy drift %.3e of the largest kinetic energy %.4f, %.1f ms\n", rho,
        summary.steps, summary.iterations, drift / largest_kinetic, largest_kinetic, summary.wall_time_seconds * 1e3);
    EXPECT_GT(largest_kinetic, 10.0);  // it really swings: m g L/2 = 70 J available
    EXPECT_LT(drift / largest_kinetic, 1e-3) << "rho_inf " << rho;
  }
}

// Modified Newton (the default) keeps the factorized matrix across steps while it contracts
// fast; full Newton forms one every step. On D1 at h = 5e-4 both solve the same step
// equations to the tolerance (1e-10 of L per step), so their tips agree within the 2000
// steps' sum of it, 2.4e-7 m, far below the scheme's own error (~1e-4 m at this step;
// measured 2.4e-11 m). Modified Newton refreshes its matrix at least every 13 steps (its age
// limit) and when the contraction slows.
TEST(GeneralizedAlpha, ModifiedNewtonReusesTheMatrixAndAgreesWithFullNewton) {
  const Model model = BuildModel(Pendulum(8));
  const int tip = model.RawIndex(0, 8, 0);
  DynamicSummary summaries[2];
  std::vector<Eigen::Vector2d> tips[2];
  for (int modified = 0; modified < 2; ++modified) {
    DynamicOptions options = FixedStepOptions();
    options.end_time = 1.0;
    options.time_step = 5e-4;
    options.rho_infinity = 0.6;
    options.modified_newton = modified == 1;
    summaries[modified] = Integrate(model, options, InitialMotion{}, [&](const DynamicState& s) {
      tips[modified].push_back(model.Expand(s.q, 1.0).segment<2>(tip));
    });
    ASSERT_TRUE(summaries[modified].usable()) << summaries[modified].message;
  }
  ASSERT_EQ(tips[0].size(), tips[1].size());
  double largest = 0;
  for (size_t k = 0; k < tips[0].size(); ++k) largest = std::max(largest, (tips[0][k] - tips[1][k]).norm());
  std::printf(
      "full Newton: %d iterations, %d factorizations, %.1f ms; modified: %d iterations, %d factorizations, "
      "%.1f ms; tips differ by %.2e m at most\n",
      summaries[0].iterations, summaries[0].factorizations, summaries[0].wall_time_seconds * 1e3,
      summaries[1].iterations, summaries[1].factorizations, summaries[1].wall_time_seconds * 1e3, largest);
  EXPECT_GE(summaries[0].factorizations, summaries[0].steps);
  EXPECT_LE(summaries[1].factorizations, summaries[1].steps / 10);
  EXPECT_LT(largest, summaries[1].steps * 1e-10 * 1.2);
}

// D3: a free beam spinning at omega about its midpoint, no loads. Linear momentum M v summed
// per direction is conserved to round-off by any Newmark-type update (the internal forces sum
// to zero); the energy stays bounded.
TEST(GeneralizedAlpha, FreeSpinningBeamConservesLinearMomentum) {
  const TestScene scene = testing::FreeSpinner();
  const Model model = BuildModel(scene);
  const ForceAssembler system(model);
  const SparseMatrix M = AssembleMassMatrix(model);
  const Eigen::VectorXd v0 = InitialVelocities(model, scene.initial);
  Eigen::VectorXd ones_x = Eigen::VectorXd::Zero(model.num_dofs()), ones_y = ones_x;
  for (int d = 0; d < model.num_dofs(); ++d) {
    if (model.DofRaw(d) % 4 == 0) ones_x(d) = 1;
    if (model.DofRaw(d) % 4 == 1) ones_y(d) = 1;
  }
  DynamicOptions options = FixedStepOptions();
  options.end_time = 2.0;  // about two turns
  options.time_step = 1e-3;
  options.rho_infinity = 0.9;
  Eigen::Vector2d p0;
  double E0 = 0, momentum_error = 0, energy_drift = 0;
  bool first = true;
  const DynamicSummary summary = Integrate(model, options, scene.initial, [&](const DynamicState& s) {
    const Eigen::VectorXd Mv = M * s.v;
    const Eigen::Vector2d p(ones_x.dot(Mv), ones_y.dot(Mv));
    const double E = 0.5 * s.v.dot(Mv) + system.StrainEnergy(s.q, 1.0);
    if (first) {
      p0 = p;
      E0 = E;
      first = false;
    }
    momentum_error = std::max(momentum_error, (p - p0).norm());
    energy_drift = std::max(energy_drift, std::abs(E - E0) / E0);
  });
  ASSERT_TRUE(summary.usable()) << summary.message;
  std::printf("spin: momentum (%.3f, %.3f), error %.2e; energy drift %.2e\n", p0.x(), p0.y(), momentum_error,
              energy_drift);
  EXPECT_NEAR(p0.x(), 0.3, 1e-12);  // total mass 1
  EXPECT_NEAR(p0.y(), -0.2, 1e-12);
  EXPECT_LT(momentum_error, 1e-11);
  EXPECT_LT(energy_drift, 1e-2);
}

// Generalized-alpha is second order for every rho_inf: the D1 tip position at t = 0.5
// converges like h^2 under step halving (self-convergence: differences between successive
// halvings shrink by 4). Steps of 4e-3 to 1e-3 are still pre-asymptotic (ratios 4-8); from
// 5e-4 to 1.25e-4 the ratio is measured 4.2 (rho_inf = 1) and 4.4 (0.5). A mistake in
// alpha_m, alpha_f, gamma or beta drops it to first order (ratio 2).
TEST(GeneralizedAlpha, SecondOrderInTime) {
  TestScene scene = Pendulum(4);
  const Model model = BuildModel(scene);
  const int tip = model.RawIndex(0, 4, kX);
  for (double rho : {1.0, 0.5}) {
    Eigen::Vector2d tips[6];
    for (int k = 0; k < 6; ++k) {
      DynamicOptions options = FixedStepOptions();
      options.end_time = 0.5;
      options.time_step = 4e-3 / (1 << k);
      options.rho_infinity = rho;
      Eigen::VectorXd q;
      const DynamicSummary summary = Integrate(model, options, scene.initial, [&](const DynamicState& s) { q = s.q; });
      ASSERT_TRUE(summary.usable()) << summary.message;
      tips[k] = model.Expand(q, 1.0).segment<2>(tip);
    }
    double d[5];
    for (int k = 0; k < 5; ++k) d[k] = (tips[k] - tips[k + 1]).norm();
    std::printf("rho_inf %.1f: successive differences %.2e %.2e %.2e %.2e %.2e\n", rho, d[0], d[1], d[2], d[3], d[4]);
    EXPECT_GT(d[3] / d[4], 3.5) << "rho_inf " << rho;
    EXPECT_LT(d[3] / d[4], 5.0) << "rho_inf " << rho;
  }
}

// Stiff: a slender cantilever (EA L^2/EI = 1e9, 16 elements; highest frequency ~1e6 rad/s, so
// an explicit scheme would need h < 2e-6) released under gravity, integrated with h = 1e-2
// (5 000 times that limit). Every rho_inf from 0 to 1 converges, and the tip at t = 1 s, set by
// the resolved bending modes (first period 1.8 s), agrees with h = 1e-3 to 5e-3 of its
// deflection: the difference is the coarse run's O(h^2) error, measured 5.6e-4 relative at
// rho_inf = 1 and 1.7e-3 at rho_inf = 0, whose dissipation reaches furthest down the spectrum.
TEST(GeneralizedAlpha, HugeStepsOnASlenderBeam) {
  TestScene scene = testing::Cantilever(16, 1e9, 1, 1);
  LoadSpec gravity;
  gravity.type = LoadSpec::Type::kGravity;
  gravity.value = Eigen::Vector2d(0, -1.0);  // static tip deflection q L^4/(8 EI) = 0.125
  scene.loads.push_back(gravity);
  const Model model = BuildModel(scene);
  const int tip = model.RawIndex(0, 16, kY);
  auto TipAtOneSecond = [&](double h, double rho) {
    DynamicOptions options = FixedStepOptions();
    options.end_time = 1.0;
    options.time_step = h;
    options.rho_infinity = rho;
    Eigen::VectorXd q;
    const DynamicSummary summary = Integrate(model, options, scene.initial, [&](const DynamicState& s) { q = s.q; });
    EXPECT_TRUE(summary.usable()) << summary.message;
    return model.Expand(q, 1.0)(tip);
  };
  for (double rho : {0.0, 0.5, 1.0}) {
    const double coarse = TipAtOneSecond(1e-2, rho), fine = TipAtOneSecond(1e-3, rho);
    std::printf("rho_inf %.1f: tip y at 1 s: h = 1e-2 %.6f, h = 1e-3 %.6f\n", rho, coarse, fine);
    EXPECT_NEAR(coarse, fine, 5e-3 * std::abs(fine)) << "rho_inf " << rho;
  }
}

// A moment at the free end of a pinned beam spins it up through more than two turns (EA and
// EI raised from D1 so that the centrifugal stretch stays small: rho A omega^2 L^2 / 2 =
// 1.4e3 against EA = 1e6): the energy balance T + U - W, W the moment's work summed step by
// step so the winding does not wrap, holds to the bound of the pendulum test (measured 9.1e-5).
TEST(GeneralizedAlpha, MomentSpinUpBalancesEnergyOverTurns) {
  TestScene scene = Pendulum(8);
  scene.beams[0].section.EA = 1e6;
  scene.beams[0].section.EI = 100;
  scene.loads.clear();
  LoadSpec moment;
  moment.type = LoadSpec::Type::kMoment;
  moment.node = {0, 8, "loads[0]"};
  moment.moment = 40.0;
  scene.loads.push_back(moment);
  scene.dynamic.end_time = 2.0;
  scene.dynamic.time_step = 5e-4;
  const Model model = BuildModel(scene);
  DynamicRecorder recorder(model, scene.output);
  double turned = 0;
  Eigen::Vector2d s_previous(1, 0);
  const int tip = model.RawIndex(0, 8, kSlopeX);
  const DynamicSummary summary = Integrate(model, scene.dynamic, scene.initial, [&](const DynamicState& s) {
    recorder.Observe(s);
    const Eigen::Vector2d slope = model.Expand(s.q, 1.0).segment<2>(tip);
    turned += TurnAngle(s_previous, slope);
    s_previous = slope;
  });
  ASSERT_TRUE(summary.usable()) << summary.message;
  std::printf("spin-up: %.2f turns, energy drift %.2e\n", turned / (2 * M_PI), summary.energy_drift);
  EXPECT_GT(turned, 2 * 2 * M_PI);  // more than two turns
  EXPECT_LT(summary.energy_drift, 1e-3);
}

}  // namespace
}  // namespace ancf
