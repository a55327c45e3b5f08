// Curved beams against independent references: a quarter-circle cantilever under a small tip
// load against Castigliano's theorem, the same cantilever bent far against a shooting
// solution of the curved elastica, a parabola given as a general curve against Castigliano
// by quadrature, and the mesh convergence order on the curved case.

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <ancf/ancf.h>

#include "test_support.h"

namespace ancf {
namespace {

using Entry = std::pair<std::string, std::string>;

constexpr double kRadius = 1, kEI = 1;

std::string Name(const Entry& entry) {
  return entry.first + "/" + entry.second;
}

// A cantilever of `beam`'s shape clamped at its start, under a dead tip force: the tip's
// displacement after `steps` load steps.
Eigen::Vector2d TipDisplacement(BeamSpec beam, const Eigen::Vector2d& force, int steps) {
  ModelBuilder builder;
  const int b = builder.AddBeam(std::move(beam));
  SupportSpec clamp;
  clamp.node = builder.Start(b);
  builder.AddSupport(clamp);
  LoadSpec tip;
  tip.node = builder.End(b);
  tip.value = force;
  builder.AddLoad(tip);
  const Model model = builder.Build();
  StaticOptions options;
  options.load_steps = steps;
  const StaticSummary summary = SolveStatic(model, options);
  EXPECT_TRUE(summary.usable()) << beam.section.formulation << " " << beam.elements << " elements: " << summary.message;
  const int v = model.RawIndex(builder.End(b), kX);
  return model.Expand(summary.q(), 1.0).segment<2>(v) - model.reference().segment<2>(v);
}

// The quarter circle of radius R from the origin, tangent to x there, turning left to (R, R).
BeamSpec QuarterCircle(const Entry& entry, int elements, double EA) {
  BeamSpec beam;
  beam.name = "arc";
  beam.shape = BeamSpec::Shape::kArc;
  beam.radius = kRadius;
  beam.angle = M_PI / 2;
  beam.elements = elements;
  beam.section.EA = EA;
  beam.section.EI = kEI;
  beam.section.formulation = entry.first;
  beam.section.quadrature = entry.second;
  return beam;
}

// The linear response to a tip force F: the small-load limit, by the central difference
// (d(P F) - d(-P F)) / 2 at P = 1e-6, which removes the quadratic term of the load path.
Eigen::Vector2d Compliance(const BeamSpec& beam, const Eigen::Vector2d& F) {
  const double P = 1e-6;
  return (TipDisplacement(beam, P * F, 1) - TipDisplacement(beam, -P * F, 1)) / (2 * P);
}

// The largest relative error of the small-load response to tip forces along x and y, against
// `exact`, with 16 and 32 elements of the beam `mesh` makes.
std::array<double, 2> ComplianceErrors(const std::function<BeamSpec(int)>& mesh,
                                       const std::function<Eigen::Vector2d(const Eigen::Vector2d&)>& exact) {
  std::array<double, 2> error = {0, 0};
  for (int k = 0; k < 2; ++k) {
    for (const Eigen::Vector2d& F : {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, -1)}) {
      error[k] = std::max(error[k], (Compliance(mesh(16 << k), F) - exact(F)).norm() / exact(F).norm());
    }
  }
  return error;
}

// Castigliano on the quarter circle (thin, Euler-Bernoulli, extensible): at the section at
// angle phi the tip force F gives M = R[(1 - sin phi) F_y - cos phi F_x] and
// N = F_x cos phi + F_y sin phi, U* = int (M^2/2EI + N^2/2EA) R dphi, and d = dU*/dF with
// int (1 - sin)^2 = 3 pi/4 - 2, int (1 - sin) cos = 1/2, int cos^2 = int sin^2 = pi/4,
// int sin cos = 1/2 over [0, pi/2].
Eigen::Vector2d CastiglianoQuarterCircle(const Eigen::Vector2d& F, double EA) {
  const double R = kRadius, b = R * R * R / kEI, a = R / EA;
  return {b * (M_PI / 4 * F.x() - 0.5 * F.y()) + a * (M_PI / 4 * F.x() + 0.5 * F.y()),
          b * ((3 * M_PI / 4 - 2) * F.y() - 0.5 * F.x()) + a * (0.5 * F.x() + M_PI / 4 * F.y())};
}

// Small tip loads along x and y on the quarter circle, EA R^2/EI = 1e4 (the axial term is
// 2e-4 of the answer, so leaving it out would show). Bounds, from the measured errors at 16
// and 32 elements (relative to |d|):
//  - gerstmayr_irschik, every rule: its strains are the rod's own (stretch |r'| - 1 and the
//    turning rate of the tangent per unit reference length), so the closed form is its exact
//    answer; the mesh error falls at fourth order;
//  - berzeri_shabana: curvature r' x r''/|r'|^3 turns a stretch eps into a curvature change
//    -3 kappa0 eps where the rod has -2 kappa0 eps, so it misses the closed form by
//    ~EI/(EA R^2) = 1e-4 at every mesh;
//  - chord_frame, the seed's linear theory in each element's chord frame: its own order
//    (measured 2.9e-3 and 1.7e-4).
TEST(CurvedBeams, QuarterCircleMatchesCastigliano) {
  const double EA = 1e4;
  for (const Entry& entry : AvailableFormulations()) {
    const std::array<double, 2> error =
        ComplianceErrors([&](int n) { return QuarterCircle(entry, n, EA); },
                         [&](const Eigen::Vector2d& F) { return CastiglianoQuarterCircle(F, EA); });
    std::printf("%-30s quarter circle, small load: relative error %.1e (16 el.), %.1e (32 el.)\n", Name(entry).c_str(),
                error[0], error[1]);
    if (entry.first == "gerstmayr_irschik") {
      EXPECT_LT(error[1], 1e-6) << Name(entry);
    } else if (entry.first == "berzeri_shabana") {
      EXPECT_LT(error[1], 3 * kEI / (EA * kRadius * kRadius)) << Name(entry);
    } else {
      EXPECT_LT(error[1], 1e-3) << Name(entry);
      EXPECT_GT(error[0] / error[1], 3.0) << Name(entry);  // second order: 4 in the limit
    }
  }
}

// The curved elastica, inextensible: along the arc length s, x' = cos(theta),
// y' = sin(theta), theta' = kappa0 + M/EI, and the moment of the tip force F about the section,
// M = (r_tip - r) x F, has M' = -(cos(theta) F_y - sin(theta) F_x). From the clamp (x = y =
// theta = 0) the unknown is M(0), found by secant iterations so that M(L) = 0; RK4 with
// `steps` steps (error ~ steps^-4: 4000 and 8000 steps agree to 1e-13 here). Returns the
// tip's displacement from the reference tip.
Eigen::Vector2d ShootCurvedElastica(double kappa0, double length, const Eigen::Vector2d& F, int steps) {
  using State = Eigen::Vector4d;  // x, y, theta, M
  auto rate = [&](const State& u) {
    return State(std::cos(u(2)), std::sin(u(2)), kappa0 + u(3) / kEI,
                 -(std::cos(u(2)) * F.y() - std::sin(u(2)) * F.x()));
  };
  auto shoot = [&](double m0) {
    State u(0, 0, 0, m0);
    const double h = length / steps;
    for (int k = 0; k < steps; ++k) {
      const State k1 = rate(u), k2 = rate(u + 0.5 * h * k1), k3 = rate(u + 0.5 * h * k2), k4 = rate(u + h * k3);
      u += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return u;
  };
  // Starts: the clamp moment of the force at the reference tip, and 0.9 of it.
  const Eigen::Vector2d reference_tip(std::sin(kappa0 * length) / kappa0, (1 - std::cos(kappa0 * length)) / kappa0);
  double m0 = reference_tip.x() * F.y() - reference_tip.y() * F.x(), m1 = 0.9 * m0;
  double f0 = shoot(m0)(3), f1 = shoot(m1)(3);
  for (int iteration = 0; iteration < 100 && std::abs(f1) > 1e-15 * F.norm() * length; ++iteration) {
    const double m2 = m1 - f1 * (m1 - m0) / (f1 - f0);
    m0 = m1, f0 = f1, m1 = m2, f1 = shoot(m1)(3);
  }
  EXPECT_LE(std::abs(f1), 1e-13 * F.norm() * length) << "the shooting did not converge";
  const State tip = shoot(m1);
  return tip.head<2>() - reference_tip;
}

// The quarter circle bent far: a tip force of P R^2/EI = 3 along (2, -3) moves the tip by
// (0.42, -1.64) R, past the clamp's level. The shooting solution is inextensible; at
// EA R^2/EI = 1e9 the stretch changes the tip by ~P R/EA = 3e-9 R. Measured tip errors at 8,
// 16 and 32 elements (4 elements of the Gauss rules and chord_frame stop at a spurious limit
// point on the way):
//  - lobatto_3_3: 1.0e-5, 6.6e-7, 4.0e-8 (gerstmayr_irschik) and 6.7e-5, 4.4e-6, 2.7e-7
//    (berzeri_shabana): fourth order, the Hermite element's;
//  - the Gauss rules of both formulations: 4.5e-3, 8.3e-4, 2.0e-4, second order: a curved
//    element locks (its full axial rule cannot bend without stretching, docs/kernels.md);
//  - chord_frame: 5.0e-2, 2.9e-3, 7.7e-4.
TEST(CurvedBeams, LargeDeflectionMatchesTheCurvedElastica) {
  const double EA = 1e9, P = 3;
  const Eigen::Vector2d F = P * Eigen::Vector2d(2, -3).normalized();
  const double length = kRadius * M_PI / 2;
  const Eigen::Vector2d exact = ShootCurvedElastica(1 / kRadius, length, F, 4000);
  ASSERT_LT((exact - ShootCurvedElastica(1 / kRadius, length, F, 8000)).norm(), 1e-12);
  std::printf("curved elastica: tip displacement (%.12f, %.12f)\n", exact.x(), exact.y());
  for (const Entry& entry : AvailableFormulations()) {
    std::vector<double> error;
    for (int n : {8, 16, 32}) error.push_back((TipDisplacement(QuarterCircle(entry, n, EA), F, 20) - exact).norm());
    const double order_16 = std::log2(error[0] / error[1]), order_32 = std::log2(error[1] / error[2]);
    std::printf("%-30s curved elastica: tip error %.1e %.1e %.1e (8, 16, 32 el.), orders %.2f %.2f\n",
                Name(entry).c_str(), error[0], error[1], error[2], order_16, order_32);
    if (entry.second == "lobatto_3_3") {
      EXPECT_LT(error[2], 1e-6) << Name(entry);
      EXPECT_GT(order_16, 3.7) << Name(entry);
      EXPECT_GT(order_32, 3.7) << Name(entry);
    } else {
      EXPECT_LT(error[2], 1e-3) << Name(entry);  // converging, at the rate locking leaves
      EXPECT_GT(order_32, 1.5) << Name(entry);
    }
  }
}

// The parabola y = a x^2 (a = 1/2, x in [0, 1]) as a general curve through n + 1 of its points
// with their tangents (1, 2 a x), clamped at the vertex.
BeamSpec Parabola(const Entry& entry, int elements, double EA) {
  BeamSpec beam;
  beam.name = "parabola";
  beam.shape = BeamSpec::Shape::kCurve;
  for (int k = 0; k <= elements; ++k) {
    const double x = static_cast<double>(k) / elements;
    beam.points.emplace_back(x, 0.5 * x * x);
    beam.tangents.emplace_back(1, x);
  }
  beam.section.EA = EA;
  beam.section.EI = kEI;
  beam.section.formulation = entry.first;
  beam.section.quadrature = entry.second;
  return beam;
}

// Castigliano on the exact parabola, by 40-point Gauss quadrature in x (the integrand is
// smooth: exact to round-off): with ds = sqrt(1 + x^2) dx, M = (1 - x) F_y - (a - a x^2) F_x
// and N = F.t, t = (1, x)/sqrt(1 + x^2), d_i = int (M dM/dF_i / EI + N dN/dF_i / EA) ds.
Eigen::Vector2d CastiglianoParabola(const Eigen::Vector2d& F, double EA) {
  const double a = 0.5;
  Eigen::Vector2d d = Eigen::Vector2d::Zero();
  for (const auto& [x, w] : testing::GaussLegendreUnit(40)) {
    const double ds = std::sqrt(1 + x * x);
    const Eigen::Vector2d dM(-(a - a * x * x), 1 - x), t = Eigen::Vector2d(1, x) / ds;  // M = dM.F, N = t.F
    d += w * ds * (dM * dM.dot(F) / kEI + t * t.dot(F) / EA);
  }
  return d;
}

// The general curve path (points and tangents, element lengths from the Hermite cubics' arc
// lengths) converges to the exact parabola's answer: gerstmayr_irschik at EA L^2/EI = 1e4,
// measured relative errors 16 / 32 elements: lobatto_3_3 1.9e-7 / 1.2e-8, gauss_5_3
// 1.1e-6 / 3.3e-8 (fourth order and better: the reference shape is interpolated to O(h^4)).
TEST(CurvedBeams, ParabolaAsAGeneralCurveMatchesCastigliano) {
  const double EA = 1e4;
  for (const Entry& entry : {Entry{"gerstmayr_irschik", "lobatto_3_3"}, Entry{"gerstmayr_irschik", "gauss_5_3"}}) {
    const std::array<double, 2> error =
        ComplianceErrors([&](int n) { return Parabola(entry, n, EA); },
                         [&](const Eigen::Vector2d& F) { return CastiglianoParabola(F, EA); });
    std::printf("%-30s parabola, small load: relative error %.1e (16 el.), %.1e (32 el.)\n", Name(entry).c_str(),
                error[0], error[1]);
    EXPECT_LT(error[1], 1e-6) << Name(entry);
    EXPECT_GT(error[0] / error[1], 10.0) << Name(entry);  // fourth order: 16
  }
}

// A ring of radius R about the origin: two half circles, "right" from the bottom (0, -R)
// through (R, 0) to the top and "left" back through (-R, 0), joined rigidly at both ends (the
// joints see collinear reference tangents). Returns their indices.
std::pair<int, int> AddRing(ModelBuilder* builder, const Entry& entry, int elements, double EA, double rhoA) {
  auto half = [&](const char* name, const Eigen::Vector2d& start, const Eigen::Vector2d& direction) {
    BeamSpec beam = QuarterCircle(entry, elements, EA);
    beam.name = name;
    beam.start = start;
    beam.direction = direction;
    beam.angle = M_PI;
    beam.section.rhoA = rhoA;
    return builder->AddBeam(beam);
  };
  const int right = half("right", {0, -kRadius}, {1, 0}), left = half("left", {0, kRadius}, {-1, 0});
  for (const auto& [a, b] :
       {std::pair{builder->End(right), builder->Start(left)}, std::pair{builder->End(left), builder->Start(right)}}) {
    JointSpec joint;
    joint.type = JointSpec::Type::kRigid;
    joint.a = a;
    joint.b = b;
    builder->AddJoint(joint);
  }
  return {right, left};
}

// A circular ring of two half-circle arcs joined rigidly at both ends (their slopes shared:
// the joints see collinear reference tangents), squeezed by two opposite forces P along a
// diameter: the loaded diameter shortens by (pi/4 - 2/pi) P R^3/EI and the other lengthens by
// (2/pi - 1/2) P R^3/EI (thin inextensible ring, Castigliano; at EA R^2/EI = 1e8 stretching
// adds ~P R/EA = 1e-8 relative). Supports only remove the rigid motion (the bottom node's x
// and y, the top node's x), which the symmetric loads leave without reactions. Measured
// relative errors with lobatto_3_3: 3.2e-5 (2 x 16 elements), 2.0e-6 (2 x 32).
TEST(CurvedBeams, RingUnderDiametralLoadsMatchesTheClosedForm) {
  const double R = kRadius, EA = 1e8, P = 1e-6;
  int elements = 0;                    // per half
  auto diameters = [&](double load) {  // change of the vertical and horizontal diameters
    ModelBuilder builder;
    const auto [right, left] = AddRing(&builder, {"gerstmayr_irschik", "lobatto_3_3"}, elements, EA, 0);
    for (const auto& [node, coordinates] : {std::pair{builder.Start(right), std::vector<int>{kX, kY}},
                                            std::pair{builder.End(right), std::vector<int>{kX}}}) {
      SupportSpec support;
      support.type = SupportSpec::Type::kFixed;
      support.node = node;
      support.coordinates = coordinates;
      builder.AddSupport(support);
    }
    for (const auto& [node, sign] : {std::pair{builder.Start(right), 1.0}, std::pair{builder.End(right), -1.0}}) {
      LoadSpec force;
      force.node = node;
      force.value = Eigen::Vector2d(0, sign * load);
      builder.AddLoad(force);
    }
    const Model model = builder.Build();
    const StaticSummary summary = SolveStatic(model, StaticOptions{});
    EXPECT_TRUE(summary.usable()) << summary.BriefReport();
    const Eigen::VectorXd x = model.Expand(summary.q(), 1.0);
    auto at = [&](const NodeRef& node) { return Eigen::Vector2d(x.segment<2>(model.RawIndex(node, kX))); };
    return Eigen::Vector2d((at(builder.End(right)) - at(builder.Start(right))).y() - 2 * R,
                           (at(builder.Node(right, elements / 2)) - at(builder.Node(left, elements / 2))).x() - 2 * R);
  };
  const double unit = P * R * R * R / kEI;
  const double loaded = -(M_PI / 4 - 2 / M_PI) * unit, other = (2 / M_PI - 0.5) * unit;
  double error[2];
  for (int mesh = 0; mesh < 2; ++mesh) {
    elements = 16 << mesh;
    const Eigen::Vector2d change = (diameters(P) - diameters(-P)) / 2;  // the linear response
    error[mesh] = std::max(std::abs(change.x() / loaded - 1), std::abs(change.y() / other - 1));
  }
  std::printf("ring: relative error %.1e (2 x 16 el.), %.1e (2 x 32 el.)\n", error[0], error[1]);
  EXPECT_LT(error[1], 3e-6);
  EXPECT_GT(error[0] / error[1], 12.0);  // fourth order: 16
}

// The free ring's in-plane flexural modes: n (n^2 - 1) / sqrt(n^2 + 1) sqrt(EI / (rhoA R^4))
// for n = 2, 3, 4, each a pair (a mode and its copy turned by 90 / n degrees), above three
// rigid modes (thin inextensible ring, no rotary inertia: the ANCF beam has none either).
// At EA R^2/EI = 1e6 stretching lowers them by ~1e-6; lobatto_3_3 with 2 x 64 elements is
// measured 1.1e-6 .. 1.5e-6 below (2 x 32: up to 9.2e-6 above at n = 4, the mesh); the rigid
// modes come out at |omega| ~ 1e-3 (round-off of omega^2 ~ eps EA/l^2 / rhoA). gauss_5_3
// locks here too: 1.6e-3 above at n = 2 with 2 x 32 elements.
TEST(CurvedBeams, FreeRingModesMatchTheClosedForm) {
  ModelBuilder builder;
  AddRing(&builder, {"gerstmayr_irschik", "lobatto_3_3"}, 64, 1e6, 1.0);
  const Model model = builder.Build();
  const Modes modes = ComputeModes(model, model.ReferenceDofs(), 0);
  const double unit = std::sqrt(kEI / std::pow(kRadius, 4));
  for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(modes.omega(k)), 1e-2) << "rigid mode " << k;
  for (int n = 2; n <= 4; ++n) {
    const double exact = n * (n * n - 1) / std::sqrt(n * n + 1.0) * unit;
    for (int copy = 0; copy < 2; ++copy) {
      const double omega = modes.omega(3 + 2 * (n - 2) + copy);
      std::printf("ring mode n = %d: omega %.9f, closed form %.9f (%.1e)\n", n, omega, exact, omega / exact - 1);
      EXPECT_NEAR(omega / exact, 1, 5e-6) << "n = " << n;
    }
  }
}

// The free ring spun up rigidly (omega = 3 rad/s about its centre) and released: it breathes
// about its centrifugally stretched state (hoop strain rhoA omega^2 R^2/EA = 9e-4). The
// implicit midpoint rule conserves the angular momentum of a free system to the accuracy its
// step equations are solved to and keeps the energy bounded (integrators_test.cc: 2e-12 of the
// momentum with a fresh matrix every step). Measured over 2 s, h = 1e-3, 2 x 16 lobatto_3_3
// elements: angular momentum drift 1.5e-12 of 18.85, energy drift 4.5e-6 of the kinetic
// energy (bounded, not conserved: the rule is symplectic), largest hoop strain 1.80e-3.
TEST(CurvedBeams, SpinningFreeRingConservesItsMomentum) {
  ModelBuilder builder;
  AddRing(&builder, {"gerstmayr_irschik", "lobatto_3_3"}, 16, 1e4, 1.0);
  const Model model = builder.Build();
  DynamicOptions options;
  options.step_control = DynamicOptions::StepControl::kFixed;  // the time step it sets
  options.integrator = DynamicOptions::Integrator::kMidpoint;
  options.modified_newton = false;
  options.end_time = 2;
  options.time_step = 1e-3;
  options.output_interval = 0.01;
  InitialMotion spin;
  spin.angular_velocity = 3;
  double stretch = 0;  // the largest hoop strain seen at the right half's mid node
  const int mid = model.RawIndex(NodeRef{0, 8, ""}, kX);
  const DynamicSummary summary = Integrate(model, options, spin, [&](const DynamicState& s) {
    stretch = std::max(stretch, model.Expand(s.q, 1.0).segment<2>(mid).norm() / kRadius - 1);
  });
  ASSERT_TRUE(summary.usable()) << summary.message;
  const double angular_momentum = 2 * M_PI * kRadius * 1.0 * 3 * kRadius * kRadius;  // m R^2 omega
  std::printf("spinning ring: angular momentum drift %.1e of %.2f, energy drift %.1e, largest hoop strain %.2e\n",
              summary.angular_momentum_drift, angular_momentum, summary.energy_drift, stretch);
  EXPECT_LT(summary.angular_momentum_drift, 1e-12 * angular_momentum);
  EXPECT_LT(summary.energy_drift, 1e-5);
  // Released unstretched, it overshoots the steady hoop strain rhoA omega^2 R^2/EA: up to twice.
  EXPECT_GT(stretch, 9e-4);
  EXPECT_LT(stretch, 2 * 9e-4 * 1.1);
}

// A Gauss rule where it locks is named in the solve's warning with the rule that does not:
// a straight beam from EA L^2/EI = 1e5, a curved one from 1e3; Lobatto rules, stubby beams,
// chord_frame and beams without bending stiffness are not warned about.
TEST(CurvedBeams, GaussRulesWhereTheyLockAreWarnedAbout) {
  auto warning = [](BeamSpec beam) {
    ModelBuilder builder;
    const int b = builder.AddBeam(std::move(beam));
    SupportSpec clamp;
    clamp.node = builder.Start(b);
    builder.AddSupport(clamp);
    return SolveStatic(builder.Build()).warning;
  };
  const Entry gauss{"gerstmayr_irschik", "gauss_5_3"}, lobatto{"gerstmayr_irschik", "lobatto_3_3"};
  BeamSpec straight = QuarterCircle(gauss, 8, 1e7);
  straight.shape = BeamSpec::Shape::kStraight;
  straight.length = 1;
  EXPECT_EQ(warning(straight),
            "beams[0] (\"arc\"): gauss_5_3 on a slender beam (EA L^2/EI = 1e+07) locks: its answer converges only "
            "at second order in the mesh; quadrature \"lobatto_3_3\" does not lock (docs/locking-study.md)");
  straight.section.EA = 1e4;
  EXPECT_EQ(warning(straight), "");
  straight.section.quadrature = "";  // the default rule is gauss_5_3
  straight.section.EA = 1e6;
  EXPECT_NE(warning(straight).find("gauss_5_3 on a slender beam (EA L^2/EI = 1e+06)"), std::string::npos);
  EXPECT_NE(warning(QuarterCircle(gauss, 8, 1e4)).find("gauss_5_3 on a curved beam (EA L^2/EI = 2e+04)"),
            std::string::npos);
  EXPECT_EQ(warning(QuarterCircle(lobatto, 8, 1e9)), "");
  EXPECT_EQ(warning(QuarterCircle({"chord_frame", "exact"}, 8, 1e9)), "");
}

}  // namespace
}  // namespace ancf
