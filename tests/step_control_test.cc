// Error-controlled implicit integration and the energy-momentum scheme (docs/dynamics.md,
// "Step control" and "Energy-momentum"): the error follows the tolerance, the energy guard
// cuts steps whose energy jumps, and the energy-momentum scheme conserves the energy to the
// Newton tolerance and the momentum of a free beam to round-off, with or without steps of
// changing size, and dissipates only when asked. The long runs are long_run_test.cc's.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <ancf/input_error.h>
#include <ancf/model/model.h>
#include <ancf/solvers/time_integration.h>

#include "dynamics/dynamic_system.h"
#include "scene_files.h"
#include "solvers/integrators.h"
#include "test_scene.h"

namespace ancf {
namespace {

using testing::BuildModel;
using testing::SceneFile;
using testing::TestScene;
using Integrator = DynamicOptions::Integrator;
using StepControl = DynamicOptions::StepControl;

// D1 (the soft pendulum) on 4 elements to t = 1: its tip.
Eigen::Vector2d PendulumTip(const DynamicOptions& options, DynamicSummary* out = nullptr) {
  TestScene scene = SceneFile("d1_flexible_pendulum.json");
  scene.beams[0].elements = 4;
  const Model model = BuildModel(scene);
  Eigen::VectorXd q;
  const DynamicSummary summary = Integrate(model, options, scene.initial, [&](const DynamicState& s) { q = s.q; });
  EXPECT_TRUE(summary.usable()) << summary.message;
  if (out != nullptr) *out = summary;
  return model.Expand(q, 1.0).segment<2>(model.RawIndex(0, 4, 0));
}

DynamicOptions PendulumOptions(Integrator integrator, double rho = 1) {
  DynamicOptions options = SceneFile("d1_flexible_pendulum.json").dynamic;
  options.integrator = integrator;
  options.rho_infinity = integrator == Integrator::kGeneralizedAlpha ? rho : 1;
  return options;
}

// A second-order scheme under a local error bound tol has a global error ~ tol^(2/3): a
// decade of tolerance gains 10^(2/3) = 4.6 (measured 2.1 to 4.4; 1.8..10 allows for the
// controller's discreteness). The run at rho_inf = 0 has the largest lag of a,
// (alpha_m - alpha_f) h = -h: without rescaling a when h changes, its steps of changing size
// would be first order. At the default 1e-7 the tip is within 3e-5..6e-5 m after 1 s (local
// errors of 1e-7 over ~6 000 steps).
TEST(StepControl, ErrorFollowsTheTolerance) {
  DynamicOptions reference = PendulumOptions(Integrator::kDopri5);
  reference.relative_tolerance = 1e-11;
  reference.absolute_tolerance = 1e-13;
  const Eigen::Vector2d exact = PendulumTip(reference);
  struct Case {
    Integrator integrator;
    double rho;
  };
  for (const Case c :
       {Case{Integrator::kGeneralizedAlpha, 1}, Case{Integrator::kGeneralizedAlpha, 0.5},
        Case{Integrator::kGeneralizedAlpha, 0}, Case{Integrator::kMidpoint, 1}, Case{Integrator::kEnergyMomentum, 1}}) {
    std::vector<double> errors;
    for (const double tolerance : {1e-5, 1e-6, 1e-7}) {
      DynamicOptions options = PendulumOptions(c.integrator, c.rho);
      options.relative_tolerance = tolerance;
      DynamicSummary summary;
      errors.push_back((PendulumTip(options, &summary) - exact).norm());
      EXPECT_TRUE(summary.error_controlled);
      std::printf("%-18s rho %.1f tol %.0e: tip error %.2e m, %d steps (%d rejected), h %.1e..%.1e\n",
                  IntegratorName(c.integrator), c.rho, tolerance, errors.back(), summary.steps, summary.rejected_steps,
                  summary.smallest_step, summary.largest_step);
    }
    for (size_t k = 1; k < errors.size(); ++k) {
      EXPECT_GT(errors[k - 1] / errors[k], 1.8) << IntegratorName(c.integrator) << " rho " << c.rho;
      EXPECT_LT(errors[k - 1] / errors[k], 10.0) << IntegratorName(c.integrator) << " rho " << c.rho;
    }
    EXPECT_LT(errors.back(), 1e-4) << IntegratorName(c.integrator);  // the pendulum swings ~1 m
  }
}

// A fixed step stays fixed and says so; error control says so too.
TEST(StepControl, FixedStepsStayFixed) {
  DynamicOptions options = PendulumOptions(Integrator::kGeneralizedAlpha, 0.8);
  options.step_control = StepControl::kFixed;
  DynamicSummary summary;
  PendulumTip(options, &summary);
  EXPECT_FALSE(summary.error_controlled);
  EXPECT_EQ(summary.steps, 2000);  // 1 s / 5e-4
  // The last step lands on end_time: within its rounding of the step.
  EXPECT_NEAR(summary.smallest_step, options.time_step, 1e-15);
  EXPECT_NEAR(summary.largest_step, options.time_step, 1e-15);
  options.step_control = StepControl::kAutomatic;
  PendulumTip(options, &summary);
  EXPECT_TRUE(summary.error_controlled);
  EXPECT_LT(summary.smallest_step, summary.largest_step);
}

// At a loose tolerance the error estimate accepts steps through the pendulum's whips that
// its energy balance does not: the guard cuts them (measured: 228 over 30 s with
// generalized-alpha at rtol = atol = 1e-3), and the run goes on.
TEST(StepControl, EnergyGuardCutsStepsTheErrorEstimateLetsThrough) {
  TestScene scene = SceneFile("d1_flexible_pendulum.json");
  scene.dynamic.end_time = 10;
  scene.dynamic.relative_tolerance = 1e-3;
  scene.dynamic.absolute_tolerance = 1e-3;
  scene.dynamic.output_interval = 0.01;
  const Model model = BuildModel(scene);
  const DynamicSummary summary = Integrate(model, scene.dynamic, scene.initial);
  ASSERT_TRUE(summary.usable()) << summary.message;
  std::printf("rtol 1e-3: %d steps, %d rejected, %d for an energy jump, energy drift %.1e\n", summary.steps,
              summary.rejected_steps, summary.energy_rejected_steps, summary.energy_drift);
  EXPECT_GT(summary.energy_rejected_steps, 0);
  EXPECT_LE(summary.energy_rejected_steps, summary.rejected_steps);
}

// D3 with a bending kick: a free beam spinning at 6 rad/s and drifting, its middle node
// kicked sideways, so that it vibrates in every mode while it turns.
struct FreeBeam {
  Model model;
  Eigen::VectorXd v0;
};

FreeBeam KickedSpinner() {
  const TestScene scene = testing::FreeSpinner();
  FreeBeam out{BuildModel(scene), Eigen::VectorXd()};
  out.v0 = InitialVelocities(out.model, scene.initial);
  out.v0(out.model.RawIndex(0, 4, 1)) += 2.0;  // no supports: raw coordinates are the dofs
  return out;
}

struct Conservation {
  DynamicSummary summary;
  double energy = 0, linear = 0, angular = 0;  // largest deviations over the samples
  double energy_scale = 0, angular_scale = 0;
  bool energy_never_rose = true;
};

Conservation Integrated(const FreeBeam& beam, const DynamicOptions& options) {
  const DynamicSystem system(beam.model, options.damping);
  Conservation c;
  bool first = true;
  EnergySample e0, last;
  c.summary = IntegrateSystem(system, options, beam.model.ReferenceDofs(), beam.v0, [&](const DynamicState& s) {
    if (!s.sampled) return;
    const EnergySample& e = s.energy;
    if (first) e0 = e, last = e, first = false;
    c.energy = std::max(c.energy, std::abs(e.total - e0.total));
    c.linear = std::max(c.linear, (e.momentum.head<2>() - e0.momentum.head<2>()).norm());
    c.angular = std::max(c.angular, std::abs(e.momentum(2) - e0.momentum(2)));
    c.energy_scale = std::max({c.energy_scale, e.kinetic, e.strain});
    c.energy_never_rose = c.energy_never_rose && e.total <= last.total + 1e-10 * c.energy_scale;
    last = e;
  });
  EXPECT_TRUE(c.summary.usable()) << c.summary.message;
  c.angular_scale = std::abs(e0.momentum(2));
  return c;
}

// The energy-momentum scheme conserves the energy to the Newton tolerance (the step test
// 1e-10 of the size), where the midpoint rule's is off by its error, and the momentum to
// round-off, at fixed steps and under error control (steps of changing size: the scheme has
// no state but q and v). The velocities are differences of positions over h, so each step's
// momentum carries a rounding of ~eps |q| m / h: 3e-16 per step at h = 1e-3 (measured 2.7e-16,
// 2 000 steps: bound 1e-11), 6e-15 under error control, whose ~150 000 steps of ~1e-5 follow
// the kick's axial vibration (measured 9e-10: bound 1e-8).
TEST(EnergyMomentum, ConservesEnergyAndMomentumOfAKickedFreeBeam) {
  const FreeBeam beam = KickedSpinner();
  for (const StepControl control : {StepControl::kFixed, StepControl::kError}) {
    DynamicOptions options;
    options.step_control = control;
    options.end_time = 2;
    options.time_step = 1e-3;
    options.integrator = Integrator::kEnergyMomentum;
    const Conservation em = Integrated(beam, options);
    options.integrator = Integrator::kMidpoint;
    const Conservation midpoint = Integrated(beam, options);
    std::printf("%s: energy-momentum energy %.1e, linear %.1e, angular %.1e of %.2f (%d steps); midpoint energy %.1e\n",
                control == StepControl::kFixed ? "fixed" : "error", em.energy / em.energy_scale, em.linear,
                em.angular / em.angular_scale, em.angular_scale, em.summary.steps,
                midpoint.energy / midpoint.energy_scale);
    EXPECT_LT(em.energy, 1e-9 * em.energy_scale);
    EXPECT_GT(midpoint.energy, 30 * em.energy) << "the test would not tell the schemes apart";
    const double momentum_bound = control == StepControl::kFixed ? 1e-11 : 1e-8;
    EXPECT_LT(em.linear, momentum_bound);
    EXPECT_LT(em.angular, momentum_bound * em.angular_scale);
  }
}

// With numerical_dissipation the energy only falls (to the Newton tolerance, 1e-10 of the
// energy), the momentum is still conserved (the damping acts on strain rates only), and the
// dissipation grows with xi: the kick's high-frequency energy goes first (at xi = 0.5 about
// 9 % of the energy, nearly all the kick put into vibration, within 2 s).
TEST(EnergyMomentum, NumericalDissipationOnlyRemovesEnergy) {
  const FreeBeam beam = KickedSpinner();
  double previous_loss = 0;
  for (const double xi : {0.02, 0.5}) {
    DynamicOptions options;
    options.step_control = StepControl::kFixed;
    options.end_time = 2;
    options.time_step = 1e-3;
    options.integrator = Integrator::kEnergyMomentum;
    options.numerical_dissipation = xi;
    const Conservation c = Integrated(beam, options);
    std::printf("xi %.1f: energy lost %.2e of %.2f, linear %.1e, angular %.1e\n", xi, c.energy / c.energy_scale,
                c.energy_scale, c.linear, c.angular / c.angular_scale);
    EXPECT_TRUE(c.energy_never_rose) << "xi " << xi;
    EXPECT_GT(c.energy, previous_loss) << "xi " << xi;
    EXPECT_LT(c.linear, 1e-10);
    EXPECT_LT(c.angular, 1e-10 * c.angular_scale);
    previous_loss = c.energy;
  }
}

// Multiplier constraints are refused, naming the first: the scheme has no discrete gradient
// of the constraints (use generalized_alpha).
TEST(EnergyMomentum, RefusesMultiplierJoints) {
  const TestScene crank = SceneFile("slider_crank_flexible_rod.json");
  const Model model = BuildModel(crank);
  DynamicOptions options = crank.dynamic;
  options.integrator = Integrator::kEnergyMomentum;
  options.rho_infinity = 1;
  try {
    Integrate(model, options);
    FAIL() << "not refused";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("the energy_momentum integrator takes no multiplier constraints"),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace ancf
