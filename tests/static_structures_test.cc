// Joints, supports and distributed loads against linear beam theory (small loads, so the
// geometric nonlinearity is of order (deflection / length)^2 relative, below the tolerances).

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "model/model.h"
#include "solvers/static_solver.h"

namespace ancf {
namespace {

BeamSpec Beam(const std::string& name, Eigen::Vector2d start, Eigen::Vector2d direction,
              double length, int elements, int index) {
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
    Scene scene;
    scene.beams.push_back(Beam("b", {0, 0}, {1, 0}, 1.0, 16, 0));
    scene.supports.push_back(Clamp(0, 0));
    LoadSpec load;
    load.type = gravity ? LoadSpec::Type::kGravity : LoadSpec::Type::kDistributed;
    load.beam = 0;
    load.value = Eigen::Vector2d(0, gravity ? -1e-4 / 2.0 : -1e-4);  // rhoA = 2
    scene.loads.push_back(load);
    const Model model = Model::Build(scene);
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
  Scene scene;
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
  const Model model = Model::Build(scene);
  const StaticSummary summary = SolveStatic(model, scene.analysis);
  ASSERT_TRUE(summary.usable()) << summary.BriefReport();
  const double tip = P * a * a * a / 3 + P * a * H * a;
  EXPECT_NEAR(Displacement(model, summary, 1, 8).y(), -tip, tip * 3e-5);
  EXPECT_NEAR(Displacement(model, summary, 0, 12).x(), P * a * H * H / 2, P * a * H * H / 2 * 3e-5);
}

// The same corner as a revolute joint carries no moment: the frame is a mechanism, and the
// solver says so.
TEST(StaticStructures, RevoluteCornerIsAMechanism) {
  Scene scene;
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
  const Model model = Model::Build(scene);
  EXPECT_EQ(SolveStatic(model, scene.analysis).status, StaticSummary::Status::kSingular);
}

// Two cantilevers clamped at x = 0 and x = 2a, joined by a revolute joint at x = a with a
// load P there: by symmetry each carries P/2 as a tip load, w = (P/2) a^3 / (3 EI).
// The ends are held apart, so the deflection also stretches the beams: a membrane effect
// of relative order (w/a)^2 EA a^2/EI, 7e-5 for these numbers; measured 1.8e-5 off linear
// theory, bound 5e-5.
TEST(StaticStructures, RevoluteJointSharesPositionsOnly) {
  const double a = 0.8, P = 1e-5;
  Scene scene;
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
  const Model model = Model::Build(scene);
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
  Scene scene;
  scene.beams.push_back(Beam("b", {0.3, -0.2}, t, 1.0, 16, 0));
  scene.supports.push_back(Clamp(0, 0));
  LoadSpec load;
  load.node = {0, 16, "loads[0]"};
  load.value = -3.0 * n;  // alpha = 3, normal to the beam
  scene.loads.push_back(load);
  const Model model = Model::Build(scene);
  const StaticSummary summary = SolveStatic(model, scene.analysis);
  ASSERT_TRUE(summary.usable()) << summary.BriefReport();
  const Eigen::Vector2d d = Displacement(model, summary, 0, 16);
  // 16 gerstmayr_irschik elements: 2.5e-4 from the elastica (static_solver_test).
  EXPECT_NEAR(-d.dot(t), 0.2544201846, 5e-4);
  EXPECT_NEAR(-d.dot(n), 0.6032534411, 5e-4);
}

}  // namespace
}  // namespace ancf
