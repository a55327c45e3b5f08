// The discrete gradient of the strain energy (ForceAssembler::DiscreteGradient,
// DynamicSystem::DiscreteGradientForces; docs/dynamics.md, "Discrete gradient"), for every
// formulation and rule, straight and curved: the energy identity against
// ForceAssembler::StrainEnergy over large steps, with supports too; orthogonality to the
// rigid motions of a free beam; consistency with the midpoint gradient at second order;
// rigid and nearly rigid steps; element steps whose N is all rounding; the tangent against
// Evaluate's and what it leaves out (finite differences); loads at the midpoint (dead forces
// and gravity exact, moments with the error of the midpoint slope) and damping.

#include "assembly/discrete_gradient.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <ancf/model/model.h>
#include <ancf/model/model_builder.h>

#include "assembly/force_assembler.h"
#include "common/kernel_counters.h"
#include "dynamics/dynamic_system.h"

namespace ancf {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kLength = 1, kEA = 1e4, kEI = 1;
constexpr int kElements = 4;

using Entry = std::pair<std::string, std::string>;

struct Case {
  Entry entry;
  bool curved;
  std::string Name() const { return entry.first + "/" + entry.second + (curved ? " curved" : " straight"); }
};

// Every formulation and rule, straight and curved (a circular arc through 1.2 rad).
std::vector<Case> Cases() {
  std::vector<Case> cases;
  for (const Entry& entry : AvailableFormulations()) {
    for (bool curved : {false, true}) cases.push_back({entry, curved});
  }
  return cases;
}

enum class Ends { kFree, kClamped, kPinned };

Model Beam(const Case& c, Ends ends) {
  BeamSpec beam;
  beam.name = "b";
  beam.start = Eigen::Vector2d(0.3, -0.2);
  beam.direction = Eigen::Vector2d(1, 0.4);
  beam.elements = kElements;
  if (c.curved) {
    beam.shape = BeamSpec::Shape::kArc;
    beam.radius = kLength / 1.2;
    beam.angle = 1.2;
  } else {
    beam.length = kLength;
  }
  beam.section.EA = kEA;
  beam.section.EI = kEI;
  beam.section.rhoA = 1;
  beam.section.formulation = c.entry.first;
  beam.section.quadrature = c.entry.second;
  ModelBuilder builder;
  const int b = builder.AddBeam(beam);
  if (ends != Ends::kFree) {
    SupportSpec support;
    support.type = ends == Ends::kClamped ? SupportSpec::Type::kClamp : SupportSpec::Type::kPin;
    support.node = builder.Start(b);
    builder.AddSupport(support);
  }
  return builder.Build();
}

// The dofs of a free model at raw state x (each dof is one raw coordinate).
Eigen::VectorXd Dofs(const Model& model, const Eigen::VectorXd& x) {
  Eigen::VectorXd q(model.num_dofs());
  for (int d = 0; d < model.num_dofs(); ++d) q(d) = x(model.DofRaw(d));
  return q;
}

// Every node's position rotated by theta about the origin and moved by t, its slope rotated:
// a rigid motion of the raw state x.
Eigen::VectorXd Rigid(const Eigen::VectorXd& x, double theta, const Eigen::Vector2d& t) {
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(theta).toRotationMatrix();
  Eigen::VectorXd y = x;
  for (int v = 0; v < x.size(); v += 4) {
    y.segment<2>(v) = R * x.segment<2>(v) + t;
    y.segment<2>(v + 2) = R * x.segment<2>(v + 2);
  }
  return y;
}

// Random nodal perturbations of x: positions by `amplitude` times the element length, slopes
// by `amplitude` (strains and slope turns of that order).
Eigen::VectorXd Perturbed(std::mt19937& rng, const Eigen::VectorXd& x, double amplitude) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::VectorXd y = x;
  for (int v = 0; v < x.size(); ++v) y(v) += amplitude * unit(rng) * (v % 4 < 2 ? kLength / kElements : 1.0);
  return y;
}

// The rotation generator of the whole free model at q: A applied to every 2-vector.
Eigen::VectorXd RotationGenerator(const Model& model, const Eigen::VectorXd& q) {
  const Eigen::VectorXd x = model.Expand(q, 1.0);
  Eigen::VectorXd w(x.size());
  for (int v = 0; v < x.size(); v += 2) w.segment<2>(v) = Eigen::Vector2d(-x(v + 1), x(v));
  return Dofs(model, w);
}

