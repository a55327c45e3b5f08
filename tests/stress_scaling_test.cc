// Units must not matter (label `stress`, docs/stress-matrix.md). A scene and its copy with
// every length multiplied by s and every force by a (EA -> a EA, EI -> a s^2 EI, tip force
// -> a P, moment -> a s M, distributed load -> a q / s; for dynamics, time -> s sqrt(m/a)
// with rhoA -> m rhoA) have the same dimensionless groups (EA L^2/EI, alpha = P L^2/EI,
// M L/EI), so the answer must be the same with displacements times s, rotations unchanged
// and reactions times a. Element lengths run from 1e-4 to 1e2 and force scales over 12
// decades, for every formulation, both static solvers, displacement control and dynamics.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <ancf/element/beam_element.h>
#include <ancf/model/model.h>
#include <ancf/solvers/static_solver.h>

#include "assembly/force_assembler.h"
#include "static_test_scenes.h"
#include "stress_support.h"

namespace ancf {

using testing::BuildModel;
using testing::TestScene;
namespace {

// S1 at alpha = 3 (benchmarks.md): w/L, u/L, tip rotation.
constexpr double kW3 = 0.6032534411, kU3 = 0.2544201846, kTheta3 = 0.9860169467;

// EA L^2/EI for the scaling sweeps. Round-off in absolute-coordinate elements moves the
// answer by ~eps (EA L^2/EI) n relative (static_extreme_test.cc, slenderness): 1.4e-9 at
// 1e5 and 64 elements, so two scalings of one scene may differ by that much and no more.
constexpr double kSlenderness = 1e5;

// The scene with lengths (beam lengths, start points) times s and forces times a.
TestScene Scaled(TestScene scene, double s, double a) {
  for (BeamSpec& beam : scene.beams) {
    beam.start *= s;
    beam.length *= s;
    beam.section.EA *= a;
    beam.section.EI *= a * s * s;
  }
  for (LoadSpec& load : scene.loads) {
    switch (load.type) {
      case LoadSpec::Type::kForce:
      case LoadSpec::Type::kFollower: load.value *= a; break;
      case LoadSpec::Type::kMoment: load.moment *= a * s; break;
      case LoadSpec::Type::kDistributed: load.value *= a / s; break;
      case LoadSpec::Type::kGravity: load.value *= a / s; break;  // rhoA unchanged here
    }
  }
  if (scene.driven && scene.driven->coordinate < 2) {
    scene.driven->target *= s;  // a position; slopes are dimensionless
  }
  return scene;
}

struct TipState {
  Eigen::Vector2d displacement;
  double rotation;  // of the tip slope from its reference, in (-pi, pi]
  int steps, iterations;
};

TipState SolveTip(const TestScene& scene) {
  const Model model = BuildModel(scene);
  const StaticSummary summary = SolveStatic(model, scene.analysis);
  EXPECT_TRUE(summary.usable()) << summary.BriefReport();
  const int v = model.RawIndex(testing::Tip(scene), 0);
  const Eigen::VectorXd x = model.Expand(summary.q(), summary.load_factor);
  const Eigen::VectorXd& x0 = model.reference();
  return {x.segment<2>(v) - x0.segment<2>(v), TurnAngle(x0.segment<2>(v + 2), x.segment<2>(v + 2)), summary.steps,
          summary.iterations};
}

using testing::Name;

// S1 (alpha = 3) meshed with 64 elements of length l from 1e-4 to 1e2 (beams 6.4e-3 to 6400
// long), forces scaled by 1e-6, 1 or 1e6, every formulation and rule:
//  - against the unit scene (L = 1, a = 1): displacement / s to 1e-8 L and rotation to 1e-8,
//    7x the round-off bound above (measured up to 3.0e-9 for l >= 0.1, 1e-14 below), and the
//    same load steps. Newton iterations may differ: the residual stop compares force and
//    moment entries of R in one max-norm, so the length unit shifts which iteration stops
//    (8 for l <= 0.01, 6 for l >= 1; docs/stress-matrix.md), within the round-off floor;
//  - against the elastica table: the bound of static_extreme_test (mesh error 1e-4 chord_frame,
//    1e-6 Gauss models, plus 4 or 2 times the axial effect alpha/(EA L^2/EI) = 3e-5).
TEST(StressScaling, ElementLengths1em4To1e2AndForceScales) {
  const std::vector<std::pair<double, double>> scales = {{1e-4, 1}, {1e-3, 1}, {1e-2, 1e6}, {1e-1, 1e-6}, {1, 1},
                                                         {10, 1e6}, {100, 1},  {100, 1e-6}, {1e-4, 1e6}};
  double worst = 0;
  for (const auto& formulation : AvailableFormulations()) {
    TestScene unit = testing::S1(formulation.first, 64, 3.0, 1, kSlenderness);
    unit.beams[0].section.quadrature = formulation.second;
    const TipState reference = SolveTip(unit);
    const bool chord = formulation.first == "chord_frame";
    const double bound = (chord ? 1e-4 : 1e-6) + (chord ? 4 : 2) * 3.0 / kSlenderness;
    EXPECT_NEAR(-reference.displacement.y(), kW3, bound) << Name(formulation);
    EXPECT_NEAR(-reference.displacement.x(), kU3, bound) << Name(formulation);
    EXPECT_NEAR(-reference.rotation, kTheta3, bound) << Name(formulation);
    for (const auto& [l, a] : scales) {
      const double s = 64 * l;  // the unit beam has 64 elements of length 1/64
      const TipState scaled = SolveTip(Scaled(unit, s, a));
      const double error = (scaled.displacement / s - reference.displacement).norm();
      worst = std::max({worst, error, std::abs(scaled.rotation - reference.rotation)});
      EXPECT_LE(error, 1e-8) << Name(formulation) << " l = " << l << ", a = " << a;
      EXPECT_NEAR(scaled.rotation, reference.rotation, 1e-8) << Name(formulation) << " l = " << l;
      EXPECT_EQ(scaled.steps, reference.steps) << Name(formulation) << " l = " << l;
      std::printf("%s l = %g a = %g: diff %.2e rot %.2e it %d/%d\n", Name(formulation).c_str(), l, a, error,
                  std::abs(scaled.rotation - reference.rotation), scaled.iterations, reference.iterations);
    }
  }
  std::printf("S1 alpha = 3, l = 1e-4..1e2, a = 1e-6..1e6: largest scaled-vs-unit difference %.2e L\n", worst);
}

// S2 rolled into a full circle (k = 1, 8 steps) at the extreme element lengths, every
// formulation: the same as the unit scene's Newton answer to 1e-8 (Newton) and 2e-6 (Ceres).
// Ceres stops on its parameter tolerance with ~1e-6 left in the slopes at any scale (measured
// 9.7e-7 at L = 1 and 1e-7 to 1e-6 at L = 3.2e-3 .. 3.2e4: the LM path changes with the scale,
// not its accuracy), so 2e-6 is twice the Newton-Ceres agreement of static_solver_test.
TEST(StressScaling, TipMomentCircleAtExtremeElementLengthsBothSolvers) {
  for (const auto& formulation : AvailableFormulations()) {
    TestScene unit = testing::S2(formulation.first, 32, 1.0, 8, kSlenderness);
    unit.beams[0].section.quadrature = formulation.second;
    const TipState reference = SolveTip(unit);
    for (bool ceres : {false, true}) {
      if (ceres) unit.analysis.solver = StaticOptions::Solver::kCeres;
      for (const auto& [l, a] : {std::pair{1e-4, 1e-3}, std::pair{1e2, 1e3}}) {
        const double s = 32 * l;
        const TipState scaled = SolveTip(Scaled(unit, s, a));
        const double bound = ceres ? 2e-6 : 1e-8;
        EXPECT_LE((scaled.displacement / s - reference.displacement).norm(), bound)
            << Name(formulation) << (ceres ? " ceres" : " newton") << " l = " << l;
        // Tip rotation 2 pi wraps to ~0 in TurnAngle: compare the wrapped values.
        EXPECT_NEAR(scaled.rotation, reference.rotation, bound) << Name(formulation) << " l = " << l;
        std::printf("%s %s l = %g: diff %.2e rot %.2e\n", Name(formulation).c_str(), ceres ? "ceres" : "newton", l,
                    (scaled.displacement / s - reference.displacement).norm(),
                    std::abs(scaled.rotation - reference.rotation));
      }
    }
  }
}

// A von Mises truss (two pinned bars joined by a hinge) driven through its snap-through by
// displacement control, at s = 1e-3 and 1e3 with a = 1e4 and 1e-4: the driven node's
// reaction scales by a along the whole path, and the apex's horizontal position stays at 0
// (symmetry) to round-off of the scaled size.
TEST(StressScaling, DisplacementControlledTrussReactionScales) {
  TestScene truss;
  for (int side = 0; side < 2; ++side) {
    BeamSpec bar;
    bar.name = side == 0 ? "left" : "right";
    bar.start = Eigen::Vector2d(side == 0 ? -1 : 1, 0);
    const Eigen::Vector2d chord = Eigen::Vector2d(0, 0.2) - bar.start;
    bar.length = chord.norm();
    bar.direction = chord / bar.length;
    bar.elements = 4;
    bar.section.EA = 1000;
    bar.section.EI = 10;
    bar.section.formulation = "gerstmayr_irschik";
    bar.path = "beams[" + std::to_string(side) + "]";
    truss.beams.push_back(bar);
    SupportSpec pin;
    pin.type = SupportSpec::Type::kPin;
    pin.node = {side, 0, "supports"};
    truss.supports.push_back(pin);
  }
  JointSpec hinge;
  hinge.a = {0, 4, "joints[0].nodes[0]"};
  hinge.b = {1, 4, "joints[0].nodes[1]"};
  truss.joints.push_back(hinge);
  truss.driven = testing::Driven({0, 4, "analysis.controlled"}, kY, -0.2);  // through the snap: from +0.2 to -0.2
  truss.analysis.load_steps = 20;

  auto Reactions = [](const TestScene& scene, std::vector<double>* reactions, std::vector<double>* apex_x) {
    const Model model = BuildModel(scene);
    const StaticSummary summary = SolveStatic(model, scene.analysis);
    ASSERT_TRUE(summary.usable()) << summary.BriefReport();
    const ForceAssembler system(model);
    const int v = model.RawIndex(0, 4, kX);
    for (const PathPoint& p : summary.path) {
      reactions->push_back(system.DrivenReaction(p.q, p.load_factor));
      apex_x->push_back(model.Expand(p.q, p.load_factor)(v));
    }
  };
  std::vector<double> unit_reactions, unit_apex;
  Reactions(truss, &unit_reactions, &unit_apex);
  double largest = 0;
  for (double r : unit_reactions) largest = std::max(largest, std::abs(r));
  ASSERT_GT(largest, 1.0);  // it carries load, and the reaction changes sign through the snap
  for (const auto& [s, a] : {std::pair{1e-3, 1e4}, std::pair{1e3, 1e-4}}) {
    std::vector<double> reactions, apex;
    Reactions(Scaled(truss, s, a), &reactions, &apex);
    ASSERT_EQ(reactions.size(), unit_reactions.size()) << "s = " << s;
    double worst_reaction = 0, worst_apex = 0;
    for (size_t k = 0; k < reactions.size(); ++k) {
      worst_reaction = std::max(worst_reaction, std::abs(reactions[k] / a - unit_reactions[k]) / largest);
      worst_apex = std::max(worst_apex, std::abs(apex[k] / s));
      // Relative to the path's largest reaction: near the sign change it passes through 0.
      EXPECT_NEAR(reactions[k] / a, unit_reactions[k], 1e-9 * largest) << "s = " << s << " point " << k;
      EXPECT_NEAR(apex[k] / s, 0.0, 1e-12) << "s = " << s << " point " << k;
    }
    std::printf("truss s = %g, a = %g: %zu path points, reaction error %.2e of the largest (%.3f), apex x %.2e\n", s, a,
                reactions.size(), worst_reaction, largest, worst_apex);
  }
}

// Dynamics: a pinned pendulum under gravity (D1's proportions, 8 elements, 0.3 s) with
// lengths times s, forces times a and masses times m. Time scales by tau = s sqrt(m/a), so
// the run with time step and end time times tau takes the same steps and Newton iterations
// (its tolerance is on steps scaled by the structure's size) and its tip, divided by s, is
// the unit run's to 1e-9 of the pendulum's length (round-off at EA L^2/EI = 2e5). Iterations
// up to 1 % of the steps apart: a reused matrix's iterate is accepted on an error estimate
// against 1e-16 of the size, round-off, where scaling may tip one decision (measured: 1 in
// 300 steps, berzeri_shabana with lobatto_3_3).
TEST(StressScaling, PendulumDynamicsScaleInTime) {
  for (const auto& formulation : AvailableFormulations()) {
    TestScene unit;
    BeamSpec beam;
    beam.name = "pendulum";
    beam.length = 1.2;
    beam.elements = 8;
    beam.section.EA = 1260;
    beam.section.EI = 8.505e-3;
    beam.section.rhoA = 9.972;
    beam.section.formulation = formulation.first;
    beam.section.quadrature = formulation.second;
    unit.beams.push_back(beam);
    SupportSpec pin;
    pin.type = SupportSpec::Type::kPin;
    pin.node = {0, 0, "supports[0]"};
    unit.supports.push_back(pin);
    LoadSpec gravity;
    gravity.type = LoadSpec::Type::kGravity;
    gravity.value = Eigen::Vector2d(0, -9.81);
    unit.loads.push_back(gravity);
    unit.dynamic.end_time = 0.3;
    unit.dynamic.time_step = 1e-3;
    unit.dynamic.min_time_step = 1e-9;

    auto Run = [](const TestScene& scene, int* steps, int* iterations) {
      const Model model = BuildModel(scene);
      Eigen::VectorXd q;
      const DynamicSummary summary =
          testing::RunGeneralizedAlpha(model, scene.dynamic, [&](const DynamicState& state) { q = state.q; });
      EXPECT_TRUE(summary.usable()) << summary.message;
      *steps = summary.steps;
      *iterations = summary.iterations;
      return Eigen::Vector2d(model.Expand(q, 1.0).segment<2>(model.RawIndex(0, 8, kX)));
    };
    int unit_steps = 0, unit_iterations = 0;
    const Eigen::Vector2d unit_tip = Run(unit, &unit_steps, &unit_iterations);
    EXPECT_LT(unit_tip.y(), -0.3);  // it has swung well down by 0.3 s (free fall: 0.44 m)
    for (const auto& [s, a, m] : {std::tuple{1e-3, 1e2, 1e-4}, std::tuple{1e3, 1e6, 1e3}}) {
      TestScene scene = Scaled(unit, s, a);
      scene.beams[0].section.rhoA *= m;
      scene.loads[0].value /= m;  // rhoA g is the force per length: a / s in total
      const double tau = s * std::sqrt(m / a);
      scene.dynamic.end_time *= tau;
      scene.dynamic.time_step *= tau;
      scene.dynamic.min_time_step *= tau;
      int steps = 0, iterations = 0;
      const Eigen::Vector2d tip = Run(scene, &steps, &iterations);
      EXPECT_LE((tip / s - unit_tip).norm(), 1e-9 * 1.2) << Name(formulation) << " s = " << s;
      EXPECT_EQ(steps, unit_steps) << Name(formulation) << " s = " << s;
      EXPECT_LE(std::abs(iterations - unit_iterations), unit_steps / 100) << Name(formulation) << " s = " << s;
      std::printf("%s s = %g: diff %.2e steps %d/%d it %d/%d\n", Name(formulation).c_str(), s,
                  (tip / s - unit_tip).norm(), steps, unit_steps, iterations, unit_iterations);
    }
  }
}

}  // namespace
}  // namespace ancf
