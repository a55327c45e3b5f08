// Multiplier constraints, rigid bodies and drives on the paper's mechanisms: D2 (a blade
// spun up by a driven hub, Simo & Vu-Quoc 1986) and a slider-crank with a flexible rod,
// against closed forms (steady-spin root force, rigid slider-crank kinematics), the energy
// balance with the drives' work, and finite differences of the constraint derivatives.

#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include <ancf/input_error.h>
#include <ancf/io/dynamic_output.h>
#include <ancf/io/scene_reader.h>
#include <ancf/model/model.h>
#include <ancf/solvers/time_integration.h>

#include "dynamics/constraints.h"
#include "dynamics/dynamic_system.h"
#include "scene_files.h"
#include "solvers/integrators.h"

namespace ancf {

using testing::BuildModel;
using testing::TestScene;
namespace {

using testing::SceneFile;

struct Simulation {
  DynamicSummary summary;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  double energy_drift = 0;
  int Column(const std::string& name) const {
    for (size_t k = 0; k < columns.size(); ++k) {
      if (columns[k] == name) return static_cast<int>(k);
    }
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

Simulation Simulate(const TestScene& scene) {
  const Model model = BuildModel(scene);
  const DynamicSystem system(model, scene.dynamic.damping);
  DynamicRecorder recorder(model, scene.output);
  Simulation run;
  run.summary = IntegrateSystem(system, scene.dynamic, model.ReferenceDofs(), InitialVelocities(model, scene.initial),
                                [&](const DynamicState& s) { recorder.Observe(s); });
  run.columns = recorder.columns();
  run.rows = recorder.rows();
  run.energy_drift = run.summary.energy_drift;
  return run;
}

// D2 at omega_s = 4, 6, 10: the blade stays bounded (geometric stiffening), the joints hold,
// the energy balance T + U - W_drive closes, and at steady spin Omega the root carries the
// centrifugal force rhoA Omega^2 L^2 / 2 (2160 N at 6 rad/s) up to the blade's stretch
// (rhoA Omega^2 L^2 / EA ~ 1e-4 relative) and its residual vibration.
TEST(Mechanisms, SpinUpBladeIsBoundedAndCarriesTheCentrifugalForce) {
  for (int omega : {4, 6, 10}) {
    const Simulation run = Simulate(SceneFile("d2_spin_up_w" + std::to_string(omega) + ".json"));
    ASSERT_TRUE(run.summary.usable()) << run.summary.message;
    const int uy = run.Column("blade_10_in_hub_uy"), angle = run.Column("hub_angle");
    const int fx = run.Column("lambda_joints[1]_0"), fy = run.Column("lambda_joints[1]_1");
    const int violation = run.Column("constraint_violation");
    double extreme = 0, force = 0, worst_violation = 0;
    int samples = 0;
    for (const auto& row : run.rows) {
      if (std::abs(row[uy]) > std::abs(extreme)) extreme = row[uy];
      worst_violation = std::max(worst_violation, row[violation]);
      if (row[0] >= 20) {
        force += row[fx] * std::cos(row[angle]) + row[fy] * std::sin(row[angle]);
        ++samples;
      }
    }
    force /= samples;
    const double expected = 1.2 * omega * omega * 100 / 2;
    std::printf("omega_s %2d: extreme tip deflection %.5f m, root force %.2f N (%.2e off), energy drift %.1e\n", omega,
                extreme, force, force / expected - 1, run.energy_drift);
    EXPECT_LT(std::abs(extreme), 1.0);  // bounded: a model without stiffening diverges at 6
    // The blade's stretch adds ~(2/3) rhoA Omega^2 L^2 / EA (3e-4 at 10 rad/s); the residual
    // bending vibration after spin-up (period ~1 s) leaves its share in the 10 s mean
    // (measured 3.2e-4, 7.1e-4, 1.9e-3 off at 4, 6, 10 rad/s).
    EXPECT_NEAR(force / expected, 1.0, 3e-3);
    EXPECT_LT(worst_violation, 1e-10);
    EXPECT_LT(run.energy_drift, 5e-3);  // rho_inf = 0.8 dissipates a little of the blade's vibration
  }
}

// The extreme tip deflection of D2 at omega_s = 6 converges in the time step and the mesh:
// halving h and doubling the elements change it by less than 1 mm of its ~0.57 m.
TEST(Mechanisms, SpinUpTipDeflectionConverges) {
  auto extreme = [](int elements, double h) {
    TestScene scene = SceneFile("d2_spin_up_w6.json");
    scene.beams[0].elements = elements;
    scene.dynamic.time_step = h;
    scene.output.relative[0].node.node = elements;
    scene.dynamic.end_time = 10;  // the extreme is at t ~ 6.7
    const Simulation run = Simulate(scene);
    EXPECT_TRUE(run.summary.usable()) << run.summary.message;
    const int uy = run.Column("blade_" + std::to_string(elements) + "_in_hub_uy");
    double e = 0;
    for (const auto& row : run.rows) e = std::min(e, row[uy]);
    return e;
  };
  const double coarse = extreme(10, 0.01), fine_h = extreme(10, 0.005), fine_mesh = extreme(20, 0.01);
  std::printf("extreme tip deflection: %.6f (10 el, h 0.01), %.6f (h 0.005), %.6f (20 el)\n", coarse, fine_h,
              fine_mesh);
  EXPECT_LT(std::abs(coarse - fine_h), 1e-3);
  EXPECT_LT(std::abs(coarse - fine_mesh), 1e-3);
  EXPECT_LT(coarse, -0.4);  // it really deflects
}

double RigidSliderPosition(double crank, double r, double L) {
  return r * std::cos(crank) + std::sqrt(L * L - std::pow(r * std::sin(crank), 2));
}

// The slider-crank: with a rod 1000 times stiffer the slider follows the rigid mechanism's
// closed form to 1e-7 m (the rod's elastic shortening is ~1e-8 m); the flexible rod deviates
// by its deformation (measured 1.4e-5 m), and the energy balance T + U - W_drive closes
// to 2e-4 of the largest kinetic energy (measured 4.8e-5).
TEST(Mechanisms, SliderCrankFollowsTheRigidKinematicsAndBalancesEnergy) {
  for (double stiffening : {1.0, 1000.0}) {
    TestScene scene = SceneFile("slider_crank_flexible_rod.json");
    scene.beams[0].section.EA *= stiffening;
    scene.beams[0].section.EI *= stiffening;
    scene.output.vtk = false;
    const Simulation run = Simulate(scene);
    ASSERT_TRUE(run.summary.usable()) << run.summary.message;
    const int crank = run.Column("crank_angle"), slider = run.Column("slider_x");
    double deviation = 0;
    for (const auto& row : run.rows)
      deviation = std::max(deviation, std::abs(row[slider] - RigidSliderPosition(row[crank], 0.15, 0.3)));
    std::printf("stiffening %g: slider off the rigid kinematics by %.2e m, energy drift %.1e\n", stiffening, deviation,
                run.energy_drift);
    EXPECT_LT(deviation, stiffening > 1 ? 1e-7 : 1e-4);
    EXPECT_GT(deviation, stiffening > 1 ? 0.0 : 1e-6);  // the flexible rod does deform
    EXPECT_LT(run.energy_drift, 2e-4);
  }
}

// A beam node on a slider: a soft beam pinned at one end, its other end on a horizontal
// prismatic line through its reference position, falls under gravity. The end stays on the
// line, the multiplier is the line's vertical reaction (half the weight when the beam is at
// rest, within the run's vibration), and energy is conserved (an ideal slider does no work).
TEST(Mechanisms, BeamNodeOnASliderStaysOnItsLine) {
  TestScene scene = SceneFile("d1_flexible_pendulum.json");
  PointJointSpec slider;
  slider.type = PointJointSpec::Type::kPrismatic;
  slider.a.kind = PointRef::Kind::kNode;
  slider.a.node = {0, scene.beams[0].elements, "joints[0].points[0]"};
  slider.b.kind = PointRef::Kind::kGround;
  slider.b.point = Eigen::Vector2d(1.2, 0);
  slider.axis = Eigen::Vector2d(1, 0);
  slider.path = "joints[0]";
  scene.point_joints.push_back(slider);
  scene.beams[0].section.EA = 1e5;
  scene.beams[0].section.EI = 50;
  scene.dynamic.rho_infinity = 0.8;
  scene.dynamic.end_time = 2;
  scene.dynamic.time_step = 1e-3;
  scene.output.nodes = {{0, scene.beams[0].elements, "output.nodes[0]"}};
  const Simulation run = Simulate(scene);
  ASSERT_TRUE(run.summary.usable()) << run.summary.message;
  const int uy = run.Column("pendulum_8_uy"), ux = run.Column("pendulum_8_ux"),
            force = run.Column("lambda_joints[0]_0");
  double off_line = 0, slid = 0, mean_force = 0;
  for (const auto& row : run.rows) {
    off_line = std::max(off_line, std::abs(row[uy]));
    slid = std::min(slid, row[ux]);
    mean_force += row[force] / run.rows.size();
  }
  const double weight = 9.972 * 1.2 * 9.81;
  std::printf(
      "slider: end off its line by %.1e m, slid %.4f m, mean reaction %.3f N (weight / 2 = %.3f), energy drift %.1e\n",
      off_line, slid, mean_force, weight / 2, run.energy_drift);
  EXPECT_LT(off_line, 1e-10);
  EXPECT_LT(slid, -1e-3);  // the sagging beam pulls its end along the line
  EXPECT_NEAR(std::abs(mean_force), weight / 2, 0.05 * weight);
  EXPECT_LT(run.energy_drift, 1e-3);
}

// G, the multipliers' tangent and the acceleration-level term are exact: they match central
// differences of g, of G^T mu and of G(q + eps v) v at a perturbed slider-crank state.
TEST(Constraints, DerivativesMatchFiniteDifferences) {
  TestScene scene = SceneFile("slider_crank_flexible_rod.json");
  const Model model = BuildModel(scene);
  const ConstraintSet constraints(model);
  const int n = model.num_dofs(), m = constraints.num_rows();
  Eigen::VectorXd q = model.ReferenceDofs(), v(n), mu(m);
  std::srand(7);
  q += 0.05 * Eigen::VectorXd::Random(n);
  v.setRandom();
  mu.setRandom();
  Eigen::VectorXd g, gp, gm;
  RowSparseMatrix G, Gp, Gm;
  constraints.Evaluate(q, 0.1, &g, &G);
  const double eps = 1e-6;
  double worst_G = 0, worst_H = 0;
  std::vector<Eigen::Triplet<double>> triplets;
  constraints.AddMultiplierHessian(q, mu, &triplets);
  Eigen::SparseMatrix<double> H(n, n);
  H.setFromTriplets(triplets.begin(), triplets.end());
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
    e(j) = eps;
    constraints.Evaluate(q + e, 0.1, &gp, &Gp);
    constraints.Evaluate(q - e, 0.1, &gm, &Gm);
    const Eigen::VectorXd dg = (gp - gm) / (2 * eps);
    worst_G = std::max(worst_G, (dg - Eigen::VectorXd(G.col(j))).lpNorm<Eigen::Infinity>());
    const Eigen::VectorXd dGmu = (Gp.transpose() * mu - Gm.transpose() * mu) / (2 * eps);
    worst_H = std::max(worst_H, (dGmu - Eigen::VectorXd(H.col(j))).lpNorm<Eigen::Infinity>());
  }
  constraints.Evaluate(q + eps * v, 0.1, &gp, &Gp);
  constraints.Evaluate(q - eps * v, 0.1, &gm, &Gm);
  const Eigen::VectorXd second = (Gp * v - Gm * v) / (2 * eps);  // d2g/dq2 (v, v)
  const Eigen::VectorXd gamma = constraints.AccelerationRightSide(q, v, 0.1);
  const double worst_gamma = (gamma + second).lpNorm<Eigen::Infinity>();
  std::printf("constraint derivatives vs central differences: G %.1e, Hessian %.1e, gamma %.1e\n", worst_G, worst_H,
              worst_gamma);
  // Central differences of O(1) smooth functions with eps = 1e-6: error ~ eps^2 + 1e-16 / eps.
  EXPECT_LT(worst_G, 1e-8);
  EXPECT_LT(worst_H, 1e-8);
  EXPECT_LT(worst_gamma, 1e-7);
}

// A drive's velocity and acceleration terms come from f' and f'': every time function's
// derivatives match central differences of its value.
TEST(TimeFunctions, DerivativesMatchFiniteDifferences) {
  std::vector<TimeFunction> functions(5);
  functions[0].value = 2.5;
  functions[1].type = TimeFunction::Type::kRamp;
  functions[1].rate = 3;
  functions[2].type = TimeFunction::Type::kSpinUp;
  functions[2].speed = 6;
  functions[2].time = 15;
  functions[3].type = TimeFunction::Type::kHarmonic;
  functions[3].amplitude = 0.5;
  functions[3].frequency = 7;
  functions[3].phase = 0.3;
  functions[4].type = TimeFunction::Type::kTable;
  functions[4].points = {{0, 0}, {1, 2}, {3, -1}};
  for (const TimeFunction& f : functions) {
    for (double t : {0.3, 2.2, 14.9, 15.1, 20.0}) {
      const double h = 1e-5;
      const Eigen::Vector3d at = f(t), plus = f(t + h), minus = f(t - h);
      EXPECT_NEAR(at(1), (plus(0) - minus(0)) / (2 * h), 1e-6 * (1 + std::abs(at(1))))
          << static_cast<int>(f.type) << " t " << t;
      EXPECT_NEAR(at(2), (plus(1) - minus(1)) / (2 * h), 1e-5 * (1 + std::abs(at(2))))
          << static_cast<int>(f.type) << " t " << t;
    }
  }
  // The spin-up is continuous at T_s with the steady spin: theta(T) = omega T / 2.
  EXPECT_NEAR(functions[2](15 - 1e-12)(0), 6 * 15 / 2.0, 1e-9);
}

// A start that violates a constraint is refused, naming it.
// A joint whose points do not coincide in the reference is refused when it is added, naming
// it and both positions (the integrator's own start check stays behind it).
TEST(Constraints, InconsistentStartIsRefused) {
  TestScene scene = SceneFile("slider_crank_flexible_rod.json");
  scene.point_joints[1].b.point = Eigen::Vector2d(0.07, 0);  // the crank pin 5 mm off the rod's end
  try {
    BuildModel(scene);
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), "joints[1].points");
    EXPECT_NE(std::string(error.what()).find("is at (0.15, 0) but body \"crank\" point (0.07, 0) is at"),
              std::string::npos)
        << error.what();
    EXPECT_NE(std::string(error.what()).find("joined points must coincide"), std::string::npos) << error.what();
  }
}

// A singular start names the constraints whose rows are dependent, not the first one.
std::string StartError(const std::string& constraints) {
  const std::string text =
      R"({"beams": [{"name": "a", "start": [0, 0], "direction": [1, 0], "length": 1, "elements": 4,)"
      R"( "EA": 1e4, "EI": 1, "rhoA": 1}], "bodies": [{"name": "h", "position": [2, 0], "mass": 1, "inertia": 1}],)" +
      constraints + R"(, "analysis": {"type": "dynamic", "end_time": 0.01}})";
  try {
    const Scene scene = ParseScene(text);
    Integrate(scene.model, scene.analysis.dynamic);
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

TEST(Mechanisms, RedundantConstraintsAreNamedTogether) {
  const std::string pin = R"({"type": "revolute", "points": [{"beam": "a", "node": 0}, {"ground": [0, 0]}]})";
  const std::string hinge = R"({"type": "revolute", "points": [{"body": "h"}, {"ground": [2, 0]}]})";
  EXPECT_EQ(StartError(R"("joints": [)" + hinge + ", " + pin + ", " + pin + "]"),
            "joints[2]: redundant (linearly dependent) constraints: joints[1] and joints[2]; remove one, or free a "
            "coordinate they hold twice");
  EXPECT_EQ(StartError(R"("joints": [)" + hinge +
                       R"(], "drives": [{"body": "h", "coordinate": "x", "function":)"
                       R"( {"type": "ramp", "rate": 0}}])"),
            "drives[0]: redundant (linearly dependent) constraints: joints[0] and drives[0]; remove one, or free a "
            "coordinate they hold twice");
  EXPECT_EQ(
      StartError(R"("supports": [{"type": "pin", "beam": "a", "node": 0}], "joints": [)" + hinge + ", " + pin + "]"),
      "joints[1]: this constraint moves no free coordinate: what it joins is held already by supports or "
      "eliminated joints (a redundant constraint)");
}

}  // namespace
}  // namespace ancf