Eigen::VectorXd Translation(const Model& model, int axis) {
  Eigen::VectorXd t = Eigen::VectorXd::Zero(model.num_raw());
  for (int v = axis; v < t.size(); v += 4) t(v) = 1;
  return Dofs(model, t);
}

struct Step {
  Eigen::VectorXd R;  // the discrete-gradient residual
  double scale = 0;   // its force scale
};

Step DiscreteGradient(const ForceAssembler& forces, const Eigen::VectorXd& q0, const Eigen::VectorXd& q1) {
  Step s;
  s.scale = forces.DiscreteGradient(q0, q1, 1.0, &s.R, nullptr);
  return s;
}

Eigen::VectorXd Gradient(const ForceAssembler& forces, const Eigen::VectorXd& q) {
  Eigen::VectorXd R;
  forces.Evaluate(q, 1.0, &R, nullptr);
  return R;
}

// Element e's 8 coordinates in the raw state x.
Vector8 ElementState(const Model& model, int e, const Eigen::VectorXd& x) {
  Vector8 xe;
  for (int c = 0; c < 8; ++c) xe(c) = x(model.elements()[e].gather.raw[c]);
  return xe;
}

// The rounding estimate S of N = U(x1) - U(x0) - g . Delta for one element step
// (assembly/discrete_gradient.h), recomputed here from the element kernels, and N itself.
struct ElementStep {
  double N = 0, S = 0;
  Vector8 g;  // dU/dx at the turned midpoint, less its rigid components at the midpoint
};

ElementStep MeasureStep(const BeamElement& element, const Vector8& x0, const Vector8& x1) {
  ElementStep step;
  const Vector8 m = 0.5 * (x0 + x1), delta = x1 - x0;
  element.EnergyForce(TurnedMidpoint(x0, x1), &step.g);
  step.g = RigidComplement(m, step.g);
  const double U0 = element.Energy(x0), U1 = element.Energy(x1);
  step.N = (U1 - U0) - step.g.dot(delta);
  const double rho = std::sqrt((m.segment<2>(4) - m.segment<2>(0)).squaredNorm() + m.segment<2>(2).squaredNorm() +
                               m.segment<2>(6).squaredNorm());
  const ElementParameters& p = element.parameters();
  const double k = p.EA * p.length + 36 * p.EI / p.length;
  const double U = std::abs(U0) + std::abs(U1);
  step.S = kEps * (U + step.g.norm() * (delta.norm() + rho) + std::sqrt(2 * U * k));
  return step;
}

// What the energy identity is held to. in_play: U(q0) + U(q1) + sum |R_i (q1 - q0)_i|, the
// sizes its sums are rounded against (64 eps of it allowed). noise: the elements' S summed;
// an element whose correction is left out as round-off moves the energy by up to
// kNoiseFactor S.
struct EnergyCheck {
  double defect = 0;  // R . (q1 - q0) - (U(q1) - U(q0))
  double in_play = 0, noise = 0;
  double bound() const { return 64 * kEps * in_play + kNoiseFactor * noise; }
};

EnergyCheck CheckEnergy(const Model& model, const ForceAssembler& forces, const Eigen::VectorXd& q0,
                        const Eigen::VectorXd& q1) {
  const Eigen::VectorXd R = DiscreteGradient(forces, q0, q1).R;
  const double U0 = forces.StrainEnergy(q0, 1.0), U1 = forces.StrainEnergy(q1, 1.0);
  EnergyCheck check;
  check.defect = R.dot(q1 - q0) - (U1 - U0);
  check.in_play = U0 + U1 + R.cwiseProduct(q1 - q0).cwiseAbs().sum();
  const Eigen::VectorXd x0 = model.Expand(q0, 1.0), x1 = model.Expand(q1, 1.0);
  for (int e = 0; e < static_cast<int>(model.elements().size()); ++e) {
    check.noise += MeasureStep(model.elements()[e].element, ElementState(model, e, x0), ElementState(model, e, x1)).S;
  }
  return check;
}

