// Linear buckling of straight columns (gerstmayr_irschik) against closed forms
// (docs/eigen-analyses.md, "Buckling"). Under a compressive dead end load P the column stays
// straight and uniformly stretched, s0 = 1 - lambda P/EA (exact in the cubic Hermite field),
// and the second variation along that path is
//     int EA da^2 + (EI / s0^2) dw''^2 - (lambda P / s0) dw'^2,
// so K_B = dK/dlambda at lambda = 0 is int (2 EI P/EA) dw''^2 - P dw'^2 and the linear
// buckling load is N_lin = P_E / (1 - 2 P_E/EA), P_E = pi^2 EI / (K_eff L)^2 the Euler load.
// The bifurcation along the nonlinear path is N s0 = P_E.

#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include <ancf/input_error.h>
#include <ancf/solvers/buckling.h>
#include <ancf/solvers/static_solver.h>

#include "static_test_scenes.h"

namespace ancf {
namespace {

using testing::BuildModel;
using testing::TestScene;

constexpr double kEA = 1e3;  // 2 P_E / EA from 5e-3 (cantilever) to 8e-2 (clamped-clamped)

struct Column {
  const char* name;
  double euler;  // P_E L^2 / EI
};
// kL = 4.493409457909064 (tan x = x) for clamped-pinned.
const Column kColumns[] = {{"clamped_free", M_PI* M_PI / 4},
                           {"pinned_pinned", M_PI* M_PI},
                           {"clamped_pinned", 4.493409457909064 * 4.493409457909064},
                           {"clamped_clamped", 4 * M_PI* M_PI}};

SupportSpec Fixed(SupportSpec::Type type, int node, std::vector<int> coordinates, const std::string& path) {
  SupportSpec support;
  support.type = type;
  support.node = {0, node, path};
  support.coordinates = std::move(coordinates);
  support.path = path;
  return support;
}

// L = EI = 1, the unit compressive load P = 1 along -x at the end node, EA = ea: load
// factors are loads in EI/L^2.
TestScene ColumnScene(const std::string& name, int elements, double ea, double load = 1) {
  TestScene scene = testing::Cantilever("gerstmayr_irschik", elements, ea, 1.0);
  scene.supports.clear();
  const bool pinned_start = name == "pinned_pinned";
  scene.supports.push_back(
      Fixed(pinned_start ? SupportSpec::Type::kPin : SupportSpec::Type::kClamp, 0, {}, "supports[0]"));
  if (name != "clamped_free") {
    std::vector<int> end = {kY};
    if (name == "clamped_clamped") end.push_back(kSlopeY);
    scene.supports.push_back(Fixed(SupportSpec::Type::kFixed, elements, end, "supports[1]"));
  }
  LoadSpec push;
  push.node = {0, elements, "loads[0]"};
  push.value = Eigen::Vector2d(-load, 0);
  push.path = "loads[0]";
  scene.loads.push_back(push);
  return scene;
}

double Linear(double euler, double ea) {
  return euler / (1 - 2 * euler / ea);
}

// The four columns at 160 elements (the discretization error falls as h^4: 7e-6 at 24
// elements, 4.8e-7 at 48, ~3e-9 here), to 1e-8 at EA L^2/EI = 1e5, where the extensibility
// correction 2 P_E/EA (5e-5 to 8e-4) is four orders above the bound. At EA = 1e3 (correction
// 5e-3 to 8e-2) the difference K_B's round-off, which grows as the bending stiffness EI/EA
// does, leaves 1e-7 (buckling.cc, PathDerivative): bound 2e-7.
TEST(Buckling, EulerColumnsMatchTheLinearClosedForm) {
  for (const Column& c : kColumns) {
    for (const double ea : {kEA, 1e5}) {
      const Model model = BuildModel(ColumnScene(c.name, 160, ea));
      const Buckling b = ComputeBuckling(model, model.ReferenceDofs(), 0.0);
      const double exact = Linear(c.euler, ea);
      const double error = std::abs(b.load_factors(0) - exact) / exact;
      std::printf("%s EA %g: 160 elements, %.12f, closed form %.12f, relative error %.2e (2 P_E/EA %.1e)\n", c.name, ea,
                  b.load_factors(0), exact, error, 2 * c.euler / ea);
      EXPECT_LT(error, ea == kEA ? 2e-7 : 1e-8) << c.name;
      EXPECT_EQ(b.method, "sparse");
    }
  }
}

// About a preload lambda_p the linearization starts closer to the bifurcation: lambda_p + mu
// tends to N_b (N_b s0 = P_E) with an error falling like (N_b - lambda_p)^2.
TEST(Buckling, PreloadApproachesTheBifurcation) {
  const double euler = M_PI * M_PI;
  const double bifurcation = kEA / 2 * (1 - std::sqrt(1 - 4 * euler / kEA));  // N (1 - N/EA) = P_E
  double previous = 0, last_fraction = 0;
  for (const double fraction : {0.0, 0.5, 0.9}) {
    const double preload = fraction * bifurcation;
    TestScene scene = ColumnScene("pinned_pinned", 24, kEA, 1.0);
    const Model model = BuildModel(scene);
    TestScene loaded = ColumnScene("pinned_pinned", 24, kEA, std::max(preload, 1e-300));
    const Model preloaded = BuildModel(loaded);
    const StaticSummary path = SolveStatic(preloaded, loaded.analysis);
    ASSERT_TRUE(path.usable());
    const Buckling b = ComputeBuckling(model, path.q(), preload);
    const double error = std::abs(b.load_factors(0) - bifurcation) / bifurcation;
    std::printf("preload %.3f N_b: lambda_p + mu = %.12f, N_b = %.12f, relative error %.2e\n", fraction,
                b.load_factors(0), bifurcation, error);
    if (fraction > 0) {
      const double expected = std::pow((1 - fraction) / (1 - last_fraction), 2);  // measured 0.2497, 0.0402
      EXPECT_NEAR(error / previous, expected, 0.1 * expected) << fraction;
    }
    previous = error;
    last_fraction = fraction;
  }
}

// Sparse (Spectra's buckling mode) against dense on 100 elements (400 dofs): the same four
// factors and shapes up to sign. Bound 1e-8: the dense solver reduces through the Cholesky
// factor of K_A (condition ~1e10 here), measured 3e-9 apart.
TEST(Buckling, SparseMatchesDense) {
  for (const char* name : {"clamped_free", "clamped_clamped"}) {
    const Model model = BuildModel(ColumnScene(name, 100, kEA));
    BucklingOptions options;
    options.method = EigenMethod::kDense;
    const Buckling dense = ComputeBuckling(model, model.ReferenceDofs(), 0.0, options);
    options.method = EigenMethod::kAuto;
    const Buckling sparse = ComputeBuckling(model, model.ReferenceDofs(), 0.0, options);
    EXPECT_EQ(sparse.method, "sparse");
    ASSERT_EQ(sparse.factors.size(), 4);
    ASSERT_EQ(dense.factors.size(), 4);
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(sparse.factors(k), dense.factors(k), 1e-8 * dense.factors(k)) << name << " " << k;
      EXPECT_NEAR(std::abs(sparse.shapes.col(k).normalized().dot(dense.shapes.col(k).normalized())), 1, 1e-6);
    }
    EXPECT_EQ(sparse.reversed, dense.reversed);
  }
}

TEST(Buckling, RefusesWhatItCannotAnalyze) {
  TestScene scene = ColumnScene("clamped_free", 4, kEA);
  scene.loads[0].type = LoadSpec::Type::kFollower;
  const Model follower = BuildModel(scene);
  EXPECT_THROW(
      try { ComputeBuckling(follower, follower.ReferenceDofs(), 0.0); } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("loads[0]: a follower load", 0), 0u) << e.what();
        throw;
      },
      InputError);
  scene.loads.clear();
  const Model unloaded = BuildModel(scene);
  EXPECT_THROW(ComputeBuckling(unloaded, unloaded.ReferenceDofs(), 0.0), InputError);
  // Past the Euler load the base state is unstable: refused, saying so.
  TestScene past = ColumnScene("pinned_pinned", 8, kEA, 1.5 * M_PI * M_PI);
  const Model model = BuildModel(past);
  const StaticSummary path = SolveStatic(model, past.analysis);
  ASSERT_TRUE(path.usable());
  try {
    ComputeBuckling(model, path.q(), 1.0);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("1 unstable modes: the state is not stable"), std::string::npos) << e.what();
  }
}

