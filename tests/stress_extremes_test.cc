// Tip loads to alpha = 100 and two full turns, for every (formulation, rule) of
// AvailableFormulations() (label `stress`, docs/stress-matrix.md). static_extreme_test runs
// these for gerstmayr_irschik only; beyond the S1 table (alpha <= 10) the reference here is
// the inextensible elastica itself, solved independently by shooting.

#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include <ancf/element/beam_element.h>
#include <ancf/model/model.h>
#include <ancf/solvers/static_solver.h>

#include "static_test_scenes.h"
#include "stress_support.h"

namespace ancf {

using testing::BuildModel;
using testing::TestScene;
namespace {

using testing::Name;

struct Elastica {
  double u, w, theta;  // tip shortening and deflection over L, tip rotation [rad]
};

// The clamped inextensible elastica under a dead downward tip load: with phi(s) the downward
// rotation, s in [0, 1], phi'' = -alpha cos(phi), phi(0) = 0, phi'(1) = 0. Its first integral,
// phi'^2 / 2 = alpha (sin phi1 - sin phi) with phi1 = phi(1), gives the root curvature
// k = sqrt(2 alpha sin phi1), so the shot is parametrized by the tip rotation phi1 in
// (0, pi/2): phi then rises to phi1, where phi' = 0, at an arc length s* that grows with phi1
// (and turns back beyond it, swinging like a pendulum). The solution is s* = 1: bisection on
// whether phi' has reached 0 before s = 1, which is monotone in phi1 (phi'(1) itself is not,
// and shooting on it finds looped equilibria at alpha >= 30). RK4 with 4 000 steps (error
// ~1e-13 at alpha = 100).
Elastica Shoot(double alpha) {
  // True when phi' reaches 0 before s = 1 (phi1 too small); the tip state in *tip.
  auto turns_early = [alpha](double phi1, Elastica* tip) {
    constexpr int kSteps = 4000;
    const double h = 1.0 / kSteps;
    // y = (phi, phi', x, y)
    Eigen::Vector4d y(0, std::sqrt(2 * alpha * std::sin(phi1)), 0, 0);
    auto f = [alpha](const Eigen::Vector4d& s) {
      return Eigen::Vector4d(s(1), -alpha * std::cos(s(0)), std::cos(s(0)), std::sin(s(0)));
    };
    bool early = false;
    for (int i = 0; i < kSteps; ++i) {
      const Eigen::Vector4d k1 = f(y), k2 = f(y + h / 2 * k1), k3 = f(y + h / 2 * k2), k4 = f(y + h * k3);
      y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      early = early || y(1) < 0;
    }
    if (tip) *tip = {1 - y(2), y(3), y(0)};
    return early;
  };
  double lo = 0, hi = M_PI / 2;
  for (int i = 0; i < 60; ++i) {
    const double mid = (lo + hi) / 2;
    (turns_early(mid, nullptr) ? lo : hi) = mid;
  }
  Elastica tip;
  turns_early((lo + hi) / 2, &tip);
  return tip;
}

// The shooting reference reproduces the S1 table of benchmarks.md (alpha = 1..10, given to
// 10 digits) to 5e-10: it may be trusted beyond the table.
TEST(StressExtremes, ShootingReproducesTheElasticaTable) {
  constexpr double kS1[10][3] = {
      {0.05643323628, 0.3017207738, 0.4613519497}, {0.1606417208, 0.4934574804, 0.7817498316},
      {0.2544201846, 0.6032534411, 0.9860169467},  {0.3289412422, 0.6699641813, 1.121239347},
      {0.3876283607, 0.7137915236, 1.215368118},   {0.4345888287, 0.7445711489, 1.283697286},
      {0.4729274284, 0.7673690997, 1.334959857},   {0.5048277321, 0.7849823750, 1.374431507},
      {0.5318205627, 0.7990555275, 1.405465334},   {0.5549955978, 0.8106090249, 1.430285539}};
  for (int alpha = 1; alpha <= 10; ++alpha) {
    const Elastica e = Shoot(alpha);
    EXPECT_NEAR(e.u, kS1[alpha - 1][0], 5e-10) << "alpha " << alpha;
    EXPECT_NEAR(e.w, kS1[alpha - 1][1], 5e-10) << "alpha " << alpha;
    EXPECT_NEAR(e.theta, kS1[alpha - 1][2], 5e-9) << "alpha " << alpha;  // table: 10 significant digits
  }
}

// alpha = 30 and 100 in 10 requested load steps (the adaptive stepping does the rest), 128
// elements, EA L^2/EI = 1e7, every formulation, Newton: tip shortening, deflection and rotation
// against the shooting elastica. The error is the mesh's (at alpha = 100 the curvature is
// concentrated near the root: 64 against 128 elements differ by 3.3e-5 L for the Gauss models,
// 6.2e-4 L for chord_frame) plus the axial effect alpha/(EA L^2/EI) = 1e-5. Bounds: 1e-4 for
// the Gauss models, 1e-3 for chord_frame (measured: docs/stress-matrix.md).
TEST(StressExtremes, TipLoadsUpToAlpha100EveryFormulation) {
  for (double alpha : {30.0, 100.0}) {
    const Elastica reference = Shoot(alpha);
    for (const auto& formulation : AvailableFormulations()) {
      TestScene scene = testing::S1(formulation.first, 128, alpha, 10);
      scene.beams[0].section.quadrature = formulation.second;
      const Model model = BuildModel(scene);
      const StaticSummary summary = SolveStatic(model, scene.analysis);
      ASSERT_TRUE(summary.usable()) << Name(formulation) << ": " << summary.BriefReport();
      const int v = model.RawIndex(testing::Tip(scene), 0);
      const Eigen::VectorXd x = model.Expand(summary.q(), 1.0);
      const double u = 1 - x(v), w = -x(v + 1), theta = std::atan2(-x(v + 3), x(v + 2));
      const double bound = formulation.first == "chord_frame" ? 1e-3 : 1e-4;
      std::printf(
          "%-28s alpha %3.0f: u %.6f (ref %.6f) w %.6f (ref %.6f) theta %.6f (ref %.6f), %d steps %d iterations\n",
          Name(formulation).c_str(), alpha, u, reference.u, w, reference.w, theta, reference.theta, summary.steps,
          summary.iterations);
      EXPECT_NEAR(u, reference.u, bound) << Name(formulation) << " alpha " << alpha;
      EXPECT_NEAR(w, reference.w, bound) << Name(formulation) << " alpha " << alpha;
      EXPECT_NEAR(theta, reference.theta, bound) << Name(formulation) << " alpha " << alpha;
    }
  }
}

// Two full turns (S2, k = 2, 16 steps, 32 elements) with Ceres, every formulation: the tip
// back at the root within each model's 32-element mesh error (measured 4.8e-2 L chord_frame,
// 1.2e-4 .. 2.0e-4 the Gauss models; bounds 0.1 and 5e-4), and Ceres on Newton's answer to
// 1e-6 L (the agreement static_solver_test establishes on one turn).
TEST(StressExtremes, CeresRollsUpTwoTurnsEveryFormulation) {
  for (const auto& formulation : AvailableFormulations()) {
    Eigen::Vector2d tips[2];
    for (int ceres = 0; ceres < 2; ++ceres) {
      TestScene scene = testing::S2(formulation.first, 32, 2.0, 16);
      scene.beams[0].section.quadrature = formulation.second;
      if (ceres) scene.analysis.solver = StaticOptions::Solver::kCeres;
      const Model model = BuildModel(scene);
      const StaticSummary summary = SolveStatic(model, scene.analysis);
      ASSERT_TRUE(summary.usable()) << Name(formulation) << ": " << summary.BriefReport();
      const int v = model.RawIndex(testing::Tip(scene), 0);
      tips[ceres] = model.Expand(summary.q(), 1.0).segment<2>(v);
    }
    const double bound = formulation.first == "chord_frame" ? 0.1 : 5e-4;
    std::printf("%-28s two turns: |tip - root| %.2e (ceres), ceres - newton %.1e\n", Name(formulation).c_str(),
                tips[1].norm(), (tips[1] - tips[0]).norm());
    EXPECT_LE(tips[1].norm(), bound) << Name(formulation);
    EXPECT_LE((tips[1] - tips[0]).norm(), 1e-6) << Name(formulation);
  }
}

}  // namespace
}  // namespace ancf