// Element steps where N is nothing but rounding: exactly rigid ones (a state near the
// origin, turned about it, so that x1 carries no rounding beyond eps |rho|), and steps of
// 1e-6 .. 1e-10 of the strain, for every formulation and rule, straight and curved, l from
// 0.01 to 10, EA l^2 / EI from 1 to 1e6, strains from 1e-8 to 1e-1. N stays within a small
// multiple of S (1.03 measured here, 1.42 over 4.3e6 such steps), so the correction is
// always left out: the discrete gradient is g bit for bit.
TEST(DiscreteGradient, RoundingStepsLeaveTheMidpointGradient) {
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double worst = 0;
  int samples = 0;
  for (const Entry& entry : AvailableFormulations()) {
    for (bool curved : {false, true}) {
      for (double l : {0.01, 1.0, 10.0}) {
        for (double slenderness : {1.0, 1e3, 1e6}) {
          SCOPED_TRACE(entry.first + "/" + entry.second + (curved ? " curved" : " straight") +
                       " l = " + std::to_string(l) + ", EA l^2/EI = " + std::to_string(slenderness));
          ElementParameters p;
          p.length = l;
          p.EA = kEA;
          p.EI = kEA * l * l / slenderness;
          p.formulation = entry.first;
          p.quadrature = entry.second;
          Vector8 reference = RigidPlacement(0, 0, 0, l);
          if (curved) {
            reference << 0, 0, std::cos(-0.15), std::sin(-0.15), 0.9989 * l, 0, std::cos(0.15), std::sin(0.15);
            p.reference_shape = reference;
          }
          const BeamElement element = BeamElement::Create(p);
          for (int trial = 0; trial < 60; ++trial) {
            const double strain = std::pow(10.0, -1 - 7 * std::abs(unit(rng)));
            Vector8 x0 = reference;
            for (int c = 0; c < 8; ++c) x0(c) += strain * unit(rng) * (c % 4 < 2 ? l : 1.0);
            const Eigen::Vector2d shift = l * Eigen::Vector2d(unit(rng), unit(rng)) - x0.segment<2>(0);
            x0.segment<2>(0) += shift;
            x0.segment<2>(4) += shift;
            const Eigen::Matrix2d R = Eigen::Rotation2Dd(2.5 * unit(rng)).toRotationMatrix();
            Vector8 rigid, small = x0;
            for (int k = 0; k < 4; ++k) rigid.segment<2>(2 * k) = R * x0.segment<2>(2 * k);
            const double size = strain * std::pow(10.0, -6 - 4 * std::abs(unit(rng)));
            for (int c = 0; c < 8; ++c) small(c) += size * unit(rng) * (c % 4 < 2 ? l : 1.0);
            for (const Vector8* x1 : {&rigid, &small}) {
              const ElementStep step = MeasureStep(element, x0, *x1);
              Vector8 gradient;
              ElementDiscreteGradient(element, x0, *x1, &gradient, nullptr);
              EXPECT_EQ(gradient, step.g);
              EXPECT_LE(std::abs(step.N), 4 * step.S);
              worst = std::max(worst, std::abs(step.N) / step.S);
              ++samples;
            }
          }
        }
      }
    }
  }
  std::printf("rounding-only steps: |N| <= %.2f S over %d element steps, the correction left out in all\n", worst,
              samples);
}

TEST(DiscreteGradient, EnergyIdentityOverLargeSteps) {
  std::mt19937 rng(11);
  double worst = 0;
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.Name());
    const Model model = Beam(c, Ends::kFree);
    const ForceAssembler forces(model);
    for (int trial = 0; trial < 4; ++trial) {
      const Eigen::VectorXd x0 = Perturbed(rng, model.reference(), 0.05);
      const Eigen::VectorXd x1 = Rigid(Perturbed(rng, x0, 0.05), 1.0, Eigen::Vector2d(0.4, -0.3));
      const EnergyCheck check = CheckEnergy(model, forces, Dofs(model, x0), Dofs(model, x1));
      EXPECT_LT(std::abs(check.defect), 64 * kEps * check.in_play);
      worst = std::max(worst, std::abs(check.defect) / check.in_play);
    }
  }
  std::printf("energy identity, large steps: worst defect %.2e of the energy in play\n", worst);
}

// The free beam's R against the translations and the rotation generator at q_mid, each
// relative to force_scale |w|_1: the largest element force entry times the generator's
// entries, what the products are rounded against.
double MomentumDefect(const Model& model, const ForceAssembler& forces, const Eigen::VectorXd& q0,
                      const Eigen::VectorXd& q1) {
  const Step s = DiscreteGradient(forces, q0, q1);
  double worst = 0;
  for (const Eigen::VectorXd& w :
       {Translation(model, 0), Translation(model, 1), RotationGenerator(model, 0.5 * (q0 + q1))}) {
    worst = std::max(worst, std::abs(s.R.dot(w)) / (s.scale * w.lpNorm<1>()));
  }
  return worst;
}

