// Arc-length continuation and stability along the path, against closed forms: the von Mises
// truss through its snap (its bars stay straight and uniformly stretched, which the cubic
// Hermite field represents exactly), the same truss hung on a soft bar (snap-back), Lee's
// frame (published limit load), and a column's bifurcation (the extensible Euler load).

#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include <ancf/input_error.h>
#include <ancf/model/model.h>
#include <ancf/solvers/static_solver.h>

#include "test_scene.h"

namespace ancf {

using testing::BuildModel;
using testing::TestScene;
namespace {

constexpr double kA = 1.0, kH = 0.2, kEA = 1e3;  // the truss: bars from (+-a, 0) to (0, h)

BeamSpec Bar(const std::string& name, Eigen::Vector2d start, Eigen::Vector2d end, int elements, double EA, double EI) {
  BeamSpec beam;
  beam.name = name;
  beam.start = start;
  beam.direction = (end - start).normalized();
  beam.length = (end - start).norm();
  beam.elements = elements;
  beam.section.EA = EA;
  beam.section.EI = EI;
  beam.section.formulation = "gerstmayr_irschik";
  beam.path = "beams." + name;
  return beam;
}

SupportSpec Support(SupportSpec::Type type, int beam, int node) {
  SupportSpec support;
  support.type = type;
  support.node = {beam, node, "supports"};
  support.path = "supports";
  return support;
}

JointSpec Hinge(int beam_a, int node_a, int beam_b, int node_b) {
  JointSpec joint;
  joint.a = {beam_a, node_a, "joints"};
  joint.b = {beam_b, node_b, "joints"};
  return joint;
}

LoadSpec Force(int beam, int node, Eigen::Vector2d value) {
  LoadSpec load;
  load.node = {beam, node, "loads"};
  load.value = value;
  load.path = "loads";
  return load;
}

// Two bars pinned at (+-a, 0), hinged at the apex (0, h); a downward load P0 on the apex.
TestScene VonMisesTruss(double P0) {
  TestScene scene;
  scene.beams.push_back(Bar("left", {-kA, 0}, {0, kH}, 4, kEA, 10));  // Euler load 95 >> bar force 20
  scene.beams.push_back(Bar("right", {kA, 0}, {0, kH}, 4, kEA, 10));
  scene.supports.push_back(Support(SupportSpec::Type::kPin, 0, 0));
  scene.supports.push_back(Support(SupportSpec::Type::kPin, 1, 0));
  scene.joints.push_back(Hinge(0, 4, 1, 4));
  if (P0 != 0) scene.loads.push_back(Force(0, 4, {0, -P0}));
  return scene;
}

// The downward load that holds the apex at depth v (engineering strain |r'| - 1 of
// gerstmayr_irschik), and its derivative.
double TrussLoad(double v) {
  const double L0 = std::hypot(kA, kH), L = std::hypot(kA, kH - v);
  return -2 * kEA * (L / L0 - 1) * (kH - v) / L;
}
double TrussStiffness(double v) {  // dP/dv, by hand: P = -2 EA (1/L0 - 1/L) z, z = h - v
  const double L0 = std::hypot(kA, kH), z = kH - v, L = std::hypot(kA, z);
  return 2 * kEA * ((1 / L0 - 1 / L) + z * z / (L * L * L));
}
// The two limit points v of the truss (dP/dv = 0), by bisection on the closed form.
double TrussLimit(double lo, double hi) {
  const bool rising = TrussStiffness(lo) > 0;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    ((TrussStiffness(mid) > 0) == rising ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

StaticOptions ArcLength(int steps, double target = 1) {
  StaticOptions options;
  options.control = StaticOptions::Control::kArcLength;
  options.load_steps = steps;
  options.arc_length.target_load_factor = target;
  return options;
}

double ApexDepth(const Model& model, const PathPoint& point) {
  return kH - model.Expand(point.q, point.load_factor)(model.RawIndex(0, 4, kY));
}

// Under a dead load above the limit load, the arc-length path follows the truss formula
// through both limit points and the flat state to the target on the far branch. Each point is
// an equilibrium to the Newton tolerance; the bars' stretch is exact, so the only error is
// round-off in forces of size EA eps.
TEST(ArcLength, VonMisesTrussFollowsTheClosedFormThroughTheSnap) {
  const double P0 = 4;
  const Model model = BuildModel(VonMisesTruss(P0));
  const StaticSummary summary = SolveStatic(model, ArcLength(20));
  ASSERT_TRUE(summary.usable()) << summary.BriefReport();
  EXPECT_EQ(summary.load_factor, 1.0);
  const double v1 = TrussLimit(0, kH), v2 = TrussLimit(kH, 2 * kH);
  double worst = 0, lowest = 1;
  for (const PathPoint& point : summary.path) {
    const double v = ApexDepth(model, point);
    worst = std::max(worst, std::abs(point.load_factor * P0 - TrussLoad(v)));
    lowest = std::min(lowest, point.load_factor);
    // Between the limit points the truss is unstable along its one snapping mode.
    if (std::abs(v - v1) > 1e-3 && std::abs(v - v2) > 1e-3) {
      EXPECT_EQ(point.negative_pivots, (v > v1 && v < v2) ? 1 : 0) << "v = " << v;
    }
  }
  std::printf("%zu points, worst |lambda P0 - P(v)| = %.3g, %d iterations\n", summary.path.size(), worst,
              summary.iterations);
  EXPECT_LT(worst, 1e-9);
  EXPECT_NEAR(lowest * P0, TrussLoad(v2), 0.1);              // it went down to the lower limit (-2.96)
  EXPECT_GT(ApexDepth(model, summary.path.back()), 2 * kH);  // past the mirror image
  ASSERT_EQ(summary.critical_points.size(), 2u);
  const double limits[2] = {TrussLoad(v1) / P0, TrussLoad(v2) / P0};
  for (int k = 0; k < 2; ++k) {
    const CriticalPoint& c = summary.critical_points[k];
    EXPECT_EQ(c.kind, CriticalPoint::Kind::kLimit);
    std::printf("limit %d: lambda %.15g, closed form %.15g, error %.2g\n", k, c.load_factor, limits[k],
                c.load_factor - limits[k]);
    EXPECT_NEAR(c.load_factor, limits[k], 1e-12);
    EXPECT_NEAR(kH - model.Expand(c.q, c.load_factor)(model.RawIndex(0, 4, kY)), k == 0 ? v1 : v2, 1e-6);
  }
}

// The truss hung from a soft bar (EA_s / l_s = 10 < the truss's largest negative stiffness,
// 38.8 at the flat state), loaded at the bar's lower end: the load point's displacement
// u = v + P l_s / EA_s turns back while the load falls (snap-back), which neither load nor
// displacement control can follow. The bar's lower end is held in x, so it stays straight.
TEST(ArcLength, SnapBackOfATrussOnASoftBar) {
  const double P0 = 4, ls = 0.5, EAs = 5;
  TestScene scene = VonMisesTruss(0);
  scene.beams.push_back(Bar("hanger", {0, kH}, {0, kH - ls}, 2, EAs, 1));
  scene.joints.push_back(Hinge(0, 4, 2, 0));
  SupportSpec guide = Support(SupportSpec::Type::kFixed, 2, 2);
  guide.coordinates = {kX};
  scene.supports.push_back(guide);
  scene.loads.push_back(Force(2, 2, {0, -P0}));
  const Model model = BuildModel(scene);
  const StaticSummary summary = SolveStatic(model, ArcLength(40));
  ASSERT_TRUE(summary.usable()) << summary.BriefReport();
  double worst_load = 0, worst_u = 0, u_peak = 0, u_after_peak = 1e9;
  const int bottom = model.RawIndex(2, 2, kY);
  for (const PathPoint& point : summary.path) {
    const double v = ApexDepth(model, point), P = point.load_factor * P0;
    const double u = (kH - ls) - model.Expand(point.q, point.load_factor)(bottom);
    worst_load = std::max(worst_load, std::abs(P - TrussLoad(v)));
    worst_u = std::max(worst_u, std::abs(u - (v + P * ls / EAs)));
    if (v < kH) u_peak = std::max(u_peak, u);  // before the flat state
    if (v > kH && v < 2 * kH) u_after_peak = std::min(u_after_peak, u);
  }
  std::printf("%zu points, worst load %.3g, worst u %.3g; u rose to %.4f before the flat state, fell to %.4f\n",
              summary.path.size(), worst_load, worst_u, u_peak, u_after_peak);
  EXPECT_LT(worst_load, 1e-9);
  EXPECT_LT(worst_u, 1e-11);
  // The snap-back: u went back by more than a tenth of its travel. Closed form: max of
  // v + P(v)/10 before the flat state, min after it.
  double closed_peak = 0, closed_dip = 1e9;
  for (int k = 1; k < 4000; ++k) {
    const double v = 2 * kH * k / 4000, u = v + TrussLoad(v) * ls / EAs;
    (v < kH ? closed_peak : closed_dip) = v < kH ? std::max(closed_peak, u) : std::min(closed_dip, u);
  }
  EXPECT_GT(u_peak - u_after_peak, 0.1);
  EXPECT_NEAR(u_peak, closed_peak, 0.02);  // sampled at the path's points, not at the peak
  EXPECT_NEAR(u_after_peak, closed_dip, 0.02);
  EXPECT_EQ(summary.critical_points.size(), 2u);
}

// Lee's frame: two members of length 120 (E = 720, A = 6, I = 2), pinned at (0, 0) and
// (120, 120), welded at the corner (0, 120), a dead load down on the beam 24 from the corner.
TestScene LeesFrame(double P0, int elements_per_member) {
  TestScene scene;
  scene.beams.push_back(Bar("column", {0, 0}, {0, 120}, elements_per_member, 4320, 1440));
  scene.beams.push_back(Bar("beam", {0, 120}, {120, 120}, elements_per_member, 4320, 1440));
  scene.supports.push_back(Support(SupportSpec::Type::kPin, 0, 0));
  scene.supports.push_back(Support(SupportSpec::Type::kPin, 1, elements_per_member));
  JointSpec corner = Hinge(0, elements_per_member, 1, 0);
  corner.type = JointSpec::Type::kRigid;
  scene.joints.push_back(corner);
  scene.loads.push_back(Force(1, elements_per_member / 5, {0, -P0}));
  return scene;
}

// Its limit load is published as P L^2/EI = 18.5 (Lee, Manuel and Rossow 1968; P = 1.85 for
// these values, as Schweizerhof and Wriggers 1986 reproduce it with the arc-length method).
// Mesh convergence is checked: 20 and 40 elements per member agree to 2e-4 relative.
TEST(ArcLength, LeesFrameLimitLoad) {
  double limit[2] = {0, 0};
  for (int refinement = 0; refinement < 2; ++refinement) {
    const Model model = BuildModel(LeesFrame(2, 20 << refinement));
    const StaticSummary summary = SolveStatic(model, ArcLength(10));
    ASSERT_TRUE(summary.usable()) << summary.BriefReport();
    ASSERT_GE(summary.critical_points.size(), 1u);
    EXPECT_EQ(summary.critical_points[0].kind, CriticalPoint::Kind::kLimit);
    limit[refinement] = 2 * summary.critical_points[0].load_factor;
    std::printf("%d elements per member: limit load %.10g (%zu points, %d iterations)\n", 20 << refinement,
                limit[refinement], summary.path.size(), summary.iterations);
  }
  EXPECT_NEAR(limit[1], limit[0], 2e-4 * limit[1]);
  EXPECT_NEAR(limit[1], 1.85, 0.01);  // the published figure, to its three digits
}

// Load control past the limit load of Lee's frame: Newton finds an equilibrium on the far
// branch, which a dead load would snap to; the summary says the step jumped across the limit
// point, locates it (the load factor arc-length continuation finds), and keeps the path.
TEST(PathStability, LoadControlJumpAcrossALimitPointIsReported) {
  const Model model = BuildModel(LeesFrame(2, 10));
  StaticOptions options;
  options.load_steps = 10;
  const StaticSummary summary = SolveStatic(model, options);
  const StaticSummary traced = SolveStatic(model, ArcLength(20));
  ASSERT_TRUE(traced.usable() && !traced.critical_points.empty());
  std::printf("%s\n", summary.BriefReport().c_str());
  ASSERT_TRUE(summary.usable());
  EXPECT_NE(summary.warning.find("jumped across a limit point"), std::string::npos) << summary.warning;
  ASSERT_FALSE(summary.critical_points.empty());
  EXPECT_NEAR(summary.critical_points[0].load_factor, traced.critical_points[0].load_factor, 1e-10);
}

// A cantilever column under a compressive dead load stays straight (the load is exactly axial
// and the uniform compression s0 = 1 - N/EA is exact in the element), and its tangent turns
// singular where N s0 = P_E (the second variation EA da^2 + EI/s0^2 w''^2 - N/s0 w'^2, with
// w the transverse displacement). Load control passes the bifurcation on the unstable straight
// branch; the bifurcation is located to the Newton tolerance, and P_E of the mesh converges
// to pi^2 EI / (4 L^2) at fourth order.
TEST(PathStability, ColumnBifurcationIsTheExtensibleEulerLoad) {
  const double L = 1, EI = 1, EA = 1e4, PE = M_PI * M_PI * EI / (4 * L * L);
  const double N = EA * (1 - std::sqrt(1 - 4 * PE / EA)) / 2;  // N (1 - N / EA) = PE
  double previous = 0;
  for (int elements : {8, 16}) {
    TestScene scene;
    scene.beams.push_back(Bar("column", {0, 0}, {L, 0}, elements, EA, EI));
    scene.supports.push_back(Support(SupportSpec::Type::kClamp, 0, 0));
    scene.loads.push_back(Force(0, elements, {-1.5 * N, 0}));
    scene.analysis.load_steps = 4;  // N_c between steps: a step onto it would meet a singular tangent
    const Model model = BuildModel(scene);
    const StaticSummary summary = SolveStatic(model, scene.analysis);
    ASSERT_TRUE(summary.usable()) << summary.BriefReport();
    ASSERT_EQ(summary.critical_points.size(), 1u);
    const CriticalPoint& c = summary.critical_points[0];
    EXPECT_EQ(c.kind, CriticalPoint::Kind::kBifurcation);
    EXPECT_LT(c.load_alignment, 1e-12);
    const double error = 1.5 * c.load_factor / 1 - 1;  // lambda_c * 1.5 N / N - 1
    std::printf("%d elements: N_c / N = %.15g, error %.3g, inertia %d -> %d\n", elements, 1.5 * c.load_factor, error,
                c.negative_pivots_before, c.negative_pivots_after);
    if (previous != 0) {
      EXPECT_NEAR(previous / error, 16, 1.5);  // fourth order
    }
    previous = error;
  }
  EXPECT_LT(std::abs(previous), 1e-6);
}

// The stops: a step count and a path length stop the path where asked (converged, the message
// names the stop); a negative target runs the load the other way (the truss pulled up stays
// stable: no critical point); a path that runs out of its default step budget is a failure.
TEST(ArcLength, StopsWhereAsked) {
  const Model model = BuildModel(VonMisesTruss(4));
  StaticOptions steps = ArcLength(20);
  steps.arc_length.max_steps = 5;
  const StaticSummary by_steps = SolveStatic(model, steps);
  EXPECT_TRUE(by_steps.usable()) << by_steps.BriefReport();
  EXPECT_EQ(by_steps.steps, 5);
  EXPECT_NE(by_steps.message.find("max_steps"), std::string::npos) << by_steps.message;

  StaticOptions length = ArcLength(20);
  length.arc_length.max_path_length = 0.3;
  const StaticSummary by_length = SolveStatic(model, length);
  EXPECT_TRUE(by_length.usable()) << by_length.BriefReport();
  EXPECT_GE(by_length.path.back().path_length, 0.3);
  EXPECT_LT(by_length.path[by_length.path.size() - 2].path_length, 0.3);
  EXPECT_NE(by_length.message.find("max_path_length"), std::string::npos) << by_length.message;
  // Path lengths are in load factor at the initial stiffness: the first step is 1/20 long.
  EXPECT_NEAR(by_length.path[1].path_length, 0.05, 1e-3);

  const StaticSummary pulled = SolveStatic(model, ArcLength(4, -1));
  ASSERT_TRUE(pulled.usable()) << pulled.BriefReport();
  EXPECT_EQ(pulled.load_factor, -1.0);
  EXPECT_TRUE(pulled.critical_points.empty());
  EXPECT_NEAR(4 * pulled.load_factor, TrussLoad(ApexDepth(model, pulled.path.back())), 1e-9);
}

// Options that arc-length continuation cannot take are refused naming the field.
TEST(ArcLength, RefusesWhatItCannotDo) {
  const Model model = BuildModel(VonMisesTruss(4));
  const auto error = [&](const StaticOptions& options, const Model& m) {
    try {
      SolveStatic(m, options);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  StaticOptions ceres = ArcLength(10);
  ceres.solver = StaticOptions::Solver::kCeres;
  EXPECT_EQ(error(ceres, model), "static_options.solver: arc-length continuation runs on Newton only");
  StaticOptions listed = ArcLength(10);
  listed.load_factors = {0.5, 1};
  EXPECT_EQ(error(listed, model),
            "static_options.load_factors: not with arc-length continuation: its steps follow the path");
  StaticOptions zero = ArcLength(10, 0);
  EXPECT_EQ(error(zero, model),
            "static_options.arc_length.target_load_factor: must be nonzero, within +-1000000, got 0");
  EXPECT_EQ(error(ArcLength(10), BuildModel(VonMisesTruss(0))),
            "static_options.control: arc-length continuation needs loads");
  TestScene driven = VonMisesTruss(0);
  driven.driven = testing::Driven({0, 4, "analysis.controlled"}, kY, -0.2);
  EXPECT_EQ(error(ArcLength(10), BuildModel(driven)),
            "static_options.control: arc-length continuation scales the loads; the model drives a coordinate "
            "(displacement control): use one or the other");
}

// The Ceres path reports the tangent's inertia too (it factorizes the tangent at each point):
// below the limit load the truss is stable all the way.
TEST(PathStability, CeresPathHasTheTangentsInertia) {
  TestScene scene = VonMisesTruss(2);
  scene.analysis.load_steps = 4;
  scene.analysis.solver = StaticOptions::Solver::kCeres;
  const StaticSummary summary = SolveStatic(BuildModel(scene), scene.analysis);
  ASSERT_TRUE(summary.usable()) << summary.BriefReport();
  for (const PathPoint& point : summary.path) EXPECT_EQ(point.negative_pivots, 0);
}

}  // namespace
}  // namespace ancf
