// Joints, supports and distributed loads against linear beam theory (small loads, so the
// geometric nonlinearity is of order (deflection / length)^2 relative, below the tolerances).

#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include <ancf/model/model.h>
#include <ancf/solvers/static_solver.h>

#include "assembly/force_assembler.h"
#include "test_scene.h"

namespace ancf {

using testing::BuildModel;
using testing::TestScene;
namespace {

BeamSpec Beam(const std::string& name, Eigen::Vector2d start, Eigen::Vector2d direction, double length, int elements,
              int index) {
  BeamSpec beam;
  beam.name = name;
  beam.start = start;
  beam.direction = direction.normalized();
  beam.length = length;
  beam.elements = elements;
  beam.section.EA = 1e8;
  beam.section.EI = 1.0;
  beam.section.rhoA = 2.0;
  beam.section.formulation = "gerstmayr_irschik";
  beam.path = "beams[" + std::to_string(index) + "]";
  return beam;
}

SupportSpec Clamp(int beam, int node) {
  SupportSpec s;
  s.node = {beam, node, "supports"};
  s.path = "supports";
  return s;
}

Eigen::Vector2d Displacement(const Model& model, const StaticSummary& summary, int beam, int node) {
  const int v = model.RawIndex(beam, node, 0);
  return model.Expand(summary.q(), summary.load_factor).segment<2>(v) - model.reference().segment<2>(v);
}

// Uniform load q on a cantilever: w = q L^4 / (8 EI) (linear theory). q L^3/EI = 1e-4, so
// the deflection is 1.25e-5 L and nonlinear corrections ~1e-10 relative; the 16 cubic
// elements reproduce the quartic deflection to round-off. Gravity on rhoA is the same load.
TEST(StaticStructures, UniformLoadAndGravityOnCantilever) {
  for (bool gravity : {false, true}) {
    TestScene scene;
    scene.beams.push_back(Beam("b", {0, 0}, {1, 0}, 1.0, 16, 0));
    scene.supports.push_back(Clamp(0, 0));
    LoadSpec load;
    load.type = gravity ? LoadSpec::Type::kGravity : LoadSpec::Type::kDistributed;
    load.beam = 0;
    load.value = Eigen::Vector2d(0, gravity ? -1e-4 / 2.0 : -1e-4);  // rhoA = 2
    scene.loads.push_back(load);
    const Model model = BuildModel(scene);
    const StaticSummary summary = SolveStatic(model, scene.analysis);
    ASSERT_TRUE(summary.usable()) << summary.BriefReport();
    EXPECT_NEAR(Displacement(model, summary, 0, 16).y(), -1e-4 / 8, 1e-4 / 8 * 1e-6);
  }
}

// An L-frame: a column of height H clamped at the ground, a rigid corner (90 degrees), a
// beam of length a with a tip load P. Linear theory: tip deflection P a^3/(3EI) from the
// beam plus the corner's rotation P a H / EI times a; the corner moves sideways by
// P a H^2 / (2 EI). The column's axial force P acting through that sway (P-delta) changes
// the answer by ~sway/H = 1e-5 relative: the bound is 3e-5.
TEST(StaticStructures, RigidJointAtAnAngleCarriesMoment) {
  const double H = 1.5, a = 1.0, P = 1e-5;
  TestScene scene;
  scene.beams.push_back(Beam("column", {0, 0}, {0, 1}, H, 12, 0));
  scene.beams.push_back(Beam("beam", {0, H}, {1, 0}, a, 8, 1));
  scene.supports.push_back(Clamp(0, 0));
  JointSpec joint;
  joint.type = JointSpec::Type::kRigid;
  joint.a = {0, 12, "joints[0]"};
  joint.b = {1, 0, "joints[0]"};
  joint.path = "joints[0]";
  scene.joints.push_back(joint);
  LoadSpec load;
  load.node = {1, 8, "loads[0]"};
  load.value = Eigen::Vector2d(0, -P);
  scene.loads.push_back(load);
  const Model model = BuildModel(scene);
  const StaticSummary summary = SolveStatic(model, scene.analysis);
  ASSERT_TRUE(summary.usable()) << summary.BriefReport();
  const double tip = P * a * a * a / 3 + P * a * H * a;
  EXPECT_NEAR(Displacement(model, summary, 1, 8).y(), -tip, tip * 3e-5);
  EXPECT_NEAR(Displacement(model, summary, 0, 12).x(), P * a * H * H / 2, P * a * H * H / 2 * 3e-5);
}

// The same corner as a revolute joint carries no moment: the frame is a mechanism, and the
// solver says so.
TEST(StaticStructures, RevoluteCornerIsAMechanism) {
  TestScene scene;
  scene.beams.push_back(Beam("column", {0, 0}, {0, 1}, 1.0, 4, 0));
  scene.beams.push_back(Beam("beam", {0, 1}, {1, 0}, 1.0, 4, 1));
  scene.supports.push_back(Clamp(0, 0));
  JointSpec joint;
  joint.a = {0, 4, "joints[0]"};
  joint.b = {1, 0, "joints[0]"};
  scene.joints.push_back(joint);
  LoadSpec load;
  load.node = {1, 4, "loads[0]"};
  load.value = Eigen::Vector2d(0, -1e-5);
  scene.loads.push_back(load);
  const Model model = BuildModel(scene);
  EXPECT_EQ(SolveStatic(model, scene.analysis).status, SolveStatus::kSingular);
}

// Two cantilevers clamped at x = 0 and x = 2a, joined by a revolute joint at x = a with a
// load P there: by symmetry each carries P/2 as a tip load, w = (P/2) a^3 / (3 EI).
// The ends are held apart, so the deflection also stretches the beams: a membrane effect
// of relative order (w/a)^2 EA a^2/EI, 7e-5 for these numbers; measured 1.8e-5 off linear
// theory, bound 5e-5.
TEST(StaticStructures, RevoluteJointSharesPositionsOnly) {
  const double a = 0.8, P = 1e-5;
  TestScene scene;
  scene.beams.push_back(Beam("left", {0, 0}, {1, 0}, a, 8, 0));
  scene.beams.push_back(Beam("right", {2 * a, 0}, {-1, 0}, a, 8, 1));
  scene.supports.push_back(Clamp(0, 0));
  scene.supports.push_back(Clamp(1, 0));
  JointSpec joint;
  joint.a = {0, 8, "joints[0]"};
  joint.b = {1, 8, "joints[0]"};
  scene.joints.push_back(joint);
  LoadSpec load;
  load.node = {0, 8, "loads[0]"};
  load.value = Eigen::Vector2d(0, -P);
  scene.loads.push_back(load);
  const Model model = BuildModel(scene);
  const StaticSummary summary = SolveStatic(model, scene.analysis);
  ASSERT_TRUE(summary.usable()) << summary.BriefReport();
  const double w = P / 2 * a * a * a / 3;
  EXPECT_NEAR(Displacement(model, summary, 0, 8).y(), -w, w * 5e-5);
  EXPECT_EQ((Displacement(model, summary, 0, 8) - Displacement(model, summary, 1, 8)).norm(), 0.0);
  // The slopes stay independent: mirror images, each turned the same way by its own bending.
  const Eigen::VectorXd x = model.Expand(summary.q(), 1.0);
  EXPECT_NEAR(x(model.RawIndex(0, 8, kSlopeY)), x(model.RawIndex(1, 8, kSlopeY)), 1e-12);
  EXPECT_LT(x(model.RawIndex(0, 8, kSlopeY)), -1e-7);
}

// A clamp on a beam at 30 degrees holds the slope's direction, not its components: the
// answer is the axis-aligned one, rotated.
TEST(StaticStructures, ClampOnARotatedBeam) {
  const double angle = M_PI / 6;
  const Eigen::Vector2d t(std::cos(angle), std::sin(angle)), n(-t.y(), t.x());
  TestScene scene;
  scene.beams.push_back(Beam("b", {0.3, -0.2}, t, 1.0, 16, 0));
  scene.supports.push_back(Clamp(0, 0));
  LoadSpec load;
  load.node = {0, 16, "loads[0]"};
  load.value = -3.0 * n;  // alpha = 3, normal to the beam
  scene.loads.push_back(load);
  const Model model = BuildModel(scene);
  const StaticSummary summary = SolveStatic(model, scene.analysis);
  ASSERT_TRUE(summary.usable()) << summary.BriefReport();
  const Eigen::Vector2d d = Displacement(model, summary, 0, 16);
  // 16 gerstmayr_irschik elements: 2.5e-4 from the elastica (static_solver_test).
  EXPECT_NEAR(-d.dot(t), 0.2544201846, 5e-4);
  EXPECT_NEAR(-d.dot(n), 0.6032534411, 5e-4);
}

// The von Mises truss: two straight bars pinned at (+-a, 0), joined by a revolute joint at
// the apex (0, h). With no transverse load the bars stay straight, in uniform stretch, which
// the cubic Hermite field represents exactly, so for gerstmayr_irschik (engineering strain
// |r'| - 1) the load that holds the apex at depth v is the truss formula
//     P(v) = -2 EA (L/L0 - 1) (h - v) / L,   L = sqrt(a^2 + (h - v)^2),
// through its limit point and the snap to the mirrored state. Displacement control on the
// apex height follows the whole curve; load control beyond the limit load stops there.
TestScene VonMisesTruss() {
  const double a = 1.0, h = 0.2;
  TestScene scene;
  scene.beams.push_back(Beam("left", {-a, 0}, {a, h}, std::hypot(a, h), 4, 0));
  scene.beams.push_back(Beam("right", {a, 0}, {-a, h}, std::hypot(a, h), 4, 1));
  for (BeamSpec& beam : scene.beams) {
    beam.section.EA = 1e3;
    beam.section.EI = 10;  // Euler load 95 >> the largest bar force, 20: no buckling
  }
  for (int b = 0; b < 2; ++b) {
    SupportSpec pin;
    pin.type = SupportSpec::Type::kPin;
    pin.node = {b, 0, "supports"};
    scene.supports.push_back(pin);
  }
  JointSpec apex;
  apex.a = {0, 4, "joints[0]"};
  apex.b = {1, 4, "joints[0]"};
  scene.joints.push_back(apex);
  return scene;
}

double TrussLoad(double v) {
  const double a = 1.0, h = 0.2, EA = 1e3, L0 = std::hypot(a, h), L = std::hypot(a, h - v);
  return -2 * EA * (L / L0 - 1) * (h - v) / L;  // downward load holding the apex at depth v
}

TEST(StaticStructures, DisplacementControlPassesTheSnapThroughLimitPoint) {
  TestScene scene = VonMisesTruss();
  scene.driven =
      testing::Driven({0, 4, "analysis.controlled"}, kY, -0.2);  // the mirror image: through the flat state and back
  scene.analysis.load_steps = 40;
  const Model model = BuildModel(scene);
  const StaticSummary summary = SolveStatic(model, scene.analysis);
  ASSERT_TRUE(summary.usable()) << summary.BriefReport();
  const ForceAssembler system(model);
  const int apex_y = model.RawIndex(0, 4, kY);
  double largest = 0, deepest = 0;
  for (const PathPoint& point : summary.path) {
    const double v = 0.2 - model.Expand(point.q, point.load_factor)(apex_y);
    deepest = std::max(deepest, v);
    const double P = -system.DrivenReaction(point.q, point.load_factor);
    largest = std::max(largest, P);
    // Exact up to the solver's convergence and round-off in forces of size EA eps.
    EXPECT_NEAR(P, TrussLoad(v), 1e-9) << "v = " << v;
  }
  // The path went over the limit load (P_max = 2.9605 at v = 0.085), through the flat state
  // (v = 0.2) and on to the mirror image (v = 0.4).
  EXPECT_GT(largest, 2.95);
  EXPECT_NEAR(deepest, 0.4, 1e-12);
}

// Load control with a dead load above the limit load. Past the limit point Newton has no
// nearby equilibrium: whether it jumps to the snapped branch, as the physical dead load would,
// or stops, depends on round-off (it jumped with an AMD-ordered factorization, and stops with
// the natural order). Either outcome is checked for what it claims: an equilibrium reached
// satisfies the truss equation on the far branch; a stop happens at the limit load
// P_max = 2.9605 (load factor P_max / 4) and says so; a snap is reported as one, with its limit point.
TEST(StaticStructures, LoadControlAboveTheLimitLoadSnapsOrStopsThere) {
  TestScene scene = VonMisesTruss();
  LoadSpec load;
  load.node = {0, 4, "loads[0]"};
  load.value = Eigen::Vector2d(0, -4.0);
  scene.loads.push_back(load);
  scene.analysis.load_steps = 10;
  const Model model = BuildModel(scene);
  const StaticSummary summary = SolveStatic(model, scene.analysis);
  std::printf("%s\n", summary.BriefReport().c_str());
  // v at the limit from dP/dv = 0 of TrussLoad, solved here by bisection.
  double lo = 0, hi = 0.2;
  const auto slope = [](double v) { return (TrussLoad(v + 1e-7) - TrussLoad(v - 1e-7)) / 2e-7; };
  for (int k = 0; k < 60; ++k) (slope(0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
  const double limit_factor = TrussLoad(0.5 * (lo + hi)) / 4.0;
  if (summary.usable()) {
    const double v = 0.2 - model.Expand(summary.q(), 1.0)(model.RawIndex(0, 4, kY));
    EXPECT_GT(v, 0.4);  // beyond the mirrored state (v = 0.4): on the far branch
    EXPECT_NEAR(TrussLoad(v), 4.0, 1e-9);
    // ... and the summary says it got there by a snap, at the limit point (the finite
    // difference in `slope` leaves ~1e-14 in the limit load).
    EXPECT_NE(summary.warning.find("jumped across a limit point"), std::string::npos) << summary.warning;
    ASSERT_EQ(summary.critical_points.size(), 1u);
    EXPECT_EQ(summary.critical_points[0].kind, CriticalPoint::Kind::kLimit);
    EXPECT_NEAR(summary.critical_points[0].load_factor, limit_factor, 1e-12);
  } else {
    // The steps halve down to min_step = 1e-4 before stopping, so the last converged factor is
    // within a few min_step of the limit (measured 0.740039 against 0.740125).
    EXPECT_NEAR(summary.load_factor, limit_factor, 5 * scene.analysis.min_step);
    EXPECT_NE(summary.message.find("limit point"), std::string::npos) << summary.message;
  }
}

}  // namespace
}  // namespace ancf