TEST(DiscreteGradient, OrthogonalToTheRigidMotionsOfAFreeBeam) {
  std::mt19937 rng(12);
  double worst = 0;
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.Name());
    const Model model = Beam(c, Ends::kFree);
    const ForceAssembler forces(model);
    for (int trial = 0; trial < 4; ++trial) {
      const Eigen::VectorXd x0 = Rigid(Perturbed(rng, model.reference(), 0.05), 0.3, Eigen::Vector2d(5, 2));
      const Eigen::VectorXd x1 = Rigid(Perturbed(rng, x0, 0.05), 1.0, Eigen::Vector2d(0.4, -0.3));
      const double defect = MomentumDefect(model, forces, Dofs(model, x0), Dofs(model, x1));
      EXPECT_LT(defect, 16 * kEps);
      worst = std::max(worst, defect);
    }
  }
  std::printf("momentum, large steps: worst |R . w| %.2e of force scale |w|_1\n", worst);
}

// R(q0, q0 + s p) - dU/dq(q0 + s p / 2) = O(s^2), p a rotation of 1 rad with strains of 5 %:
// the error's ratio between successive s = 1e-1 .. 1e-4 (100 at second order). Below, at
// s = 1e-5 .. 1e-12, where N sinks into its rounding error, the error keeps to C s^2 (C
// from s = 1e-4) or to round-off, 512 eps of the force scale: no rounding error is divided
// by |Delta|.
TEST(DiscreteGradient, ConsistentWithTheMidpointGradientAtSecondOrder) {
  std::mt19937 rng(13);
  double min_ratio = 1e300, max_ratio = 0, worst_small = 0;
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.Name());
    const Model model = Beam(c, Ends::kFree);
    const ForceAssembler forces(model);
    const Eigen::VectorXd x0 = Perturbed(rng, model.reference(), 0.05);
    const Eigen::VectorXd q0 = Dofs(model, x0);
    const Eigen::VectorXd p = Dofs(model, Rigid(Perturbed(rng, x0, 0.05), 1.0, Eigen::Vector2d(0.4, -0.3))) - q0;
    double previous = 0, C = 0;
    for (double s = 1e-1; s > 0.5e-12; s /= 10) {
      const Eigen::VectorXd q1 = q0 + s * p;
      const Step step = DiscreteGradient(forces, q0, q1);
      const double error = (step.R - Gradient(forces, 0.5 * (q0 + q1))).norm();
      if (s > 0.5e-4) {
        if (previous > 0) {
          const double ratio = previous / error;
          EXPECT_GT(ratio, 90);
          EXPECT_LT(ratio, 111);
          min_ratio = std::min(min_ratio, ratio);
          max_ratio = std::max(max_ratio, ratio);
        }
        previous = error;
        C = error / (s * s);
      } else {
        // The turned midpoint's rotation and the projection of g round at a few eps of the
        // force per element and coordinate: 512 eps of the force scale (measured up to 170).
        const double allowed = std::max(2 * C * s * s, 512 * kEps * step.scale);
        EXPECT_LE(error, allowed) << "s = " << s;
        worst_small = std::max(worst_small, error / allowed);
      }
    }
  }
  std::printf("consistency: error ratio per decade of s in [%.2f, %.2f]; below 1e-4, %.2e of its bound\n", min_ratio,
              max_ratio, worst_small);
}

