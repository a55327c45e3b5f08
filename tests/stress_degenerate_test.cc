// Near-degenerate states (label `stress`, docs/stress-matrix.md): a tip slope driven to
// |r'| -> 0, an element folded back on itself, a beam without bending stiffness, a column
// crushed by its own weight. Every formulation must either say clearly that it stopped
// (a status other than converged, with a message) or give a correct answer; never NaN or
// infinity in anything it reports as converged. "Correct" is checked independently of the
// generated kernels: the converged state must make the total potential, evaluated from the
// element definitions in test_support.h, stationary (central differences in every dof).

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <ancf/element/beam_element.h>
#include <ancf/io/static_output.h>
#include <ancf/model/model.h>
#include <ancf/solvers/static_solver.h>

#include "assembly/force_assembler.h"
#include "assembly/mass_matrix.h"
#include "static_test_scenes.h"
#include "stress_support.h"
#include "test_support.h"

namespace ancf {

using testing::BuildModel;
using testing::TestScene;
namespace {

using testing::Name;

// Total potential of x(q, lambda) from the independent element energies, minus the work of
// the dead nodal forces (the only loads these scenes use besides gravity, handled as the
// constant distributed vector).
double IndependentPotential(const Model& model, const Eigen::VectorXd& q, double lambda) {
  const Eigen::VectorXd x = model.Expand(q, lambda);
  double potential = 0;
  for (const ModelElement& e : model.elements()) {
    Vector8 local;
    for (int k = 0; k < 8; ++k) local(k) = x(e.gather.raw[k]);
    potential += testing::IndependentEnergy(e.element.parameters(), local);
  }
  for (const NodalLoad& load : model.nodal_loads()) {
    EXPECT_EQ(load.type, LoadSpec::Type::kForce) << "only dead forces are handled here";
    potential -= lambda * load.value.dot(x.segment<2>(load.node_raw));
  }
  if (model.distributed_load().size() > 0) potential -= lambda * model.distributed_load().dot(x);
  return potential;
}

// Largest |dPi/dq| by central differences, relative to the force scale the solver reported.
// Steps of 1e-6 of each dof's scale: truncation ~1e-12 and round-off ~eps |Pi| / 1e-6, far
// below the 1e-5 accepted (a state that is not an equilibrium is off by O(1)).
double RelativeStationarity(const Model& model, const Eigen::VectorXd& q, double lambda, double force_scale) {
  const Eigen::VectorXd scale = model.StepScale();
  double worst = 0;
  Eigen::VectorXd p = q;
  for (int d = 0; d < q.size(); ++d) {
    const double h = 1e-6 * scale(d);
    p(d) = q(d) + h;
    const double plus = IndependentPotential(model, p, lambda);
    p(d) = q(d) - h;
    const double minus = IndependentPotential(model, p, lambda);
    p(d) = q(d);
    // A generalized force on a slope dof is a moment: compare it at the structure's size.
    worst = std::max(worst, std::abs(plus - minus) / (2 * h) / scale(d));
  }
  // A state without any internal force (a Lobatto point on a slope of zero length feels
  // none, and nothing else is strained) reports force scale 0: then the bending force scale
  // EI/L^2 is the measure.
  const BeamSpec& beam = model.beams()[0];
  return worst / std::max(force_scale, beam.section.EI / (beam.length * beam.length));
}

struct Outcome {
  std::string status;
  double load_factor = 0;
  double stationarity = NAN;  // converged only
};

// What every static solve must honour, whatever its status: every point of the path it
// keeps is finite (they are reported as converged steps, and written to the output files),
// and so are the tracked results; a stop carries a message; a converged answer is an
// equilibrium of the independent potential.
Outcome CheckHonest(const Model& model, const StaticSummary& summary, const std::string& what) {
  Outcome outcome{StatusName(summary.status), summary.load_factor};
  EXPECT_FALSE(summary.path.empty()) << what;
  for (const PathPoint& p : summary.path) {
    EXPECT_TRUE(p.q.allFinite()) << what << " at load factor " << p.load_factor;
    EXPECT_TRUE(std::isfinite(p.residual_norm)) << what;
  }
  EXPECT_TRUE(std::isfinite(summary.residual_norm)) << what;
  const StaticResults results = ComputeResults(model, {NodeRef{0, model.beams()[0].elements, "tip"}}, summary);
  for (const NodeHistory& h : results.tracked) {
    for (size_t k = 0; k < h.displacement.size(); ++k) {
      EXPECT_TRUE(h.displacement[k].allFinite() && std::isfinite(h.rotation[k])) << what;
    }
  }
  for (const PathPoint& p : summary.path) EXPECT_TRUE(std::isfinite(p.reaction)) << what;
  if (!summary.usable()) {
    EXPECT_FALSE(summary.message.empty()) << what << ": stopped without saying why";
    EXPECT_LT(summary.load_factor, 1.0) << what;
    return outcome;
  }
  EXPECT_EQ(summary.load_factor, 1.0) << what;
  outcome.stationarity = RelativeStationarity(model, summary.q(), 1.0, summary.force_scale);
  EXPECT_LE(outcome.stationarity, 1e-5) << what << ": reported converged, but not an equilibrium";
  return outcome;
}

// A clamped cantilever of `elements` elements, EA L^2/EI = 1e4, no loads; the tip holds
// `fixed_coordinate` at its reference and drives `driven` to `target`, in 10 load steps.
TestScene Driven(const std::pair<std::string, std::string>& formulation, int elements, int fixed_coordinate, int driven,
                 double target) {
  TestScene scene = testing::Cantilever(formulation.first, elements, 1e4, 1.0);
  scene.beams[0].section.quadrature = formulation.second;
  SupportSpec fixed;
  fixed.type = SupportSpec::Type::kFixed;
  fixed.node = testing::Tip(scene);
  fixed.coordinates = {fixed_coordinate};
  fixed.path = "supports[1]";
  scene.supports.push_back(fixed);
  scene.driven = testing::Driven(testing::Tip(scene), driven, target);
  scene.analysis.load_steps = 10;
  return scene;
}

// The tip slope held at slope_y = 0 and its slope_x driven from 1 down to 0.1, 1e-3, 0 and
// -0.5 (through zero: the slope reverses): |r'| at the tip goes to 0, where the Gauss
// models' curvature r' x r'' / |r'|^2 (or ^3) has a pole.
TEST(StressDegenerate, TipSlopeDrivenToZeroLength) {
  for (const auto& formulation : AvailableFormulations()) {
    for (int elements : {1, 8}) {
      for (double target : {0.1, 1e-3, 0.0, -0.5}) {
        const TestScene scene = Driven(formulation, elements, kSlopeY, kSlopeX, target);
        const Model model = BuildModel(scene);
        const StaticSummary summary = SolveStatic(model, scene.analysis);
        const std::string what =
            Name(formulation) + " " + std::to_string(elements) + " elements, slope_x -> " + std::to_string(target);
        const Outcome o = CheckHonest(model, summary, what);
        std::printf("%-28s n=%d slope_x->%-6g %-13s lambda %.4f stationarity %.1e\n", Name(formulation).c_str(),
                    elements, target, o.status.c_str(), o.load_factor, o.stationarity);
        if (summary.usable()) {
          const int v = model.RawIndex(testing::Tip(scene), kSlopeX);
          EXPECT_NEAR(model.Expand(summary.q(), 1.0)(v), target, 1e-15) << what;  // the drive holds
        }
      }
    }
  }
}

// The tip (y held at 0) driven along x from L = 1 to 0.5, 1e-3, 0 and -0.5: the beam is
// pushed into its root, the single element's chord shrinks to zero length and then reverses
// (folded back on itself); with 8 elements the straight, symmetric branch is followed
// through its buckling loads.
TEST(StressDegenerate, ElementFoldedBackOnItself) {
  for (const auto& formulation : AvailableFormulations()) {
    for (int elements : {1, 8}) {
      for (double target : {0.5, 1e-3, 0.0, -0.5}) {
        const TestScene scene = Driven(formulation, elements, kY, kX, target);
        const Model model = BuildModel(scene);
        const StaticSummary summary = SolveStatic(model, scene.analysis);
        const std::string what =
            Name(formulation) + " " + std::to_string(elements) + " elements, tip x -> " + std::to_string(target);
        const Outcome o = CheckHonest(model, summary, what);
        std::printf("%-28s n=%d tip x->%-6g %-13s lambda %.4f stationarity %.1e\n", Name(formulation).c_str(), elements,
                    target, o.status.c_str(), o.load_factor, o.stationarity);
      }
    }
  }
}

// A string: EI = 0 (and EI = 1e-6, EA L^2/EI = 1e10). At zero load the straight string has
// no transverse stiffness at all, so Newton's first tangent may be singular: then it must
// say so. If it converges, an axial pull P must give the closed form of each strain measure
// to round-off (u = P L/EA for |r'| - 1 and the chord frame's r'.i - 1; for the Green strain
// E = (s^2 - 1)/2 of the stretch s, P = dU/ds = EA E s, so s^3 - s = 2 P/EA), and a
// transverse load an equilibrium (CheckHonest).
TEST(StressDegenerate, StringWithoutBendingStiffness) {
  for (const auto& formulation : AvailableFormulations()) {
    for (double EI : {0.0, 1e-6}) {
      for (bool transverse : {true, false}) {
        TestScene scene = testing::S1(formulation.first, 8, 1.0, 1, 1e4);
        scene.beams[0].section.quadrature = formulation.second;
        scene.beams[0].section.EI = EI;
        const double P = 100, EA = 1e4;  // 1 % strain
        scene.loads[0].value = transverse ? Eigen::Vector2d(0, -P) : Eigen::Vector2d(P, 0);
        const Model model = BuildModel(scene);
        const StaticSummary summary = SolveStatic(model, scene.analysis);
        const std::string what =
            Name(formulation) + " EI = " + std::to_string(EI) + (transverse ? " transverse" : " axial");
        const Outcome o = CheckHonest(model, summary, what);
        std::printf("%-28s EI=%-5g %-10s %-13s lambda %.4f stationarity %.1e\n", Name(formulation).c_str(), EI,
                    transverse ? "transverse" : "axial", o.status.c_str(), o.load_factor, o.stationarity);
        if (transverse || !summary.usable()) continue;
        double stretch = 1 + P / EA;
        if (formulation.first == "berzeri_shabana") {  // the cubic's root by Newton, to round-off
          for (int k = 0; k < 20; ++k)
            stretch -= (stretch * stretch * stretch - stretch - 2 * P / EA) / (3 * stretch * stretch - 1);
        }
        const double u = stretch - 1;
        const int v = model.RawIndex(testing::Tip(scene), kX);
        EXPECT_NEAR(model.Expand(summary.q(), 1.0)(v) - 1.0, u, 1e-12) << what;
      }
    }
  }
}

// A vertical column of 8 elements clamped at its foot, its weight 2 EA (more than any
// compression |r'| - 1 >= -1 can carry), released from rest and integrated over 0.1 s with
// generalized-alpha: it crushes toward |r'| = 0 and folds. Every accepted state must be
// finite, and a run that stops must say where.
TEST(StressDegenerate, ColumnCrushedByItsWeightInDynamics) {
  for (const auto& formulation : AvailableFormulations()) {
    TestScene scene = testing::Cantilever(formulation.first, 8, 1e2, 1.0);
    scene.beams[0].section.quadrature = formulation.second;
    scene.beams[0].direction = Eigen::Vector2d(0, 1);
    scene.beams[0].section.rhoA = 1;
    LoadSpec gravity;
    gravity.type = LoadSpec::Type::kGravity;
    gravity.value = Eigen::Vector2d(0, -200);  // weight rhoA g L = 200 = 2 EA
    scene.loads.push_back(gravity);
    scene.dynamic.end_time = 0.1;
    scene.dynamic.time_step = 1e-3;
    scene.dynamic.min_time_step = 1e-7;
    const Model model = BuildModel(scene);
    const ForceAssembler system(model);
    const SparseMatrix M = AssembleMassMatrix(model);
    double E0 = NAN, drift = 0, largest_kinetic = 0;
    bool finite = true;
    double lowest_tip = 1, shortest_slope = 1;
    const int tip = model.RawIndex(testing::Tip(scene), kY);
    const DynamicSummary summary = testing::RunGeneralizedAlpha(model, scene.dynamic, [&](const DynamicState& s) {
      finite = finite && s.q.allFinite() && s.v.allFinite() && s.qdd.allFinite() && std::isfinite(s.t);
      const Eigen::VectorXd x = model.Expand(s.q, 1.0);
      lowest_tip = std::min(lowest_tip, x(tip));
      const double kinetic = 0.5 * s.v.dot(M * s.v);
      const double E = kinetic + system.TotalPotential(s.q, 1.0, model.reference());
      if (std::isnan(E0)) E0 = E;
      drift = std::max(drift, std::abs(E - E0));
      largest_kinetic = std::max(largest_kinetic, kinetic);
      for (int node = 0; node <= 8; ++node) {
        shortest_slope = std::min(shortest_slope, x.segment<2>(model.RawIndex(0, node, kSlopeX)).norm());
      }
    });
    std::printf(
        "%-28s crushed column: %s at t = %.4f (%d steps, %d rejected), lowest tip y %.3f, shortest |r'| %.3f, energy "
        "drift %.1e of %.1f%s%s\n",
        Name(formulation).c_str(), StatusName(summary.status), summary.time_reached, summary.steps,
        summary.rejected_steps, lowest_tip, shortest_slope, drift, largest_kinetic, summary.message.empty() ? "" : ": ",
        summary.message.c_str());
    EXPECT_TRUE(finite) << Name(formulation);
    // Not NaN-free nonsense either: without dissipation (rho_inf = 1) the energy balance
    // holds to the integrator's error, measured 0.2-1.3 % of the largest kinetic energy
    // through the collapse for the Gauss rules and 1.0-3.2 % for the Lobatto ones, whose
    // axial points sit on the nodes where |r'| crosses 0 (h = 1e-3, while |r'| reaches
    // 0.000-0.014); an unstable or garbage state would break it by orders of magnitude.
    EXPECT_LT(drift, 0.05 * largest_kinetic) << Name(formulation);
    EXPECT_LT(lowest_tip, 0.9) << Name(formulation) << ": it did not move";
    if (summary.usable()) {
      EXPECT_EQ(summary.time_reached, scene.dynamic.end_time);
    } else {
      EXPECT_FALSE(summary.message.empty()) << Name(formulation);
      EXPECT_LT(summary.time_reached, scene.dynamic.end_time);
    }
  }
}

}  // namespace
}  // namespace ancf
