// The midpoint rule and the explicit schemes against the generalized-alpha baseline and
// conservation laws (D1, D3 of docs/reference-problems.md), their refusals on stiff
// or constrained scenes, and strain-rate damping against its closed-form decay rate.

#include "solvers/integrators.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <ancf/input_error.h>
#include <ancf/io/dynamic_output.h>
#include <ancf/io/scene_reader.h>
#include <ancf/model/model.h>
#include <ancf/solvers/time_integration.h>

#include "dynamics/dynamic_system.h"
#include "scene_files.h"

namespace ancf {

using testing::BuildModel;
using testing::FixedStepOptions;
using testing::TestScene;
namespace {

using testing::SceneFile;

// D3: a free beam spinning at 6 rad/s about its midpoint and drifting.
TestScene FreeSpinner() {
  TestScene scene = testing::FreeSpinner();
  scene.dynamic.end_time = 2.0;
  scene.dynamic.time_step = 1e-3;
  return scene;
}

struct Drifts {
  double linear = 0, angular = 0, energy = 0, angular_scale = 0;
};

Drifts Conservation(const TestScene& scene) {
  const Model model = BuildModel(scene);
  const DynamicSystem system(model, scene.dynamic.damping);
  DynamicRecorder recorder(model, scene.output);
  const DynamicSummary summary =
      IntegrateSystem(system, scene.dynamic, model.ReferenceDofs(), InitialVelocities(model, scene.initial),
                      [&](const DynamicState& s) { recorder.Observe(s); });
  EXPECT_TRUE(summary.usable()) << summary.message;
  Drifts d;
  const Eigen::Vector2d momentum(summary.linear_momentum_drift, summary.angular_momentum_drift);
  d.linear = momentum(0);
  d.angular = momentum(1);
  d.energy = summary.energy_drift;
  d.angular_scale = std::abs(recorder.rows()[0][recorder.Column("angular_momentum")]);
  return d;
}

// Linear momentum is conserved to round-off by every scheme (the internal forces sum to
// zero). Angular momentum, a quadratic invariant, is conserved by the midpoint rule only, to
// the accuracy its step equations are solved to: round-off with a fresh matrix every step,
// the Newton tolerance with modified Newton. Generalized-alpha and RK4 drift.
TEST(Integrators, MidpointConservesAngularMomentumExactly) {
  for (auto integrator : {DynamicOptions::Integrator::kMidpoint, DynamicOptions::Integrator::kGeneralizedAlpha,
                          DynamicOptions::Integrator::kRk4}) {
    for (bool modified_newton : {false, true}) {
      if (integrator == DynamicOptions::Integrator::kRk4 && modified_newton) continue;
      TestScene scene = FreeSpinner();
      scene.dynamic.integrator = integrator;
      scene.dynamic.modified_newton = modified_newton;
      if (integrator == DynamicOptions::Integrator::kRk4) scene.dynamic.time_step = 2e-4;  // its stability limit ~7e-4
      const Drifts d = Conservation(scene);
      std::printf("integrator %d, modified Newton %d: linear momentum drift %.1e, angular %.1e of %.3f, energy %.1e\n",
                  static_cast<int>(integrator), modified_newton, d.linear, d.angular, d.angular_scale, d.energy);
      // Round-off only: the midpoint's step solve is scaled by s = h^2/4, so its round-off
      // enters the momentum amplified by 1/s (measured 7.6e-13 over 2000 steps; 2e-15 for
      // generalized-alpha and RK4; 9e-13 with modified Newton).
      EXPECT_LT(d.linear, 1e-11);
      if (integrator == DynamicOptions::Integrator::kMidpoint) {
        // Round-off also with modified Newton, whose accepted iterates leave an error of
        // 1e-16 of the size a step: measured 3.7e-13 (full Newton), 2.7e-13 (modified) of 0.5.
        EXPECT_LT(d.angular, 2e-12 * d.angular_scale);
        EXPECT_LT(d.energy, 1e-3);  // symplectic: bounded, not conserved
      } else if (integrator == DynamicOptions::Integrator::kGeneralizedAlpha) {
        EXPECT_GT(d.angular, 1e-7 * d.angular_scale);  // measured 9e-6 of 0.5: the contrast
      }  // RK4 at this small step drifts by its h^4 error only (measured 2.6e-13)
    }
  }
}

// D1 at t = 1 with RK4, Dormand-Prince and the midpoint rule agrees with generalized-alpha
// at a fine step: every scheme converges to the same motion.
TEST(Integrators, AllSchemesAgreeOnTheFlexiblePendulum) {
  auto tip = [](DynamicOptions::Integrator integrator, double h) {
    TestScene scene = SceneFile("d1_flexible_pendulum.json");
    scene.beams[0].elements = 4;
    scene.dynamic.integrator = integrator;
    if (integrator != DynamicOptions::Integrator::kDopri5)
      scene.dynamic.step_control = DynamicOptions::StepControl::kFixed;
    scene.dynamic.time_step = h;
    scene.dynamic.relative_tolerance = 1e-9;
    scene.dynamic.absolute_tolerance = 1e-11;
    const Model model = BuildModel(scene);
    Eigen::VectorXd q;
    DynamicSummary summary = Integrate(model, scene.dynamic, scene.initial, [&](const DynamicState& s) { q = s.q; });
    EXPECT_TRUE(summary.usable()) << summary.message;
    std::printf("integrator %d, h %.1e: %d steps, %d rejected, %ld force evaluations, %.1f ms\n",
                static_cast<int>(integrator), h, summary.steps, summary.rejected_steps, summary.force_evaluations,
                summary.wall_time_seconds * 1e3);
    return Eigen::Vector2d(model.Expand(q, 1.0).segment<2>(model.RawIndex(0, 4, 0)));
  };
  const Eigen::Vector2d reference = tip(DynamicOptions::Integrator::kDopri5, 1e-4);
  const Eigen::Vector2d rk4 = tip(DynamicOptions::Integrator::kRk4, 2.5e-4);
  const Eigen::Vector2d alpha = tip(DynamicOptions::Integrator::kGeneralizedAlpha, 1e-4);
  const Eigen::Vector2d midpoint = tip(DynamicOptions::Integrator::kMidpoint, 1e-4);
  std::printf("tip at 1 s: dopri5 (%.8f, %.8f); rk4 off %.1e, generalized-alpha %.1e, midpoint %.1e\n", reference.x(),
              reference.y(), (rk4 - reference).norm(), (alpha - reference).norm(), (midpoint - reference).norm());
  EXPECT_LT((rk4 - reference).norm(), 1e-6);    // fourth order at h omega_max ~ 0.3
  EXPECT_LT((alpha - reference).norm(), 1e-3);  // second order
  EXPECT_LT((midpoint - reference).norm(), 1e-3);
}

// An explicit scheme refuses what it cannot do, naming the field: a step beyond its
// stability limit on a slender beam, a run that would need more than max_steps, and a
// scene with multiplier constraints.
TEST(Integrators, ExplicitSchemesRefuseStiffOrConstrainedScenes) {
  TestScene scene = SceneFile("d1_flexible_pendulum.json");
  scene.beams[0].section.EA = 1e9 * scene.beams[0].section.EI / (1.2 * 1.2);  // EA L^2 / EI = 1e9
  scene.dynamic.integrator = DynamicOptions::Integrator::kRk4;
  const Model model = BuildModel(scene);
  auto refusal = [&](const Model& m, const DynamicOptions& options) -> std::string {
    try {
      Integrate(m, options, InitialMotion{}, [](const DynamicState&) {});
    } catch (const InputError& error) {
      return error.what();
    }
    return "";
  };
  const std::string rk4 = refusal(model, scene.dynamic);
  EXPECT_NE(rk4.find("analysis.time_step: rk4 is unstable at this step"), std::string::npos) << rk4;
  DynamicOptions dopri = scene.dynamic;
  dopri.integrator = DynamicOptions::Integrator::kDopri5;
  dopri.step_control = DynamicOptions::StepControl::kAutomatic;
  dopri.max_steps = 10000;
  const std::string adaptive = refusal(model, dopri);
  EXPECT_NE(adaptive.find("analysis.max_steps: dopri5 would need"), std::string::npos) << adaptive;

  const TestScene crank = SceneFile("slider_crank_flexible_rod.json");
  const Model crank_model = BuildModel(crank);
  DynamicOptions explicit_options = crank.dynamic;
  explicit_options.integrator = DynamicOptions::Integrator::kRk4;
  const std::string constrained = refusal(crank_model, explicit_options);
  EXPECT_EQ(constrained.rfind("joints[0]: needs multipliers", 0), 0u) << constrained;
}

// Strain-rate (Kelvin-Voigt) damping: a cantilever's first mode decays at the rate
// zeta omega_1 with zeta = eta omega_1 / 2, and the energy balance including the dissipated
// energy closes. The tip is set swinging by gravity switched on at t = 0.
TEST(Damping, StrainRateDampingDecaysTheFirstModeAtItsClosedFormRate) {
  TestScene scene = SceneFile("d1_flexible_pendulum.json");
  BeamSpec& beam = scene.beams[0];
  beam.section.EA = 1e7;
  beam.section.EI = 100;
  beam.section.rhoA = 1;
  scene.supports[0].type = SupportSpec::Type::kClamp;
  scene.loads[0].value = Eigen::Vector2d(0, -1);  // 1.2 % tip deflection: linear range
  const double omega = 1.87510406871 * 1.87510406871 * std::sqrt(100 / (1.2 * 1.2 * 1.2 * 1.2));
  const double eta = 2 * 0.02 / omega;  // zeta = 2 % in mode 1
  scene.dynamic.damping.strain_rate = eta;
  scene.dynamic.rho_infinity = 1.0;
  scene.dynamic.time_step = 2e-4;
  scene.dynamic.end_time = 6 * 2 * M_PI / omega;
  const Model model = BuildModel(scene);
  const DynamicSystem system(model, scene.dynamic.damping);
  DynamicRecorder recorder(model, scene.output);
  const int tip = model.RawIndex(0, 8, kY);
  std::vector<std::pair<double, double>> peaks;  // (t, deflection) at the downward extremes
  double previous = 0, before = 0, previous_t = 0;
  const DynamicSummary summary = IntegrateSystem(system, scene.dynamic, model.ReferenceDofs(),
                                                 InitialVelocities(model, scene.initial), [&](const DynamicState& s) {
                                                   recorder.Observe(s);
                                                   const double y = model.Expand(s.q, 1.0)(tip);
                                                   if (previous < before && previous < y)
                                                     peaks.emplace_back(previous_t, previous);
                                                   before = previous;
                                                   previous = y;
                                                   previous_t = s.t;
                                                 });
  ASSERT_TRUE(summary.usable()) << summary.message;
  ASSERT_GE(peaks.size(), 5u);
  // Static deflection P L^3 / 3EI with P the beam's weight as a distributed load q L: q L^4 / 8EI.
  const double rest = -1.2 * 1.2 * 1.2 * 1.2 / (8 * 100);
  const double decay =
      std::log((peaks[1].second - rest) / (peaks[4].second - rest)) / (peaks[4].first - peaks[1].first);
  std::printf("damping: decay rate %.4f 1/s, closed form zeta omega_1 = %.4f 1/s; energy balance %.1e\n", decay,
              0.02 * omega, summary.energy_drift);
  EXPECT_NEAR(decay / (0.02 * omega), 1.0, 0.03);  // higher modes and the discrete mesh: a few %
  EXPECT_LT(summary.energy_drift, 1e-3);
  const int dissipated = recorder.Column("dissipated");
  EXPECT_GT(recorder.rows().back()[dissipated], 0.0);
}

// The default stopping rule leaves each step within 1e-12 of the fully converged run
// (tolerance 1e-14, where both runs still take the same 200 steps; 1e-15 is at round-off):
// a tip force EI/L^2 applied at t = 0 to a cantilever at rest (16 elements, EA L^2/EI = 1e4,
// rho A = 1, h = 1e-3). Measured over 1 s before the rule held the error a reused matrix
// leaves: 7.5e-12 (generalized-alpha) and 1.0e-10 (midpoint); now 3e-14 and 3e-13. The
// last digits come from passes with the matrix kept (forces only: 1183 iterations against
// 945 for midpoint), so the default needs no more factorizations than the tight run; with
// full Newton both runs iterate alike until the default stops, so it needs no more of either.
TEST(StoppingRule, StepLoadMatchesTightRun) {
  TestScene scene = testing::Cantilever(16, 1e4, 1, 1);
  LoadSpec force;
  force.type = LoadSpec::Type::kForce;
  force.node = {0, 16, "loads[0]"};
  force.value = Eigen::Vector2d(0, -1);
  scene.loads.push_back(force);
  const Model model = BuildModel(scene);
  const Eigen::VectorXd scale = model.StepScale();
  for (const auto integrator : {DynamicOptions::Integrator::kGeneralizedAlpha, DynamicOptions::Integrator::kMidpoint})
    for (const bool modified : {true, false}) {
      DynamicOptions options = FixedStepOptions();
      options.integrator = integrator;
      options.modified_newton = modified;
      options.time_step = 1e-3;
      options.end_time = 0.2;
      DynamicOptions tight = options;
      tight.tolerance = 1e-14;
      std::vector<Eigen::VectorXd> path, converged_path;
      const DynamicSummary by_default =
          Integrate(model, options, InitialMotion{}, [&](const DynamicState& s) { path.push_back(s.q); });
      const DynamicSummary converged =
          Integrate(model, tight, InitialMotion{}, [&](const DynamicState& s) { converged_path.push_back(s.q); });
      const std::string name = std::string(IntegratorName(integrator)) + (modified ? "" : ", full Newton");
      ASSERT_TRUE(by_default.usable()) << name << ": " << by_default.message;
      ASSERT_TRUE(converged.usable()) << name << ": " << converged.message;
      ASSERT_EQ(by_default.rejected_steps + converged.rejected_steps, 0) << name;
      ASSERT_EQ(path.size(), converged_path.size()) << name;
      double worst = 0;
      for (size_t k = 0; k < path.size(); ++k) {
        worst = std::max(worst, (path[k] - converged_path[k]).cwiseQuotient(scale).lpNorm<Eigen::Infinity>());
      }
      EXPECT_LE(worst, 1e-12) << name;
      EXPECT_LE(by_default.factorizations, converged.factorizations) << name;
      if (!modified) {
        EXPECT_LE(by_default.iterations, converged.iterations) << name;
      }
      std::printf(
          "%s: default %.1e from the converged run; %d iterations, %d factorizations (tolerance 1e-14: %d, %d)\n",
          name.c_str(), worst, by_default.iterations, by_default.factorizations, converged.iterations,
          converged.factorizations);
    }
}

// The peer's self-weight cantilever (benchmarks/peer_scenes.py) at 128 elements, released
// from straight: modified Newton's corrections reach a round-off floor near 6e-15 of the
// size, above the 1e-16 that the error-left bound asks, so a step ends on the round-off rule
// (a correction breaking the step's contraction tenfold, 1e-3 of the tolerance or less)
// rather than with a fresh matrix. The path must stay within round-off of full Newton at
// tolerance 1e-14, and matrices come from the age limit (2000 / 13 = 154) and slow
// contraction only: 165 measured, against 297 when a fresh matrix ended such steps.
TEST(StoppingRule, RoundOffFloorMatchesTightFullNewton) {
  TestScene scene = testing::Cantilever(128, 1e6, 1e6 / 1200, 78);
  scene.beams[0].length = 2;
  scene.beams[0].section.quadrature = "gauss_5_3";
  LoadSpec gravity;
  gravity.type = LoadSpec::Type::kGravity;
  gravity.value = Eigen::Vector2d(0, -9.81);
  gravity.path = "loads[0]";
  scene.loads.push_back(gravity);
  const Model model = BuildModel(scene);
  DynamicOptions options = FixedStepOptions();
  options.rho_infinity = 0.9;
  options.time_step = 1e-4;
  options.end_time = 0.2;
  DynamicOptions tight = options;
  tight.modified_newton = false;
  tight.tolerance = 1e-14;
  std::vector<Eigen::VectorXd> path, converged_path;
  const DynamicSummary by_default =
      Integrate(model, options, InitialMotion{}, [&](const DynamicState& s) { path.push_back(s.q); });
  const DynamicSummary converged =
      Integrate(model, tight, InitialMotion{}, [&](const DynamicState& s) { converged_path.push_back(s.q); });
  ASSERT_TRUE(by_default.usable()) << by_default.message;
  ASSERT_TRUE(converged.usable()) << converged.message;
  ASSERT_EQ(path.size(), converged_path.size());
  const Eigen::VectorXd scale = model.StepScale();
  double worst = 0;
  for (size_t k = 0; k < path.size(); ++k) {
    worst = std::max(worst, (path[k] - converged_path[k]).cwiseQuotient(scale).lpNorm<Eigen::Infinity>());
  }
  // Round-off carried along: 1.0e-12 measured (the slopes' fast modes, barely damped at
  // rho_inf = 0.9, keep each step's 6e-15), 1.1e-12 when a fresh matrix ended such steps.
  EXPECT_LE(worst, 2e-12);
  EXPECT_LE(by_default.factorizations, by_default.steps / 10);
  std::printf("default %.1e from full Newton at 1e-14; %d iterations, %d factorizations over %d steps\n", worst,
              by_default.iterations, by_default.factorizations, by_default.steps);
}

}  // namespace
}  // namespace ancf