// Rigid steps (1 rad and a translation) with a deformation of size delta on top, from the
// stress-free reference and from a strained state: finite, both identities, R within the
// bound below of dU/dq(q_mid), and no force at all for the stress-free state's rigid step.
TEST(DiscreteGradient, RigidAndNearlyRigidSteps) {
  std::mt19937 rng(14);
  double worst_energy = 0, worst_momentum = 0, worst_bound = 0, worst_rigid = 0;
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.Name());
    const Model model = Beam(c, Ends::kFree);
    const ForceAssembler forces(model);
    for (double start : {0.0, 0.02}) {
      const Eigen::VectorXd x0 = Perturbed(rng, model.reference(), start);
      const Eigen::VectorXd deformation = Perturbed(rng, Eigen::VectorXd::Zero(x0.size()), 1.0);
      for (double delta : {1e-2, 1e-5, 1e-8, 1e-11, 1e-13, 1e-15, 0.0}) {
        SCOPED_TRACE(delta);
        const Eigen::VectorXd x1 = Rigid(x0 + delta * deformation, 1.0, Eigen::Vector2d(0.4, -0.3));
        const Eigen::VectorXd q0 = Dofs(model, x0), q1 = Dofs(model, x1);
        const Step s = DiscreteGradient(forces, q0, q1);
        ASSERT_TRUE(s.R.allFinite());
        // |gradU_e - g_e| = |N| / |d| is at most the largest deviation of the mean of the end
        // gradients from g_e along the steps from the rigid one to this one (mean value
        // theorem; docs/dynamics.md): for a nearly rigid step, about |g_e| plus the end
        // gradients, summed here over the elements.
        const Eigen::VectorXd xm = 0.5 * (x0 + x1);
        double bound = 0;
        for (int e = 0; e < kElements; ++e) {
          Vector8 f;
          for (const Eigen::VectorXd* x : {&x0, &x1, &xm}) {
            model.elements()[e].element.EnergyForce(ElementState(model, e, *x), &f);
            bound += f.norm();
          }
        }
        const double deviation = (s.R - Gradient(forces, 0.5 * (q0 + q1))).norm();
        EXPECT_LE(deviation, bound);
        worst_bound = std::max(worst_bound, deviation / bound);
        const EnergyCheck energy = CheckEnergy(model, forces, q0, q1);
        EXPECT_LE(std::abs(energy.defect), energy.bound());
        worst_energy = std::max(worst_energy, std::abs(energy.defect) / energy.bound());
        const double momentum = MomentumDefect(model, forces, q0, q1);
        EXPECT_LT(momentum, 16 * kEps);
        worst_momentum = std::max(worst_momentum, momentum);
        // A rigid step of the stress-free state: no force at its halfway state (the midpoint
        // gradient dU/dq(q_mid) is the shrunken midpoint's spurious compression).
        if (delta == 0 && start == 0) {
          EXPECT_LT(s.R.norm(), 1e-12 * bound);
          worst_rigid = std::max(worst_rigid, s.R.norm() / bound);
        }
      }
    }
  }
  std::printf(
      "nearly rigid: energy defect %.2f of its bound, momentum %.2e, |R - g| %.3f of its bound; rigid, stress-free: "
      "|R| %.2e of that bound\n",
      worst_energy, worst_momentum, worst_bound, worst_rigid);
}

TEST(DiscreteGradient, EnergyIdentityWithSupports) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double worst = 0;
  for (const Case& c : Cases()) {
    for (Ends ends : {Ends::kClamped, Ends::kPinned}) {
      SCOPED_TRACE(c.Name() + (ends == Ends::kClamped ? " clamped" : " pinned"));
      const Model model = Beam(c, ends);
      const ForceAssembler forces(model);
      for (int trial = 0; trial < 3; ++trial) {
        Eigen::VectorXd q0 = model.ReferenceDofs(), q1 = q0;
        for (int d = 0; d < q0.size(); ++d) {
          const double size = model.Kind(model.DofRaw(d)) == RawKind::kPosition ? kLength / kElements : 1.0;
          q0(d) += 0.05 * size * unit(rng);
          q1(d) = q0(d) + 0.3 * size * unit(rng);
        }
        const EnergyCheck check = CheckEnergy(model, forces, q0, q1);
        EXPECT_LT(std::abs(check.defect), 64 * kEps * check.in_play);
        worst = std::max(worst, std::abs(check.defect) / check.in_play);
      }
    }
  }
  std::printf("energy identity with supports: worst defect %.2e of the energy in play\n", worst);
}

Eigen::MatrixXd Dense(const SparseMatrix& A) {
  return Eigen::MatrixXd(A);
}

