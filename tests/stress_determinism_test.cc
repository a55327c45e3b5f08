// Determinism (label `stress`, docs/stress-matrix.md): the same scene solved twice gives
// bit-identical results, compared with ==, not within a tolerance. Each repetition builds its
// own Model, and a different problem is solved in between, so neither state kept across
// solves (caches, statics) nor addresses, uninitialized memory or unordered containers may
// leak into the numbers. The command-line counterpart across OMP_NUM_THREADS is the CTest
// test stress_cli_output_independent_of_threads (tests/CMakeLists.txt).

#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <ancf/model/model.h>
#include <ancf/solvers/static_solver.h>

#include "static_test_scenes.h"
#include "stress_support.h"

namespace ancf {

using testing::BuildModel;
using testing::TestScene;
namespace {

// Bitwise equality: == on doubles would also accept -0 for +0.
bool SameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

StaticSummary Solve(const TestScene& scene) {
  const Model model = BuildModel(scene);
  return SolveStatic(model, scene.analysis);
}

// Something else in between: another formulation, solver and size.
void Disturb() {
  const StaticSummary other = Solve(testing::S2("berzeri_shabana", 16, 0.5, 2));
  ASSERT_TRUE(other.usable());
}

void ExpectIdentical(const StaticSummary& a, const StaticSummary& b, const std::string& what) {
  ASSERT_TRUE(a.usable()) << what << ": " << a.BriefReport();
  ASSERT_EQ(a.status, b.status) << what;
  EXPECT_EQ(a.steps, b.steps) << what;
  EXPECT_EQ(a.rejected_steps, b.rejected_steps) << what;
  EXPECT_EQ(a.iterations, b.iterations) << what;
  EXPECT_EQ(a.residual_norm, b.residual_norm) << what;
  EXPECT_EQ(a.force_scale, b.force_scale) << what;
  ASSERT_EQ(a.path.size(), b.path.size()) << what;
  for (size_t k = 0; k < a.path.size(); ++k) {
    EXPECT_EQ(a.path[k].load_factor, b.path[k].load_factor) << what << " point " << k;
    EXPECT_EQ(a.path[k].iterations, b.path[k].iterations) << what << " point " << k;
    EXPECT_TRUE(SameBits(a.path[k].q, b.path[k].q)) << what << " point " << k;
  }
}

// S1 up to alpha = 10 in 10 steps, 64 elements, every formulation, Newton; Ceres (slower)
// to alpha = 3 in 3 steps on 32 elements.
TEST(StressDeterminism, StaticPathIsBitIdentical) {
  for (const auto& formulation : AvailableFormulations()) {
    for (bool ceres : {false, true}) {
      TestScene scene =
          ceres ? testing::S1(formulation.first, 32, 3.0, 3) : testing::S1(formulation.first, 64, 10.0, 10);
      scene.beams[0].section.quadrature = formulation.second;
      if (ceres) scene.analysis.solver = StaticOptions::Solver::kCeres;
      const StaticSummary first = Solve(scene);
      Disturb();
      const StaticSummary second = Solve(scene);
      ExpectIdentical(first, second, testing::Name(formulation) + (ceres ? " ceres" : " newton"));
    }
  }
}

// A short dynamic run (the D1 pendulum, 8 elements, 0.2 s, 200 steps): every accepted state,
// positions, velocities, accelerations and time, bit-identical.
TEST(StressDeterminism, DynamicRunIsBitIdentical) {
  TestScene scene;
  BeamSpec beam;
  beam.name = "pendulum";
  beam.length = 1.2;
  beam.elements = 8;
  beam.section.EA = 1260;
  beam.section.EI = 8.505e-3;
  beam.section.rhoA = 9.972;
  beam.section.formulation = "gerstmayr_irschik";
  scene.beams.push_back(beam);
  SupportSpec pin;
  pin.type = SupportSpec::Type::kPin;
  pin.node = {0, 0, "supports[0]"};
  scene.supports.push_back(pin);
  LoadSpec gravity;
  gravity.type = LoadSpec::Type::kGravity;
  gravity.value = Eigen::Vector2d(0, -9.81);
  scene.loads.push_back(gravity);
  scene.dynamic.end_time = 0.2;
  scene.dynamic.time_step = 1e-3;
  scene.dynamic.rho_infinity = 0.8;

  auto Run = [&](std::vector<DynamicState>* states) {
    const Model model = BuildModel(scene);
    return testing::RunGeneralizedAlpha(model, scene.dynamic, [&](const DynamicState& s) { states->push_back(s); });
  };
  std::vector<DynamicState> a, b;
  const DynamicSummary first = Run(&a);
  Disturb();
  const DynamicSummary second = Run(&b);
  ASSERT_TRUE(first.usable()) << first.message;
  ASSERT_TRUE(second.usable()) << second.message;
  EXPECT_EQ(first.steps, second.steps);
  EXPECT_EQ(first.iterations, second.iterations);
  EXPECT_EQ(first.rejected_steps, second.rejected_steps);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 200u);  // the initial state and every step
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].t, b[k].t) << "state " << k;
    EXPECT_TRUE(SameBits(a[k].q, b[k].q)) << "state " << k;
    EXPECT_TRUE(SameBits(a[k].v, b[k].v)) << "state " << k;
    EXPECT_TRUE(SameBits(a[k].qdd, b[k].qdd)) << "state " << k;
  }
}

}  // namespace
}  // namespace ancf
