// The static solvers on stiff and extreme cases, and how they fail: slenderness up to
// EA L^2/EI = 1e9, tip loads up to alpha = 100, 10 000 elements, displacement control,
// mechanisms, and steps that cannot converge.

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include <ancf/input_error.h>
#include <ancf/model/model.h>
#include <ancf/solvers/static_solver.h>

#include "assembly/force_assembler.h"
#include "static_test_scenes.h"

namespace ancf {

using testing::BuildModel;
using testing::TestScene;
namespace {

constexpr double kW3 = 0.6032534411;  // S1 w/L at alpha = 3
constexpr double kU3 = 0.2544201846;

Eigen::Vector2d TipDisplacement(const Model& model, const StaticSummary& summary) {
  const int v = model.RawIndex(NodeRef{0, model.beams()[0].elements, "tip"}, 0);
  return model.Expand(summary.q(), summary.load_factor).segment<2>(v) - model.reference().segment<2>(v);
}

// Every slenderness from 1e2 to 1e9 converges with both solvers (the chord-frame model from
// 1e3: see the next test), and Ceres and Newton agree to 1e-6 L. Against the inextensible
// reference the error holds three parts, each bounded here:
//  - the 64-element mesh error (5.1e-5 chord_frame, 2.5e-7 berzeri_shabana, 3e-8 g.-i.);
//  - the axial effect, of order alpha / (EA L^2/EI) (measured 1.5x that for the Green
//    strain, 3.4x for the chord-frame theory, whose extensible response differs most);
//  - membrane locking of the Gauss rules from 1e7 on: their axial points leave a bent mesh
//    too few ways to bend without stretching, so the answer tends to a stiffer, locked one
//    (1.1e-5 L at 1e9 for both Gauss formulations, 5.6e-5 chord_frame; docs/locking-study.md).
//    The lobatto_3_3 rules do not lock: their error stays that of the mesh.
// It was once taken for round-off (~eps (EA L^2/EI) n L = 1.4e-5 L at 1e9); the Lobatto
// rules on the same absolute coordinates show round-off is far below it.
TEST(StaticExtreme, SlendernessFrom1e2To1e9) {
  const std::pair<const char*, const char*> rules[] = {{"chord_frame", "exact"},
                                                       {"gerstmayr_irschik", "gauss_5_3"},
                                                       {"gerstmayr_irschik", "lobatto_3_3"},
                                                       {"berzeri_shabana", "gauss_5_3"},
                                                       {"berzeri_shabana", "lobatto_3_3"}};
  for (const auto& [formulation, rule] : rules) {
    const bool chord = std::string(formulation) == "chord_frame";
    const bool lobatto = std::string(rule) == "lobatto_3_3";
    const double mesh_error = chord ? 1e-4 : (lobatto ? 1e-7 : 1e-6);  // lobatto measured <= 3.1e-9 at 1e9
    for (double ratio : {1e2, 1e3, 1e5, 1e7, 1e9}) {
      if (chord && ratio < 1e3) continue;
      const double locking = lobatto || ratio < 1e7 ? 0 : (chord ? 1e-4 : 3e-5);
      const double bound = mesh_error + (chord ? 4 : 2) * 3.0 / ratio + locking;
      TestScene scene = testing::S1(formulation, 64, 3.0, 1, ratio);
      scene.beams[0].section.quadrature = rule;
      const Model model = BuildModel(scene);
      const StaticSummary newton = SolveStatic(model, scene.analysis);
      char what_buffer[96];
      std::snprintf(what_buffer, sizeof what_buffer, "%s/%s EA L^2/EI = %.0e", formulation, rule, ratio);
      const std::string what = what_buffer;
      ASSERT_TRUE(newton.usable()) << what << ": " << newton.BriefReport();
      const Eigen::Vector2d tip = TipDisplacement(model, newton);
      std::printf("%-40s tip w/L error %.1e (bound %.1e)\n", what.c_str(), std::abs(-tip.y() - kW3), bound);
      EXPECT_NEAR(-tip.y(), kW3, bound) << what;
      scene.analysis.solver = StaticOptions::Solver::kCeres;
      const StaticSummary ceres = SolveStatic(model, scene.analysis);
      ASSERT_TRUE(ceres.usable()) << what << ": " << ceres.BriefReport();
      EXPECT_LE((TipDisplacement(model, ceres) - tip).norm(), 1e-6) << what;
    }
  }
}

// The seed's chord-frame model on a stubby beam (EA L^2/EI = 100, elements far shorter than
// thick): its discrete equilibrium path has a limit point near alpha = 1.63 that the
// inextensible and the Gauss models do not have. Newton stops there loudly, calling it a
// limit point and keeping the path up to it, rather than jumping to another branch. (Whether
// it sees a zero pivot or just fails to converge there depends on the factorization's
// ordering: singular with AMD, not converged with the natural order.)
TEST(StaticExtreme, ChordFrameOnStubbyBeamStopsAtItsLimitPoint) {
  TestScene scene = testing::S1("chord_frame", 64, 3.0, 1, 1e2);
  const Model model = BuildModel(scene);
  const StaticSummary summary = SolveStatic(model, scene.analysis);
  EXPECT_FALSE(summary.usable()) << summary.message;
  EXPECT_NE(summary.message.find("limit point"), std::string::npos) << summary.message;
  EXPECT_NEAR(summary.load_factor, 0.5436, 5e-3);
  EXPECT_GT(summary.steps, 1);
}

// alpha = 100 in 10 requested steps: the adaptive steps get there, and the answer is
// mesh-converged (64 vs 128 elements within 1e-4 L: measured 3.3e-5, the curvature
// concentrating at the root); the tip rotation approaches, but stays below, pi/2.
TEST(StaticExtreme, TipLoadAlpha100WithAdaptiveSteps) {
  Eigen::Vector2d tips[2];
  double rotation = 0;
  for (int k = 0; k < 2; ++k) {
    TestScene scene = testing::S1("gerstmayr_irschik", 64 << k, 100.0, 10);
    const Model model = BuildModel(scene);
    const StaticSummary summary = SolveStatic(model, scene.analysis);
    ASSERT_TRUE(summary.usable()) << summary.BriefReport();
    tips[k] = TipDisplacement(model, summary);
    const Eigen::Vector2d s = summary.q().tail<2>();
    rotation = std::atan2(-s.y(), s.x());
  }
  EXPECT_LE((tips[0] - tips[1]).norm(), 1e-4);
  EXPECT_GT(rotation, 1.5);
  EXPECT_LT(rotation, M_PI / 2);
  EXPECT_GT(-tips[1].y(), 0.85);  // w/L grows monotonically with alpha: 0.81 at alpha = 10
}

// Two full turns with Ceres too (the Newton path is in static_solver_test).
TEST(StaticExtreme, CeresRollsUpTwoTurns) {
  TestScene scene = testing::S2("gerstmayr_irschik", 32, 2.0, 16);
  scene.analysis.solver = StaticOptions::Solver::kCeres;
  const Model model = BuildModel(scene);
  const StaticSummary summary = SolveStatic(model, scene.analysis);
  ASSERT_TRUE(summary.usable()) << summary.BriefReport();
  // k = 2: the tip is back at the root; 32 gerstmayr_irschik elements are within 2e-4 L.
  EXPECT_LE(TipDisplacement(model, summary).norm() - 1.0, 2e-4);
  EXPECT_GE(TipDisplacement(model, summary).norm() - 1.0, -2e-4);
}

// 10 000 elements (40 000 dofs): converges, and the answer is as accurate as the reference
// digits allow (mesh error ~1e-14, axial effect 3e-7 L at EA L^2/EI = 1e7).
TEST(StaticExtreme, TenThousandElements) {
  TestScene scene = testing::S1("gerstmayr_irschik", 10000, 3.0, 1);
  const Model model = BuildModel(scene);
  const StaticSummary summary = SolveStatic(model, scene.analysis);
  ASSERT_TRUE(summary.usable()) << summary.BriefReport();
  const Eigen::Vector2d tip = TipDisplacement(model, summary);
  EXPECT_NEAR(-tip.y(), kW3, 1e-6);
  EXPECT_NEAR(-tip.x(), kU3, 1e-6);
}

// Driving the tip to the alpha = 3 deflection reproduces the alpha = 3 load as the reaction
// (64 gerstmayr_irschik elements: the deflection error 3e-8 maps to ~1e-7 in alpha).
TEST(StaticExtreme, DisplacementControlReportsTheReaction) {
  TestScene scene = testing::Cantilever("gerstmayr_irschik", 64, 1e7, 1.0);
  scene.driven = testing::Driven(testing::Tip(scene), kY, -kW3);
  scene.analysis.load_steps = 4;
  const Model model = BuildModel(scene);
  const StaticSummary summary = SolveStatic(model, scene.analysis);
  ASSERT_TRUE(summary.usable()) << summary.BriefReport();
  const ForceAssembler system(model);
  // The force the constraint applies on the tip: the tip load that gives this deflection.
  EXPECT_NEAR(system.DrivenReaction(summary.q(), 1.0), -3.0, 1e-5);
  EXPECT_NEAR(-TipDisplacement(model, summary).x(), kU3, 1e-6);
}

// A beam held by a pin only can rotate freely: the tangent is singular, and the solver says
// so, naming a coordinate, instead of returning a number.
TEST(StaticFailure, MechanismIsNamedSingular) {
  TestScene scene = testing::S1("chord_frame", 8, 1.0, 1);
  scene.supports[0].type = SupportSpec::Type::kPin;
  const Model model = BuildModel(scene);
  const StaticSummary summary = SolveStatic(model, scene.analysis);
  EXPECT_EQ(summary.status, SolveStatus::kSingular);
  EXPECT_NE(summary.message.find("the tangent is singular at beam \"cantilever\" node"), std::string::npos)
      << summary.message;
  EXPECT_NE(summary.message.find("mechanism or lacks supports"), std::string::npos);
  EXPECT_EQ(summary.load_factor, 0.0);
  EXPECT_EQ(summary.path.size(), 1u);  // the reference state, kept
}

// A step that cannot converge within its iterations at the smallest step stops the path
// with the load factor reached and the residual; every converged step is kept.
TEST(StaticFailure, NonConvergenceKeepsWhatWasComputed) {
  TestScene scene = testing::S1("chord_frame", 16, 100.0, 4);
  scene.analysis.max_iterations = 3;
  scene.analysis.min_step = 0.05;
  const Model model = BuildModel(scene);
  const StaticSummary summary = SolveStatic(model, scene.analysis);
  EXPECT_EQ(summary.status, SolveStatus::kNotConverged);
  EXPECT_LT(summary.load_factor, 1.0);
  EXPECT_EQ(summary.path.back().load_factor, summary.load_factor);
  EXPECT_EQ(static_cast<int>(summary.path.size()), summary.steps + 1);
  EXPECT_NE(summary.message.find("Newton did not converge in 3 iterations"), std::string::npos) << summary.message;
  EXPECT_NE(summary.message.find("last converged load factor"), std::string::npos);
}

// Ceres minimizes a potential, and a follower force has none: refused, naming the load.
TEST(StaticFailure, CeresRefusesFollowerLoads) {
  TestScene scene = testing::S1("chord_frame", 8, 1.0, 1);
  scene.loads[0].type = LoadSpec::Type::kFollower;
  scene.analysis.solver = StaticOptions::Solver::kCeres;
  const Model model = BuildModel(scene);
  try {
    SolveStatic(model, scene.analysis);
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              "loads[0]: a follower load has no potential, so the ceres solver (which minimizes "
              "the total potential energy) cannot take it; use \"solver\": \"newton\"");
  }
}

// A follower tip force normal to the tip, f_n = -alpha EI/L^2 (turning with the tip), and
// the dead load of the same size: the follower bends the beam further, since it stays
// normal to the tip instead of turning toward the beam's axis.
TEST(StaticFollower, NormalFollowerBendsMoreThanDeadLoad) {
  TestScene dead = testing::S1("gerstmayr_irschik", 32, 3.0, 4);
  TestScene follower = dead;
  follower.loads[0].type = LoadSpec::Type::kFollower;  // value (0, -3): normal component
  const Model dead_model = BuildModel(dead), follower_model = BuildModel(follower);
  const StaticSummary a = SolveStatic(dead_model, dead.analysis);
  const StaticSummary b = SolveStatic(follower_model, follower.analysis);
  ASSERT_TRUE(a.usable() && b.usable()) << a.BriefReport() << b.BriefReport();
  const Eigen::Vector2d s_dead = a.q().tail<2>(), s_follower = b.q().tail<2>();
  EXPECT_GT(std::atan2(-s_follower.y(), s_follower.x()), std::atan2(-s_dead.y(), s_dead.x()) + 0.1);
}

}  // namespace
}  // namespace ancf
