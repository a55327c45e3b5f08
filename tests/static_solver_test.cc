// Static equilibrium against the closed-form references of docs/reference-problems.md
// (S1: elastica under a tip load; S2: tip moment rolling the beam into circles).
//
// Tolerances come from the mesh-convergence study (docs/static-study.md): the largest error
// measured at 64 elements over the load path, times two. EA L^2/EI = 1e7 keeps the axial
// effect (~alpha / 1e7 of L) below every tolerance used against the inextensible reference.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include <ancf/io/static_output.h>
#include <ancf/model/model.h>
#include <ancf/solvers/static_solver.h>

#include "static_test_scenes.h"

namespace ancf {

using testing::BuildModel;
using testing::TestScene;
namespace {

// S1 reference, alpha = 1..10: u/L, w/L, tip rotation.
constexpr double kS1[10][3] = {{0.05643323628, 0.3017207738, 0.4613519497}, {0.1606417208, 0.4934574804, 0.7817498316},
                               {0.2544201846, 0.6032534411, 0.9860169467},  {0.3289412422, 0.6699641813, 1.121239347},
                               {0.3876283607, 0.7137915236, 1.215368118},   {0.4345888287, 0.7445711489, 1.283697286},
                               {0.4729274284, 0.7673690997, 1.334959857},   {0.5048277321, 0.7849823750, 1.374431507},
                               {0.5318205627, 0.7990555275, 1.405465334},   {0.5549955978, 0.8106090249, 1.430285539}};

struct Tip {
  Eigen::Vector2d displacement;
  double rotation;  // unwrapped along the path
};

// Tip displacement and continuous tip rotation at every path point, as the outputs report
// them (ancf/io/static_output.h).
std::vector<Tip> TipPath(const Model& model, const StaticSummary& summary) {
  const NodeRef tip{0, model.beams()[0].elements, "tip"};
  const NodeHistory history = ComputeResults(model, {tip}, summary).tracked.at(0);
  std::vector<Tip> out;
  for (size_t k = 0; k < history.rotation.size(); ++k) {
    out.push_back({history.displacement[k], history.rotation[k]});
  }
  return out;
}

StaticSummary Solve(const TestScene& scene, const Model& model) {
  return SolveStatic(model, scene.analysis);
}

struct Case {
  const char* formulation;
  double s1_tolerance;    // u, w [L] and rotation [rad], alpha = 1..10
  double s2_position_k1;  // tip position error [L] for k <= 1
  double s2_rotation_k1;  // [rad]
  double s2_position_k2;  // k = 2
  double s2_rotation_k2;
};

// Measured at 64 elements (max over the path): chord_frame S1 1.8e-4, S2 k=1 3.2e-3 / 2.0e-2
// rad, k=2 1.2e-2 / 0.16 rad; gerstmayr_irschik 1.0e-6, 3.9e-7 / 2.5e-6, 6.4e-6 / 8.0e-5;
// berzeri_shabana 5.9e-7, 7.5e-6 / 4.7e-5, 2.5e-5 / 3.2e-4.
const Case kCases[] = {
    {"chord_frame", 4e-4, 7e-3, 4e-2, 2.5e-2, 0.32},
    {"gerstmayr_irschik", 2e-6, 1e-6, 5e-6, 1.3e-5, 1.6e-4},
    {"berzeri_shabana", 1.2e-6, 1.5e-5, 1e-4, 5e-5, 6.4e-4},
};

class Reference : public ::testing::TestWithParam<Case> {};

// S1 at alpha = 1, 2, ..., 10 as ten load steps of one path, 64 elements.
TEST_P(Reference, TipLoadMatchesElastica) {
  const Case& c = GetParam();
  TestScene scene = testing::S1(c.formulation, 64, 10.0, 10);
  const Model model = BuildModel(scene);
  const StaticSummary summary = Solve(scene, model);
  ASSERT_TRUE(summary.usable()) << summary.BriefReport();
  const std::vector<Tip> path = TipPath(model, summary);
  ASSERT_EQ(path.size(), 11u);
  for (int alpha = 1; alpha <= 10; ++alpha) {
    const Tip& tip = path[alpha];
    EXPECT_NEAR(-tip.displacement.x(), kS1[alpha - 1][0], c.s1_tolerance) << "alpha " << alpha;
    EXPECT_NEAR(-tip.displacement.y(), kS1[alpha - 1][1], c.s1_tolerance) << "alpha " << alpha;
    EXPECT_NEAR(-tip.rotation, kS1[alpha - 1][2], c.s1_tolerance) << "alpha " << alpha;
  }
}

// S2 up to two full turns (k = 2) in 16 steps, checked at k = 0.25, 0.5, 1 and 2.
TEST_P(Reference, TipMomentRollsIntoCircles) {
  const Case& c = GetParam();
  TestScene scene = testing::S2(c.formulation, 64, 2.0, 16);
  const Model model = BuildModel(scene);
  const StaticSummary summary = Solve(scene, model);
  ASSERT_TRUE(summary.usable()) << summary.BriefReport();
  const std::vector<Tip> path = TipPath(model, summary);
  for (int step : {2, 4, 8, 16}) {
    const double k = step / 8.0;
    const double a = 2 * M_PI * k;
    const Eigen::Vector2d exact(std::sin(a) / a - 1, (1 - std::cos(a)) / a);  // displacement
    const bool two_turns = k > 1;
    EXPECT_LE((path[step].displacement - exact).norm(), two_turns ? c.s2_position_k2 : c.s2_position_k1) << "k = " << k;
    EXPECT_NEAR(path[step].rotation, a, two_turns ? c.s2_rotation_k2 : c.s2_rotation_k1) << "k = " << k;
  }
}

// Halving the elements divides the S1 error at alpha = 3 by at least 4 (chord_frame measured
// 6.6 and 5.3 from 16 to 64 elements, about second order; the Gauss formulations 20 or more).
TEST_P(Reference, ConvergesUnderMeshRefinement) {
  const Case& c = GetParam();
  double errors[3];
  int k = 0;
  for (int n : {16, 32, 64}) {
    TestScene scene = testing::S1(c.formulation, n, 3.0, 1);
    const Model model = BuildModel(scene);
    const StaticSummary summary = Solve(scene, model);
    ASSERT_TRUE(summary.usable()) << summary.BriefReport();
    errors[k++] = std::abs(-TipPath(model, summary).back().displacement.y() - kS1[2][1]);
  }
  const double order_1 = std::log2(errors[0] / errors[1]), order_2 = std::log2(errors[1] / errors[2]);
  RecordProperty("observed_orders", std::to_string(order_1) + " " + std::to_string(order_2));
  std::printf("%s: S1 alpha=3 errors %.3e %.3e %.3e (16, 32, 64), observed orders %.2f %.2f\n", c.formulation,
              errors[0], errors[1], errors[2], order_1, order_2);
  EXPECT_GE(errors[0] / errors[1], 4.0);
  EXPECT_GE(errors[1] / errors[2], 4.0);
}

// Ceres (energy as a sum of squares, LM) and Newton find the same equilibrium. Ceres stops
// on its parameter tolerance with the last digits still moving (measured differences
// ~1e-8 L), so they are compared to 1e-6 L.
TEST_P(Reference, CeresAgreesWithNewton) {
  const Case& c = GetParam();
  for (bool moment : {false, true}) {
    TestScene scene = moment ? testing::S2(c.formulation, 32, 1.0, 8) : testing::S1(c.formulation, 32, 3.0, 1);
    const Model model = BuildModel(scene);
    const StaticSummary newton = Solve(scene, model);
    scene.analysis.solver = StaticOptions::Solver::kCeres;
    const StaticSummary ceres = SolveStatic(model, scene.analysis);
    ASSERT_TRUE(newton.usable()) << newton.BriefReport();
    ASSERT_TRUE(ceres.usable()) << ceres.BriefReport();
    const Tip a = TipPath(model, newton).back(), b = TipPath(model, ceres).back();
    EXPECT_LE((a.displacement - b.displacement).norm(), 1e-6) << (moment ? "S2" : "S1");
    EXPECT_NEAR(a.rotation, b.rotation, 1e-6) << (moment ? "S2" : "S1");
  }
}

// S2 (k = 1, 8 steps) takes the 8 steps asked for, none cut back, and every point of the
// path agrees with Newton's to 5e-7 in every coordinate (positions / L, slopes). Before Ceres
// started its steps as Gauss-Newton (docs/static-solver.md, "Ceres: where the time goes")
// the second step crawled: three 1000-iteration failures, 50 steps in all. The agreement is
// that of the energy form's floor, ~sqrt(eps) (measured 2e-8 .. 1e-7; the same at tolerance
// 1e-14): a minimizer that judges steps by the energy cannot place the minimum closer.
TEST_P(Reference, CeresTakesTheRequestedStepsOnS2) {
  const Case& c = GetParam();
  const TestScene scene = testing::S2(c.formulation, 32, 1.0, 8);
  const Model model = BuildModel(scene);
  const StaticSummary newton = Solve(scene, model);
  StaticOptions options = scene.analysis;
  options.solver = StaticOptions::Solver::kCeres;
  const StaticSummary ceres = SolveStatic(model, options);
  ASSERT_TRUE(newton.usable()) << newton.BriefReport();
  ASSERT_TRUE(ceres.usable()) << ceres.BriefReport();
  EXPECT_EQ(ceres.steps, 8);
  EXPECT_EQ(ceres.rejected_steps, 0);
  ASSERT_EQ(ceres.path.size(), newton.path.size());
  double worst = 0;
  for (size_t k = 0; k < ceres.path.size(); ++k) {
    const double lambda = ceres.path[k].load_factor;
    EXPECT_EQ(lambda, newton.path[k].load_factor);
    worst = std::max(
        worst,
        (model.Expand(ceres.path[k].q, lambda) - model.Expand(newton.path[k].q, lambda)).lpNorm<Eigen::Infinity>());
  }
  std::printf("%s: S2 Ceres %d iterations (Newton %d), largest difference %.1e\n", c.formulation, ceres.iterations,
              newton.iterations, worst);
  EXPECT_LE(worst, 5e-7);
}

INSTANTIATE_TEST_SUITE_P(Formulations, Reference, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return std::string(info.param.formulation);
                         });

// The default stopping rule leaves the answer within 1e-12 of the fully converged one
// (tolerance 1e-15) at every point of the path: positions relative to L, slopes to 1. The
// cases are those where the residual test alone stopped short (measured before the rule
// applied its correction, scripts/stopping_study.py: 8.5e-12, 1.2e-12, 1.4e-11, 1.2e-11;
// now 4e-16 to 3e-15). Both solves follow the same load factors and iterate identically
// until the default stops, so the default never takes more iterations in a step than the
// tight solve: its last digits cost at most the one correction after the residual test.
TEST(StoppingRule, DefaultMatchesTightSolve) {
  struct Stop {
    TestScene scene;
    const char* what;
  };
  const Stop cases[] = {
      {testing::S1("gerstmayr_irschik", 16, 10.0, 10, 1e3), "S1 gerstmayr_irschik EA L^2/EI = 1e3"},
      {testing::S1("gerstmayr_irschik", 16, 10.0, 10, 1e5), "S1 gerstmayr_irschik EA L^2/EI = 1e5"},
      {testing::S1("chord_frame", 16, 10.0, 10, 1e3), "S1 chord_frame EA L^2/EI = 1e3"},
      {testing::S2("berzeri_shabana", 32, 1.0, 8, 1e3), "S2 berzeri_shabana EA L^2/EI = 1e3"},
  };
  for (const Stop& c : cases) {
    const Model model = BuildModel(c.scene);
    StaticOptions tight = c.scene.analysis;
    tight.tolerance = 1e-15;
    const StaticSummary by_default = SolveStatic(model, c.scene.analysis);
    const StaticSummary converged = SolveStatic(model, tight);
    ASSERT_TRUE(by_default.usable()) << c.what << ": " << by_default.message;
    ASSERT_TRUE(converged.usable()) << c.what << ": " << converged.message;
    ASSERT_EQ(by_default.path.size(), converged.path.size()) << c.what;
    const Eigen::VectorXd scale = model.StepScale();
    double worst = 0;
    for (size_t k = 0; k < by_default.path.size(); ++k) {
      ASSERT_EQ(by_default.path[k].load_factor, converged.path[k].load_factor) << c.what;
      worst =
          std::max(worst, (by_default.path[k].q - converged.path[k].q).cwiseQuotient(scale).lpNorm<Eigen::Infinity>());
      EXPECT_LE(by_default.path[k].iterations, converged.path[k].iterations) << c.what << " point " << k;
    }
    EXPECT_LE(worst, 1e-12) << c.what;
    std::printf("%s: default %.1e from the converged path, %d iterations (tolerance 1e-15: %d)\n", c.what, worst,
                by_default.iterations, converged.iterations);
  }
}

// The first load step starts from the reference along its tangent K^-1 Q, from the
// factorization the reference's inertia needs: under a tip load so small that the response is
// linear to round-off (alpha = 1e-9: the nonlinear part is ~alpha^2 of it), that start is the
// answer, and Newton's first correction confirms it (from the reference it would take two).
// Cubic elements are exact for the linear tip deflection w = P L^3 / (3 EI) = alpha L / 3.
TEST(LoadPath, FirstStepStartsAlongTheReferenceTangent) {
  constexpr double alpha = 1e-9;
  const TestScene scene = testing::S1("gerstmayr_irschik", 8, alpha, 1);
  const Model model = BuildModel(scene);
  const StaticSummary summary = SolveStatic(model, scene.analysis);
  ASSERT_TRUE(summary.usable()) << summary.message;
  EXPECT_EQ(summary.iterations, 1);
  const Eigen::VectorXd x = model.Expand(summary.q(), 1.0);
  const double w = x(model.RawIndex(0, 8, 1)) - model.reference()(model.RawIndex(0, 8, 1));
  // Round-off of a solve with cond(K) ~ 1e9 (EA L^2/EI = 1e7, 8 elements): ~1e-7 of w.
  EXPECT_NEAR(w / (-alpha / 3), 1, 1e-6);
}

// Later steps start on the cubic Hermite through the last two points and their tangents:
// on the tip load 3 EI/L^2 in 10 steps at EA L^2/EI = 4800 (the peer scene of
// benchmarks/peer_scenes.py) Newton takes 38 iterations (the secant took 50), to the same
// tip as a path in 40 steps (the path is followed to the tolerance, whatever its start).
TEST(LoadPath, LaterStepsStartOnTheHermitePredictor) {
  const TestScene ten = testing::S1("gerstmayr_irschik", 16, 3.0, 10, 4800);
  TestScene forty = ten;
  forty.analysis.load_steps = 40;
  const Model model = BuildModel(ten);
  const StaticSummary a = SolveStatic(model, ten.analysis), b = SolveStatic(model, forty.analysis);
  ASSERT_TRUE(a.usable()) << a.message;
  ASSERT_TRUE(b.usable()) << b.message;
  EXPECT_LE(a.iterations, 40);
  EXPECT_LE((a.q() - b.q()).cwiseQuotient(model.StepScale()).lpNorm<Eigen::Infinity>(), 1e-12);
}

}  // namespace
}  // namespace ancf