// A closed ring of radius R (one arc of 2 pi, its ends joined rigidly) under dead radial nodal
// loads q R dtheta per node: for the inextensible ring the lowest buckling load is
// q_cr = 4 EI/R^3 (loads that keep their direction; Timoshenko & Gere, Theory of Elastic
// Stability, 7.5), in the ovalizing mode n = 2. Supports hold the tangential displacement at
// theta = 0, pi/2, pi, 3 pi/2, where the n = 2 mode (w = cos 2 theta, v = -sin(2 theta)/2) has
// none: they remove the rigid motions and leave that mode free.
TestScene Ring(int elements, double ea) {
  TestScene scene;
  BeamSpec ring;
  ring.name = "ring";
  ring.path = "beams[0]";
  ring.shape = BeamSpec::Shape::kArc;
  ring.start = Eigen::Vector2d(1, 0);
  ring.direction = Eigen::Vector2d(0, 1);
  ring.radius = 1;
  ring.angle = 2 * M_PI;
  ring.elements = elements;
  ring.section.EA = ea;
  ring.section.EI = 1;
  ring.section.formulation = "gerstmayr_irschik";
  ring.section.quadrature = "lobatto_3_3";  // no membrane locking on curved beams
  scene.beams.push_back(ring);
  JointSpec closure;
  closure.type = JointSpec::Type::kRigid;
  closure.a = {0, elements, "joints[0].nodes[0]"};
  closure.b = {0, 0, "joints[0].nodes[1]"};
  closure.path = "joints[0]";
  scene.joints.push_back(closure);
  for (int k = 0; k < 4; ++k) {
    const std::string path = "supports[" + std::to_string(k) + "]";
    scene.supports.push_back(Fixed(SupportSpec::Type::kFixed, k * elements / 4, {k % 2 == 0 ? kY : kX}, path));
  }
  for (int node = 0; node < elements; ++node) {
    const double theta = 2 * M_PI * node / elements;
    LoadSpec load;
    load.node = {0, node, "loads[" + std::to_string(node) + "]"};
    load.value = -2 * M_PI / elements * Eigen::Vector2d(std::cos(theta), std::sin(theta));  // q = 1
    load.path = load.node.path;
    scene.loads.push_back(load);
  }
  return scene;
}

// The discrete ring converges to 4 EI/R^3 with an extensibility offset that scales as
// EI/(EA R^2): measured q_cr R^3/EI - 4 relative at 16, 32, 64 elements: 4.1e-4, 7.8e-4,
// 8.0e-4 for EA R^2/EI = 1e4 (the offset ~8 EI/(EA R^2) reached), -3.8e-4, -1.5e-5, 6.6e-6
// for 1e6 (offset 8e-6, discretization ~1.5e-6 at 64). Bounds at 64 elements: 1e-3 and 2e-5.
TEST(Buckling, RingUnderDeadRadialLoads) {
  for (const double ea : {1e4, 1e6}) {
    const Model model = BuildModel(Ring(64, ea));
    const Buckling b = ComputeBuckling(model, model.ReferenceDofs(), 0.0);
    const double error = std::abs(b.load_factors(0) / 4 - 1);
    std::printf("ring EA R^2/EI %g, 64 elements: q_cr R^3/EI = %.10f, relative to 4: %.2e\n", ea, b.load_factors(0),
                error);
    EXPECT_LT(error, ea == 1e4 ? 1e-3 : 2e-5);
  }
}
}  // namespace
}  // namespace ancf