// The tangent is K at the turned midpoints, m + O(|Delta|^2): it departs from K(q_mid) at
// second order in the step (ratio ~100 per decade; 50..200 allowed), through the assembly
// (a rotated clamp: a gather that is no selection), with the kernel calls the header states.
TEST(DiscreteGradient, TangentIsTheStiffnessNearTheMidpoint) {
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double worst_ratio = 1e300;
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.Name());
    const Model model = Beam(c, Ends::kClamped);
    const ForceAssembler forces(model);
    const Eigen::VectorXd q0 = model.ReferenceDofs();
    Eigen::VectorXd p = q0;
    for (int d = 0; d < p.size(); ++d) p(d) = unit(rng);
    double previous = 0;
    for (const double s : {1e-2, 1e-3}) {
      const Eigen::VectorXd q1 = q0 + s * p;
      Eigen::VectorXd R, R_mid;
      SparseMatrix K, K_mid;
      kernel_counters::Reset();
      forces.DiscreteGradient(q0, q1, 1.0, &R, &K);
      const kernel_counters::Snapshot counts = kernel_counters::Read();
      EXPECT_EQ(counts.energy, 2 * kElements);
      EXPECT_EQ(counts.hessian, kElements);
      EXPECT_EQ(counts.gradient, 0);
      forces.Evaluate(0.5 * (q0 + q1), 1.0, &R_mid, &K_mid);
      const double difference = (Dense(K) - Dense(K_mid)).cwiseAbs().maxCoeff() / Dense(K_mid).cwiseAbs().maxCoeff();
      if (previous > 0) {
        EXPECT_GT(previous / difference, 50);
        EXPECT_LT(previous / difference, 200);
        worst_ratio = std::min(worst_ratio, previous / difference);
      }
      previous = difference;
    }
  }
  std::printf("tangent: difference from K(q_mid) falls by at least %.1f per decade of the step\n", worst_ratio);
}

// A cantilever (clamped start) with a dead tip force, gravity and, if `moment`, a tip moment.
Model LoadedCantilever(bool moment, const std::optional<TimeFunction>& gravity_function = std::nullopt) {
  BeamSpec beam;
  beam.name = "b";
  beam.length = kLength;
  beam.elements = kElements;
  beam.section.EA = kEA;
  beam.section.EI = kEI;
  beam.section.rhoA = 1;
  beam.section.formulation = "gerstmayr_irschik";
  ModelBuilder builder;
  const int b = builder.AddBeam(beam);
  SupportSpec clamp;
  clamp.node = builder.Start(b);
  builder.AddSupport(clamp);
  LoadSpec force;
  force.node = builder.End(b);
  force.value = Eigen::Vector2d(3, -5);
  builder.AddLoad(force);
  LoadSpec gravity;
  gravity.type = LoadSpec::Type::kGravity;
  gravity.value = Eigen::Vector2d(0.5, -9.81);
  gravity.function = gravity_function;
  builder.AddLoad(gravity);
  if (moment) {
    LoadSpec tip;
    tip.type = LoadSpec::Type::kMoment;
    tip.node = builder.End(b);
    tip.moment = 7;
    builder.AddLoad(tip);
  }
  return builder.Build();
}

// A step that deforms the cantilever at random and turns its tip slope by phi, its length kept.
Eigen::VectorXd TurnTip(const Model& model, const Eigen::VectorXd& q0, double phi, std::mt19937* rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::VectorXd q1 = q0;
  for (int d = 0; d < q1.size(); ++d) q1(d) += 0.02 * unit(*rng);
  const int tip = model.RawIndex(0, kElements, kSlopeX);
  const Eigen::VectorXd x0 = model.Expand(q0, 1.0);
  const Eigen::Vector2d s1 = Eigen::Rotation2Dd(phi) * x0.segment<2>(tip);
  for (int d = 0; d < q1.size(); ++d) {
    if (model.DofRaw(d) == tip) q1(d) = s1.x();
    if (model.DofRaw(d) == tip + 1) q1(d) = s1.y();
  }
  return q1;
}

// Loads at the midpoint: R . (q1 - q0) = U(q1) - U(q0) - W with W the exact work of the dead
// force and gravity (LoadWork), to round-off; a moment M works M 2 tan(phi/2) at the midpoint
// slope instead of M phi (the slope turning by phi at constant length), so the defect is
// M (phi - 2 tan(phi/2)) ~ -M phi^3 / 12.
TEST(DiscreteGradient, LoadsAtTheMidpoint) {
  std::mt19937 rng(17);
  for (bool moment : {false, true}) {
    const Model model = LoadedCantilever(moment);
    const ForceAssembler forces(model);
    const Eigen::VectorXd q0 = model.ReferenceDofs();
    for (double phi : {0.01, 0.1, 0.5}) {
      SCOPED_TRACE(std::string(moment ? "moment" : "no moment") + ", phi " + std::to_string(phi));
      const Eigen::VectorXd q1 = TurnTip(model, q0, phi, &rng);
      Eigen::VectorXd R;
      forces.DiscreteGradient(q0, q1, 1.0, &R, nullptr);
      const double U0 = forces.StrainEnergy(q0, 1.0), U1 = forces.StrainEnergy(q1, 1.0);
      const double W = forces.LoadWork(model.Expand(q0, 1.0), model.Expand(q1, 1.0));
      const double defect = R.dot(q1 - q0) - (U1 - U0 - W);
      const double in_play = U0 + U1 + R.cwiseProduct(q1 - q0).cwiseAbs().sum();
      const double expected = moment ? 7 * (phi - 2 * std::tan(phi / 2)) : 0.0;
      EXPECT_NEAR(defect, expected, 64 * kEps * in_play);
      if (moment) {
        std::printf("moment: turn %.2f rad, energy defect %.4e = M (phi - 2 tan(phi/2)), %.2e of M phi\n", phi, defect,
                    std::abs(defect) / (7 * phi));
      }
    }
  }
}

