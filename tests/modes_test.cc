// Small vibrations about the straight reference against Euler-Bernoulli theory (S3 of
// docs/reference-problems.md): omega_n = (beta_n L)^2 sqrt(EI / (rhoA L^4)).

#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include <ancf/input_error.h>
#include <ancf/model/model.h>
#include <ancf/solvers/modes.h>
#include <ancf/solvers/static_solver.h>

#include "assembly/mass_matrix.h"
#include "static_test_scenes.h"

namespace ancf {

using testing::BuildModel;
using testing::TestScene;
namespace {

enum class Supports { kClampedFree, kFreeFree, kPinnedPinned };

struct Case {
  const char* name;
  Supports supports;
  double beta_L[4];
  int rigid_modes;
};

const Case kCases[] = {
    {"clamped_free", Supports::kClampedFree, {1.87510406871, 4.69409113297, 7.85475743824, 10.9955407349}, 0},
    {"free_free", Supports::kFreeFree, {4.73004074486, 7.85320462410, 10.9956078380, 14.1371654913}, 3},
    {"pinned_pinned", Supports::kPinnedPinned, {M_PI, 2 * M_PI, 3 * M_PI, 4 * M_PI}, 0},
};

SupportSpec Support(SupportSpec::Type type, int node, const std::string& path) {
  SupportSpec support;
  support.type = type;
  support.node.node = node;
  support.node.path = path;
  support.path = path;
  return support;
}

TestScene Beam(const std::string& formulation, int elements, Supports supports) {
  // L = 1, EI = 1, rhoA = 1: omega_n = (beta_n L)^2. EA = 1e6 puts the first axial mode
  // (pi/2 sqrt(EA/rhoA) = 1571) above the fourth bending mode (clamped-free: 121).
  TestScene scene = testing::Cantilever(formulation, elements, 1e6, 1.0);
  scene.beams[0].section.rhoA = 1.0;
  scene.supports.clear();
  if (supports == Supports::kClampedFree) {
    scene.supports.push_back(Support(SupportSpec::Type::kClamp, 0, "supports[0]"));
  } else if (supports == Supports::kPinnedPinned) {
    scene.supports.push_back(Support(SupportSpec::Type::kPin, 0, "supports[0]"));
    scene.supports.push_back(Support(SupportSpec::Type::kPin, elements, "supports[1]"));
  }
  return scene;
}

class Frequencies : public ::testing::TestWithParam<Case> {};

// Consistent-mass cubic Hermite elements converge at h^4 in the frequencies: the relative
// error measured here is 6.9e-4 (beta_n h)^4 for every mode, support and formulation (about
// the straight state their tangents are the same Hermite bending matrix), so the bound is
// 1e-3 (beta_n L / N)^4. Rigid modes come out at sqrt(eps |M^-1 K|) ~ 2e-4, bound 1e-2.
TEST_P(Frequencies, MatchEulerBernoulli) {
  const Case& c = GetParam();
  for (const char* formulation : {"chord_frame", "gerstmayr_irschik", "berzeri_shabana"}) {
    const Model model = BuildModel(Beam(formulation, 16, c.supports));
    const Modes modes = ComputeModes(model, model.ReferenceDofs(), 0.0);
    for (int k = 0; k < c.rigid_modes; ++k) {
      EXPECT_LT(std::abs(modes.omega(k)), 1e-2) << "rigid mode " << k;
      EXPECT_EQ(modes.kinds[k], ModeKind::kRigidBody) << "rigid mode " << k;
    }
    for (int n = 0; n < 4; ++n) {
      EXPECT_EQ(modes.kinds[c.rigid_modes + n], ModeKind::kVibration) << "mode " << n + 1;
      const double exact = c.beta_L[n] * c.beta_L[n];
      const double error = std::abs(modes.omega(c.rigid_modes + n) - exact) / exact;
      std::printf("%s %s mode %d: omega %.10f, exact %.10f, relative error %.2e\n", c.name, formulation, n + 1,
                  modes.omega(c.rigid_modes + n), exact, error);
      EXPECT_LT(error, 1e-3 * std::pow(c.beta_L[n] / 16, 4)) << formulation << " mode " << n + 1;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(S3, Frequencies, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

// Halving the elements divides the fourth clamped-free frequency's error by about 16.
TEST(Modes, ConvergeAtFourthOrder) {
  double errors[2];
  for (int k = 0; k < 2; ++k) {
    const Model model = BuildModel(Beam("gerstmayr_irschik", 8 << k, Supports::kClampedFree));
    const double exact = std::pow(10.9955407349, 2);
    errors[k] = std::abs(ComputeModes(model, model.ReferenceDofs(), 0.0).omega(3) - exact) / exact;
  }
  std::printf("clamped-free mode 4: errors %.3e (8), %.3e (16), order %.2f\n", errors[0], errors[1],
              std::log2(errors[0] / errors[1]));
  EXPECT_GT(errors[0] / errors[1], 12.0);
  EXPECT_LT(errors[0] / errors[1], 20.0);
}

// Tension stiffens the bending modes: a pinned-pinned string-beam under axial tension N has
// omega_1^2 = (pi/L)^4 EI/rhoA + (pi/L)^2 N/rhoA (exact for a sinusoidal mode).
TEST(Modes, AxialTensionStiffensBending) {
  TestScene scene = Beam("gerstmayr_irschik", 16, Supports::kPinnedPinned);
  scene.supports[1].type = SupportSpec::Type::kFixed;  // right end: y fixed, x free
  scene.supports[1].coordinates = {kY};
  LoadSpec pull;
  pull.node = {0, 16, "loads[0]"};
  pull.value = Eigen::Vector2d(20.0, 0);  // N = 20 EI/L^2
  scene.loads.push_back(pull);
  const Model model = BuildModel(scene);
  const StaticSummary stretched = SolveStatic(model, scene.analysis);
  ASSERT_TRUE(stretched.usable()) << stretched.BriefReport();
  const Modes modes = ComputeModes(model, stretched.q(), 1.0);
  // The string stretches by N/EA = 2e-5: the length and rhoA per length change at that order.
  const double exact = std::sqrt(std::pow(M_PI, 4) + M_PI * M_PI * 20.0);
  EXPECT_NEAR(modes.omega(0), exact, 1e-4 * exact);
}

// Past the Euler load the straight column is an equilibrium, but not a stable one: about the
// pinned-pinned column under P = 1.5 pi^2 EI/L^2, omega_1^2 = (pi/L)^4 EI/rhoA - (pi/L)^2 P/rhoA
// = -0.5 pi^4 is reported as it is, an unstable mode (omega_1 = -sqrt(0.5) pi^2, never clamped
// to 0), and omega_2^2 = 16 pi^4 - 6 pi^4 = 10 pi^4 vibrates (same bound as above: the column
// shortens by P/EA).
TEST(Modes, CompressionPastTheEulerLoadIsAnUnstableMode) {
  TestScene scene = Beam("gerstmayr_irschik", 16, Supports::kPinnedPinned);
  scene.supports[1].type = SupportSpec::Type::kFixed;  // right end: y fixed, x free
  scene.supports[1].coordinates = {kY};
  LoadSpec push;
  push.node = {0, 16, "loads[0]"};
  push.value = Eigen::Vector2d(-1.5 * M_PI * M_PI, 0);
  scene.loads.push_back(push);
  const Model model = BuildModel(scene);
  const StaticSummary compressed = SolveStatic(model, scene.analysis);
  ASSERT_TRUE(compressed.usable()) << compressed.BriefReport();
  const Modes modes = ComputeModes(model, compressed.q(), 1.0);
  const double pi2 = M_PI * M_PI;
  EXPECT_EQ(modes.kinds[0], ModeKind::kUnstable);
  EXPECT_NEAR(modes.omega_squared(0), -0.5 * pi2 * pi2, 1e-4 * 0.5 * pi2 * pi2);
  EXPECT_NEAR(modes.omega(0), -std::sqrt(0.5) * pi2, 1e-4 * pi2);
  EXPECT_EQ(modes.kinds[1], ModeKind::kVibration);
  EXPECT_NEAR(modes.omega(1), std::sqrt(10.0) * pi2, 1e-4 * std::sqrt(10.0) * pi2);
}

// The sparse path (shift-invert Lanczos) against the dense one on 100 elements (404 dofs
// free-free, past the crossover): the same lowest values to 1e-9 of the largest reported
// (Lanczos converges to 1e-12; the dense solver's round-off on |omega^2| ~ 1e5 is ~1e-7
// absolute), the same shapes up to sign, the same kinds. Free-free: the three rigid modes
// must be found too (K singular: the shift lies below them); the compressed column: its
// unstable mode (omega^2 < 0: the shift moves below it).
TEST(Modes, SparseMatchesDense) {
  TestScene free = Beam("gerstmayr_irschik", 100, Supports::kFreeFree);
  TestScene column = Beam("gerstmayr_irschik", 100, Supports::kPinnedPinned);
  column.supports[1].type = SupportSpec::Type::kFixed;
  column.supports[1].coordinates = {kY};
  LoadSpec push;
  push.node = {0, 100, "loads[0]"};
  push.value = Eigen::Vector2d(-1.5 * M_PI * M_PI, 0);
  column.loads.push_back(push);
  for (TestScene* scene : {&free, &column}) {
    const Model model = BuildModel(*scene);
    StaticSummary state;  // the free beam: its reference
    PathPoint reference;
    reference.q = model.ReferenceDofs();
    state.path.push_back(reference);
    if (!scene->loads.empty()) state = SolveStatic(model, scene->analysis);
    ASSERT_FALSE(state.path.empty());
    EigenOptions options;
    options.count = 8;
    options.method = EigenMethod::kDense;
    const Modes dense = ComputeModes(model, state.q(), state.load_factor, options);
    options.method = EigenMethod::kAuto;
    const Modes sparse = ComputeModes(model, state.q(), state.load_factor, options);
    EXPECT_EQ(sparse.method, "sparse");
    ASSERT_EQ(sparse.omega_squared.size(), 8);
    EXPECT_EQ(sparse.unstable, dense.unstable);
    const double scale = dense.omega_squared.cwiseAbs().maxCoeff();
    for (int k = 0; k < 8; ++k) {
      EXPECT_EQ(sparse.kinds[k], dense.kinds[k]) << k;
      if (dense.kinds[k] == ModeKind::kRigidBody) continue;  // any basis of the rigid motions
      EXPECT_NEAR(sparse.omega_squared(k), dense.omega_squared(k), 1e-9 * scale) << k;
      EXPECT_NEAR(std::abs(sparse.shapes.col(k).dot(AssembleMassMatrix(model) * dense.shapes.col(k))), 1, 1e-6) << k;
    }
  }
}

// Rigid motions and mechanisms: two collinear beams joined by a hinge. Free, the model has
// the three rigid motions and one mechanism (the hinge folding); pinned at both far ends, no
// rigid motion is left and the hinge's transverse motion is a mechanism (zero energy to first
// order: the bars turn without stretching).
TEST(Modes, RigidBodyAndMechanism) {
  for (const bool pinned : {false, true}) {
    TestScene scene = Beam("gerstmayr_irschik", 4, Supports::kFreeFree);
    BeamSpec second = scene.beams[0];
    second.name = "second";
    second.path = "beams[1]";
    second.start = Eigen::Vector2d(1, 0);
    scene.beams.push_back(second);
    JointSpec hinge;
    hinge.type = JointSpec::Type::kRevolute;
    hinge.a = {0, 4, "joints[0].nodes[0]"};
    hinge.b = {1, 0, "joints[0].nodes[1]"};
    hinge.path = "joints[0]";
    scene.joints.push_back(hinge);
    if (pinned) {
      scene.supports.push_back(Support(SupportSpec::Type::kPin, 0, "supports[0]"));
      scene.supports.push_back(Support(SupportSpec::Type::kPin, 4, "supports[1]"));
      scene.supports[1].node.beam = 1;
    }
    const Model model = BuildModel(scene);
    const Modes modes = ComputeModes(model, model.ReferenceDofs(), 0.0);
    const int rigid = pinned ? 0 : 3;
    for (int k = 0; k < rigid; ++k) EXPECT_EQ(modes.kinds[k], ModeKind::kRigidBody) << k;
    EXPECT_EQ(modes.kinds[rigid], ModeKind::kMechanism);
    EXPECT_EQ(modes.kinds[rigid + 1], ModeKind::kVibration);
  }
}

// Lanczos cannot give every mode: asking the sparse method for more than half falls back to
// dense and says so; asking for more than there are gives all with a warning.
TEST(Modes, TooManyModesWarn) {
  const Model model = BuildModel(Beam("gerstmayr_irschik", 4, Supports::kClampedFree));
  EigenOptions options;
  options.method = EigenMethod::kSparse;
  options.count = 10;
  const Modes half = ComputeModes(model, model.ReferenceDofs(), 0.0, options);
  EXPECT_EQ(half.method, "dense");
  EXPECT_NE(half.warning.find("dense used"), std::string::npos) << half.warning;
  EXPECT_EQ(half.omega.size(), 10);
  options.count = 100;
  const Modes all = ComputeModes(model, model.ReferenceDofs(), 0.0, options);
  EXPECT_EQ(all.omega.size(), model.num_dofs());
  EXPECT_NE(all.warning.find("100 modes asked for; the model has 17 dofs, all given"), std::string::npos)
      << all.warning;
}

// The observer sees the phases and may stop the solve (the CLI's Ctrl-C): StopRun leaves
// ComputeModes as it was thrown.
TEST(Modes, ObserverSeesPhasesAndStops) {
  const Model model = BuildModel(Beam("gerstmayr_irschik", 100, Supports::kClampedFree));
  EigenOptions options;
  options.count = 4;
  int factorizations = 0;
  long steps = 0;
  options.observer = [&](const EigenProgress& p) {
    factorizations = p.factorizations;
    steps = p.operations;
    if (p.phase == "lanczos" && p.operations == 5) throw StopRun{"stop"};
  };
  EXPECT_THROW(ComputeModes(model, model.ReferenceDofs(), 0.0, options), StopRun);
  EXPECT_EQ(steps, 5);
  EXPECT_GE(factorizations, 1);
}

TEST(Modes, NeedMass) {
  TestScene scene = Beam("chord_frame", 4, Supports::kClampedFree);
  scene.beams[0].section.rhoA = 0;
  const Model model = BuildModel(scene);
  try {
    ComputeModes(model, model.ReferenceDofs(), 0.0);
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()), "beams[0].rhoA: modes and dynamics need mass: must be > 0, got 0");
  }
}

}  // namespace
}  // namespace ancf
