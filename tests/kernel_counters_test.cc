// A scene computes only what it needs (common/kernel_counters.h): a static solve never
// assembles the mass matrix, a dynamic run assembles it once (the output recorder shares the
// integrator's DynamicSystem), and the distributed-load kernel runs only for scenes with
// distributed loads or gravity.

#include "common/kernel_counters.h"

#include <gtest/gtest.h>

#include <ancf/io/dynamic_output.h>
#include <ancf/model/model.h>
#include <ancf/solvers/static_solver.h>
#include <ancf/solvers/time_integration.h>

#include "dynamics/dynamic_system.h"
#include "solvers/integrators.h"
#include "static_test_scenes.h"

namespace ancf {

using testing::BuildModel;
using testing::TestScene;
namespace {

// A pinned pendulum released from the horizontal under gravity (D1's beam, 4 elements).
TestScene Pendulum() {
  TestScene scene = testing::Cantilever("gerstmayr_irschik", 4, 0.7e6 * 0.0018, 0.7e6 * 1.215e-8, 1.2);
  scene.beams[0].section.rhoA = 5540 * 0.0018;
  scene.supports[0].type = SupportSpec::Type::kPin;
  LoadSpec gravity;
  gravity.type = LoadSpec::Type::kGravity;
  gravity.value = Eigen::Vector2d(0, -9.81);
  gravity.path = "loads[0]";
  scene.loads.push_back(gravity);
  scene.dynamic.end_time = 0.01;
  scene.dynamic.time_step = 1e-3;
  return scene;
}

TEST(KernelCounters, StaticNewtonSolveNeverAssemblesTheMassMatrix) {
  const TestScene scene = testing::S1("gerstmayr_irschik", 16, 3.0, 3);
  kernel_counters::Reset();
  const Model model = BuildModel(scene);
  const StaticSummary summary = SolveStatic(model, scene.analysis);
  ASSERT_TRUE(summary.usable()) << summary.message;
  const kernel_counters::Snapshot counts = kernel_counters::Read();
  EXPECT_EQ(counts.mass_matrix, 0);
  EXPECT_EQ(counts.damping, 0);
  // Each Newton iteration evaluates all 16 stiffness kernels once.
  EXPECT_GT(counts.hessian, 0);
  EXPECT_EQ(counts.hessian % 16, 0);
  EXPECT_EQ(counts.gradient % 16, 0);
}

TEST(KernelCounters, SceneWithoutGravityNeverCallsTheDistributedLoadKernel) {
  const TestScene scene = testing::S1("gerstmayr_irschik", 16, 3.0, 3);
  kernel_counters::Reset();
  const Model model = BuildModel(scene);
  ASSERT_TRUE(SolveStatic(model, scene.analysis).usable());
  EXPECT_EQ(kernel_counters::Read().distributed_load, 0);

  // The check can fail: with gravity, Build calls the kernel once per element.
  kernel_counters::Reset();
  const Model pendulum = BuildModel(Pendulum());
  EXPECT_EQ(kernel_counters::Read().distributed_load, 4);
}

TEST(KernelCounters, GeneralizedAlphaRunAssemblesTheMassMatrixOnce) {
  const TestScene scene = Pendulum();
  kernel_counters::Reset();
  const Model model = BuildModel(scene);
  const DynamicSystem system(model, scene.dynamic.damping);
  DynamicRecorder recorder(model, scene.output);  // as ancf dynamic runs it: the recorder shares M
  const DynamicSummary summary =
      IntegrateSystem(system, scene.dynamic, model.ReferenceDofs(), InitialVelocities(model, scene.initial),
                      [&](const DynamicState& s) { recorder.Observe(s); });
  ASSERT_TRUE(summary.usable()) << summary.message;
  ASSERT_EQ(summary.steps, 10);
  const kernel_counters::Snapshot counts = kernel_counters::Read();
  EXPECT_EQ(counts.mass_matrix, 1);
  EXPECT_GT(counts.hessian, 0);  // implicit: Newton on the exact tangent
  EXPECT_EQ(counts.damping, 0);  // no damping in the scene
}

// The explicit schemes evaluate forces only: no stiffness kernel runs (their stiffness
// estimate applies K as a difference of forces), and no damping kernel without damping.
TEST(KernelCounters, ExplicitRunsNeverEvaluateAStiffnessKernel) {
  for (auto integrator : {DynamicOptions::Integrator::kRk4, DynamicOptions::Integrator::kDopri5}) {
    TestScene scene = Pendulum();
    scene.dynamic.integrator = integrator;
    scene.dynamic.step_control = DynamicOptions::StepControl::kAutomatic;  // rk4 fixed, dopri5 error
    scene.dynamic.time_step = 1e-4;
    kernel_counters::Reset();
    const Model model = BuildModel(scene);
    const DynamicSummary summary = Integrate(model, scene.dynamic, scene.initial, [](const DynamicState&) {});
    ASSERT_TRUE(summary.usable()) << summary.message;
    const kernel_counters::Snapshot counts = kernel_counters::Read();
    EXPECT_EQ(counts.hessian, 0);
    EXPECT_EQ(counts.gradient, 4 * summary.force_evaluations);  // 4 elements per force evaluation
    EXPECT_EQ(counts.mass_matrix, 1);
    EXPECT_EQ(counts.damping, 0);
    EXPECT_EQ(counts.strain_residuals, 0);
  }
}

// Damping kernels run only when the scene sets damping, and then at every force evaluation.
TEST(KernelCounters, DampingKernelsRunOnlyWithDamping) {
  TestScene scene = Pendulum();
  scene.dynamic.damping.strain_rate = 1e-3;
  kernel_counters::Reset();
  const Model model = BuildModel(scene);
  const DynamicSummary summary = Integrate(model, scene.dynamic, scene.initial, [](const DynamicState&) {});
  ASSERT_TRUE(summary.usable()) << summary.message;
  const kernel_counters::Snapshot counts = kernel_counters::Read();
  EXPECT_GT(counts.damping, 0);
  EXPECT_EQ(counts.strain_residuals, 4 * counts.damping);
}

}  // namespace
}  // namespace ancf