// DynamicSystem::DiscreteGradientForces: loads with their time functions at t_mid, damping
// at (q_mid, v_mid), K and C as Forces gives them at the midpoint.
TEST(DiscreteGradient, DynamicSystemForcesAtTheMidpoint) {
  TimeFunction ramp;
  ramp.type = TimeFunction::Type::kRamp;
  ramp.rate = 2;
  const Model model = LoadedCantilever(false, ramp);
  DampingOptions damping;
  damping.strain_rate = 1e-3;
  damping.mass_proportional = 0.1;
  const DynamicSystem system(model, damping);
  std::mt19937 rng(18);
  const Eigen::VectorXd q0 = model.ReferenceDofs();
  const Eigen::VectorXd q1 = TurnTip(model, q0, 0.3, &rng);
  const double h = 0.01, t_mid = 0.37;
  const Eigen::VectorXd v_mid = (q1 - q0) / h, q_mid = 0.5 * (q0 + q1);
  Eigen::VectorXd F, F_mid;
  SparseMatrix K, C, K_mid, C_mid;
  system.DiscreteGradientForces(q0, q1, v_mid, t_mid, &F, &K, &C);
  system.Forces(q_mid, v_mid, t_mid, &F_mid, &K_mid, &C_mid);
  // F . (q1 - q0) = U1 - U0 - W(t_mid) + h v_mid . D(q_mid, v_mid): the damping's power
  // at the midpoint times h (DampingPower), the loads' work with their factors at t_mid.
  const std::vector<double> factors = system.LoadFactors(t_mid);
  ASSERT_EQ(factors.size(), 2u);
  EXPECT_EQ(factors[1], 2 * t_mid);
  const ForceAssembler& forces = system.forces();
  const double U0 = forces.StrainEnergy(q0, 1.0), U1 = forces.StrainEnergy(q1, 1.0);
  const double W = forces.LoadWork(model.Expand(q0, 1.0), model.Expand(q1, 1.0), &factors);
  const double dissipated = h * system.DampingPower(q_mid, v_mid);
  const double in_play = U0 + U1 + F.cwiseProduct(q1 - q0).cwiseAbs().sum();
  EXPECT_GT(dissipated, 1e-3 * in_play);
  EXPECT_NEAR(F.dot(q1 - q0), U1 - U0 - W + dissipated, 64 * kEps * in_play);
  EXPECT_EQ(Dense(C), Dense(C_mid));
  Eigen::VectorXd R;
  SparseMatrix K_assembler;
  forces.DiscreteGradient(q0, q1, 1.0, &R, &K_assembler, &factors);
  EXPECT_EQ(Dense(K), Dense(K_assembler));  // the assembler's tangent, at the turned midpoints
}

