// Long runs (labels `stress` and `long`; docs/dynamics.md, "Long runs"): the soft pendulum D1
// for 100 s with every integrator at the scene's own settings (error control by default),
// and the free rotating beam D3 for 1000 s with the energy-momentum scheme. At fixed steps
// D1's whips made every implicit scheme lose its energy balance within a minute.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include <ancf/model/model.h>
#include <ancf/solvers/time_integration.h>

#include "scene_files.h"
#include "test_scene.h"

namespace ancf {
namespace {

using testing::BuildModel;
using testing::SceneFile;
using testing::TestScene;
using Integrator = DynamicOptions::Integrator;

struct LongRunCase {
  const char* name;
  Integrator integrator;
  double rho;
  bool conservative;  // no numerical dissipation: the energy error is bounded both ways
};

void PrintTo(const LongRunCase& c, std::ostream* out) {
  *out << c.name;
}

// The energy in play is the largest kinetic or strain energy sampled (D1: ~64 J).
struct EnergyHistory {
  double rise = 0, drop = 0, in_play = 0;
};

class FlexiblePendulum100s : public ::testing::TestWithParam<LongRunCase> {};

// Every implicit scheme completes; with rho_inf = 1, the midpoint rule and the
// energy-momentum scheme the total energy stays within 1e-3 of the energy in play (measured
// 1.2e-4, 1.5e-4 and 2e-10 at the default tolerance 1e-7), with rho_inf < 1 it never rises
// by that much (measured: it never rose) and only falls, by the numerical dissipation
// (measured 3e-4 at 0.8 to 1.1e-2 at 0). Dormand-Prince completes too.
TEST_P(FlexiblePendulum100s, CompletesWithItsEnergyBounded) {
  const LongRunCase c = GetParam();
  TestScene scene = SceneFile("d1_flexible_pendulum.json");
  scene.dynamic.integrator = c.integrator;
  scene.dynamic.rho_infinity = c.rho;
  scene.dynamic.end_time = 100;
  scene.dynamic.output_interval = 0.01;
  const Model model = BuildModel(scene);
  EnergyHistory e;
  double first = NAN;
  const DynamicSummary summary = Integrate(model, scene.dynamic, scene.initial, [&](const DynamicState& s) {
    if (!s.sampled) return;
    if (std::isnan(first)) first = s.energy.total;
    e.rise = std::max(e.rise, s.energy.total - first);
    e.drop = std::max(e.drop, first - s.energy.total);
    e.in_play = std::max({e.in_play, s.energy.kinetic, s.energy.strain});
  });
  std::printf(
      "%-22s %s at t = %g: %d steps (%d rejected, %d for an energy jump), step %.1e..%.1e, energy rise %.1e, "
      "drop %.1e of %.1f, %.1f s\n",
      c.name, StatusName(summary.status), summary.time_reached, summary.steps, summary.rejected_steps,
      summary.energy_rejected_steps, summary.smallest_step, summary.largest_step, e.rise / e.in_play,
      e.drop / e.in_play, e.in_play, summary.wall_time_seconds);
  ASSERT_TRUE(summary.usable()) << summary.message;
  EXPECT_EQ(summary.time_reached, 100);
  EXPECT_LT(e.rise, 1e-3 * e.in_play);
  if (c.conservative) {
    EXPECT_LT(e.drop, 1e-3 * e.in_play);
  }
  if (c.integrator == Integrator::kEnergyMomentum) {
    EXPECT_LT(std::max(e.rise, e.drop), 1e-8 * e.in_play);
  }
}

INSTANTIATE_TEST_SUITE_P(
    LongRun, FlexiblePendulum100s,
    ::testing::Values(LongRunCase{"generalized_alpha_1", Integrator::kGeneralizedAlpha, 1, true},
                      LongRunCase{"generalized_alpha_0_8", Integrator::kGeneralizedAlpha, 0.8, false},
                      LongRunCase{"generalized_alpha_0_5", Integrator::kGeneralizedAlpha, 0.5, false},
                      LongRunCase{"generalized_alpha_0", Integrator::kGeneralizedAlpha, 0, false},
                      LongRunCase{"midpoint", Integrator::kMidpoint, 1, true},
                      LongRunCase{"energy_momentum", Integrator::kEnergyMomentum, 1, true},
                      LongRunCase{"dopri5", Integrator::kDopri5, 1, true}),
    [](const ::testing::TestParamInfo<LongRunCase>& info) { return std::string(info.param.name); });

// RK4 at the scene's fixed step cannot follow a whip: it loses its energy balance and the run
// stops, saying so (measured at t = 23 s), rather than going on with garbage.
TEST(LongRun, Rk4AtTheScenesStepStopsClearlyInAWhip) {
  TestScene scene = SceneFile("d1_flexible_pendulum.json");
  scene.dynamic.integrator = Integrator::kRk4;
  scene.dynamic.end_time = 100;
  scene.dynamic.output_interval = 0.01;
  const Model model = BuildModel(scene);
  const DynamicSummary summary = Integrate(model, scene.dynamic, scene.initial);
  std::printf("rk4, h = %g: %s at t = %g: %s\n", scene.dynamic.time_step, StatusName(summary.status),
              summary.time_reached, summary.message.c_str());
  EXPECT_FALSE(summary.usable());
  EXPECT_NE(summary.message.find("the energy balance is lost"), std::string::npos) << summary.message;
  EXPECT_NE(summary.message.find("diverged"), std::string::npos) << summary.message;
}

// D3 for 1000 s with the energy-momentum scheme at h = 2e-3 (500 000 steps): the energy to
// the Newton tolerance (measured 2.4e-9 of the largest kinetic energy), linear and angular
// momentum to round-off. The beam drifts 360 m from the origin, so the angular momentum about
// it, 0.5, is the difference of terms of size |x| |p| ~ 130 whose rounding grows with the
// distance (measured: 8.7e-10 after 100 s, 3.2e-7 after 1000 s, 2.5e-9 of |x| |p|; a
// tighter Newton tolerance, 1e-12, changes nothing); linear momentum 1.5e-9.
TEST(LongRun, FreeRotatingBeamEnergyMomentum1000s) {
  TestScene scene = testing::FreeSpinner();
  scene.dynamic.integrator = Integrator::kEnergyMomentum;
  scene.dynamic.end_time = 1000;
  scene.dynamic.time_step = 2e-3;
  scene.dynamic.output_interval = 1;
  const Model model = BuildModel(scene);
  double angular = 0, lever = 0;  // |L(0)|, and the largest |x| |p| of the centre
  const DynamicSummary summary = Integrate(model, scene.dynamic, scene.initial, [&](const DynamicState& s) {
    if (!s.sampled) return;
    if (s.t == 0) angular = std::abs(s.energy.momentum(2));
    const Eigen::Vector2d centre = model.Expand(s.q, 1.0).segment<2>(model.RawIndex(0, 4, 0));
    lever = std::max(lever, centre.norm() * s.energy.momentum.head<2>().norm());
  });
  std::printf(
      "D3 1000 s, energy-momentum h = 2e-3: %d steps (%d rejected), energy drift %.1e, linear momentum %.1e, "
      "angular %.1e of %.3f (|x| |p| up to %.0f), %.1f s\n",
      summary.steps, summary.rejected_steps, summary.energy_drift, summary.linear_momentum_drift,
      summary.angular_momentum_drift, angular, lever, summary.wall_time_seconds);
  ASSERT_TRUE(summary.usable()) << summary.message;
  EXPECT_LT(summary.energy_drift, 1e-8);
  EXPECT_LT(summary.linear_momentum_drift, 1e-8);
  EXPECT_LT(summary.angular_momentum_drift, 1e-8 * lever);
}

}  // namespace
}  // namespace ancf