// What the tangent leaves out: d R / d q1 by central differences against K / 2 (K at the
// turned midpoint), on an 8-element free beam, for a step p turning 1 rad with strain
// increments of 2e-2, scaled by s = 1e-1, 1e-2, 1e-3. First order in s (the correction's
// derivative and the turn's, which moves the turned midpoint), below 6e-2 of K / 2 at s = 0.1
// (measured 4.4e-2); the same differences of the midpoint gradient agree with K(q_mid) / 2 to
// 1e-8 (control).
TEST(DiscreteGradient, TangentLeavesOutAFirstOrderPart) {
  std::mt19937 rng(20);
  for (const Entry& entry : AvailableFormulations()) {
    SCOPED_TRACE(entry.first + "/" + entry.second);
    BeamSpec beam;
    beam.name = "b";
    beam.length = kLength;
    beam.elements = 8;
    beam.section.EA = kEA;
    beam.section.EI = kEI;
    beam.section.rhoA = 1;
    beam.section.formulation = entry.first;
    beam.section.quadrature = entry.second;
    ModelBuilder builder;
    builder.AddBeam(beam);
    const Model model = builder.Build();
    const ForceAssembler forces(model);
    const Eigen::VectorXd x0 = Perturbed(rng, model.reference(), 0.02);
    const Eigen::VectorXd q0 = Dofs(model, x0);
    const Eigen::VectorXd p = Dofs(model, Rigid(Perturbed(rng, x0, 0.02), 1.0, Eigen::Vector2d::Zero())) - q0;
    const int n = static_cast<int>(q0.size());
    double previous = 0;
    std::printf("%-28s |dR/dq1 - K/2| / |K/2|:", (entry.first + "/" + entry.second).c_str());
    for (double s : {1e-1, 1e-2, 1e-3}) {
      const Eigen::VectorXd q1 = q0 + s * p;
      Eigen::VectorXd R;
      SparseMatrix K;
      forces.DiscreteGradient(q0, q1, 1.0, &R, &K);
      const Eigen::MatrixXd half_K = Dense(K) / 2;
      Eigen::VectorXd R_mid;
      SparseMatrix K_mid;
      forces.Evaluate(0.5 * (q0 + q1), 1.0, &R_mid, &K_mid);
      const Eigen::MatrixXd half_K_mid = Dense(K_mid) / 2;
      Eigen::MatrixXd J(n, n), J_mid(n, n);
      const double h = 1e-7;
      for (int j = 0; j < n; ++j) {
        Eigen::VectorXd plus = q1, minus = q1;
        plus(j) += h;
        minus(j) -= h;
        J.col(j) = (DiscreteGradient(forces, q0, plus).R - DiscreteGradient(forces, q0, minus).R) / (2 * h);
        J_mid.col(j) = (Gradient(forces, 0.5 * (q0 + plus)) - Gradient(forces, 0.5 * (q0 + minus))) / (2 * h);
      }
      const double left_out = (J - half_K).norm() / half_K.norm();
      EXPECT_LT((J_mid - half_K_mid).norm(), 1e-8 * half_K_mid.norm());
      if (s == 1e-1) {
        EXPECT_LT(left_out, 6e-2);
      }
      if (previous > 0) {
        EXPECT_GT(previous / left_out, 8);
        EXPECT_LT(previous / left_out, 12);
      }
      previous = left_out;
      std::printf(" %.2e (s %.0e)", left_out, s);
    }
    std::printf("\n");
  }
}

// The turned midpoint of a rigid step is the rigid motion's halfway state (turned by half the
// angle about the centre, at the mean centre), where (x0 + x1) / 2 is shrunk by cos(theta/2);
// for a general step it is (x0 + x1) / 2 + O(|Delta|^2) (ratio ~100 per decade).
TEST(DiscreteGradient, TurnedMidpointOfARigidStepIsItsHalfwayState) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Vector8 x0;
    for (int c = 0; c < 8; ++c) x0(c) = unit(rng);
    const double theta = 2 * unit(rng);
    const Eigen::Vector2d t(unit(rng), unit(rng));
    const Eigen::Rotation2Dd R(theta), half(theta / 2);
    Vector8 x1, expected;
    const Eigen::Vector2d c0 = 0.5 * (x0.segment<2>(0) + x0.segment<2>(4));
    const Eigen::Vector2d c1 = R * c0 + t;
    for (int k = 0; k < 4; ++k) {
      const bool position = k % 2 == 0;
      x1.segment<2>(2 * k) = R * x0.segment<2>(2 * k) + (position ? t : Eigen::Vector2d::Zero());
      expected.segment<2>(2 * k) = position ? Eigen::Vector2d(0.5 * (c0 + c1) + half * (x0.segment<2>(2 * k) - c0))
                                            : Eigen::Vector2d(half * x0.segment<2>(2 * k));
    }
    EXPECT_LT((TurnedMidpoint(x0, x1) - expected).norm(), 1e-14) << "theta " << theta;
    Vector8 p;
    for (int c = 0; c < 8; ++c) p(c) = unit(rng);
    double previous = 0;
    for (const double s : {1e-2, 1e-3, 1e-4}) {
      const Vector8 x = x0 + s * p;
      const double gap = (TurnedMidpoint(x0, x) - 0.5 * (x0 + x)).norm();
      if (previous > 0) {
        EXPECT_GT(previous / gap, 80);
        EXPECT_LT(previous / gap, 125);
      }
      previous = gap;
    }
  }
}
}  // namespace
}  // namespace ancf
