// Every generated elastic kernel, for every formulation and rule, straight and curved:
// rigid-body invariance (a curved element's reference shape, placed anywhere, is
// stress-free), derivatives against finite differences, symmetry, the classic
// small-deformation bending stiffness (straight), the rigid modes, agreement between the
// variants and with an independent evaluation of the energy.

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <tuple>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <ancf/element/beam_element.h>

#include "test_support.h"

namespace ancf {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

using Entry = std::pair<std::string, std::string>;
using Param = std::tuple<Entry, bool>;  // (formulation, rule), curved

// A strongly curved reference shape of parameter length l, not a circle: slopes of lengths
// 1.05 and 0.97 turned by -0.4 and 0.5 rad, the chord 0.96 l, so strains and curvature vary
// along it (about 0.9 / l).
Vector8 CurvedReference(double l) {
  Vector8 e;
  e << 0, 0, 1.05 * std::cos(-0.4), 1.05 * std::sin(-0.4), 0.96 * l, 0.02 * l, 0.97 * std::cos(0.5),
      0.97 * std::sin(0.5);
  return e;
}

class ElementKernels : public ::testing::TestWithParam<Param> {
 protected:
  bool curved() const { return std::get<1>(GetParam()); }
  BeamElement Make(double l, double EA, double EI, double eps0 = 0, double kappa0 = 0) const {
    const Entry& entry = std::get<0>(GetParam());
    ElementParameters p = testing::Parameters(entry.first, entry.second, l, EA, EI);
    if (curved()) {
      p.reference_shape = CurvedReference(l);
    } else if (BeamElement::Create(p).kernels().uses_reference_strain) {
      p.reference_strain = eps0;
      p.reference_curvature = kappa0;
    }
    return BeamElement::Create(p);
  }
  // The reference shape (straight: [0, l] on the x axis), rotated by theta and moved by X.
  Vector8 Placed(double X0, double Y0, double theta, double l) const {
    if (!curved()) return RigidPlacement(X0, Y0, theta, l);
    Eigen::Matrix2d R;
    R << std::cos(theta), -std::sin(theta), std::sin(theta), std::cos(theta);
    const Vector8 e0 = CurvedReference(l);
    Vector8 e;
    for (int k = 0; k < 4; ++k) e.segment<2>(2 * k) = R * e0.segment<2>(2 * k);
    e.segment<2>(0) += Eigen::Vector2d(X0, Y0);
    e.segment<2>(4) += Eigen::Vector2d(X0, Y0);
    return e;
  }
  // A strongly deformed state: the reference placed at random, plus random nodal
  // perturbations of relative size `amplitude` (testing::RandomDeformedState, from this
  // element's reference).
  Vector8 Deformed(std::mt19937& rng, double l, double amplitude) const {
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    Vector8 e = Placed(3 * unit(rng), 3 * unit(rng), 4 * unit(rng), l);
    for (int k = 0; k < 8; ++k) e(k) += amplitude * unit(rng) * ((k % 4) < 2 ? l : 1.0);
    return e;
  }
};

// Rigid placements (Eq. 5-6) of the reference shape store no energy and feel no force (for a
// curved element this is its reference shape being stress-free), at angles that include
// multiples of pi/2 and angles past 2 pi. Round-off bound: the strains of an exact rigid
// placement come out at a few eps * (1 + |X|/l) (d = r_A - r_O cancels |X|), so the force is
// below c * eps * (EA + EI/l^2) * (1 + |X|/l) and the energy below its square over stiffness.
TEST_P(ElementKernels, RigidPlacementsAreStressFree) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> translation(-5.0, 5.0);
  for (double l : {0.01, 0.8, 30.0}) {
    const double EA = 2.1e8, EI = 3.3e3;
    const BeamElement element = Make(l, EA, EI);
    for (double theta : {0.0, M_PI / 2, M_PI, 3 * M_PI / 2, 5.0, 2 * M_PI + 0.3}) {
      const double X0 = translation(rng) * l, Y0 = translation(rng) * l;
      const Vector8 e = Placed(X0, Y0, theta, l);
      Vector8 force;
      Matrix8 stiffness;
      const double U = element.EnergyForceStiffness(e, &force, &stiffness);
      const double strain_roundoff = 64 * kEps * (1 + std::hypot(X0, Y0) / l);
      const double force_bound = strain_roundoff * (EA + EI / (l * l));
      EXPECT_LE(std::abs(U), force_bound * strain_roundoff * l) << "theta = " << theta;
      EXPECT_LE(force.cwiseAbs().maxCoeff(), force_bound) << "theta = " << theta << ", l = " << l;
    }
  }
}

// The gradient equals the central difference of the energy and the Hessian that of the
// gradient, at random strongly deformed states (strains and slope turns up to ~25 %).
// Step h = 1e-6 (states are O(1) in units of l): truncation h^2 |U'''| / 6 ~ 1e-12 relative,
// round-off eps |U| / h ~ 1e-10 relative, so 1e-7 of the largest entry is a safe bound that
// still catches any wrong term (those show up at O(1) relative).
TEST_P(ElementKernels, DerivativesMatchCentralDifferences) {
  std::mt19937 rng(11);
  for (int sample = 0; sample < 20; ++sample) {
    const double l = 0.7;
    const BeamElement element = Make(l, 5.0e3, 2.0, 0.01, 0.3);
    const Vector8 e = Deformed(rng, l, 0.25);
    Vector8 force;
    Matrix8 stiffness;
    element.EnergyForceStiffness(e, &force, &stiffness);
    const double h = 1e-6;
    Vector8 fd_force;
    Matrix8 fd_stiffness;
    for (int k = 0; k < 8; ++k) {
      Vector8 plus = e, minus = e;
      plus(k) += h;
      minus(k) -= h;
      fd_force(k) = (element.Energy(plus) - element.Energy(minus)) / (2 * h);
      Vector8 f_plus, f_minus;
      element.EnergyForce(plus, &f_plus);
      element.EnergyForce(minus, &f_minus);
      fd_stiffness.col(k) = (f_plus - f_minus) / (2 * h);
    }
    EXPECT_LE((force - fd_force).cwiseAbs().maxCoeff(), 1e-7 * force.cwiseAbs().maxCoeff()) << "sample " << sample;
    EXPECT_LE((stiffness - fd_stiffness).cwiseAbs().maxCoeff(), 1e-7 * stiffness.cwiseAbs().maxCoeff())
        << "sample " << sample;
    EXPECT_EQ((stiffness - stiffness.transpose()).cwiseAbs().maxCoeff(), 0.0);
  }
}

// The three variants of one formulation compute the same numbers: the cheaper variants are
// the same derivation with outputs dropped, so they agree to a few roundings.
TEST_P(ElementKernels, VariantsAgree) {
  std::mt19937 rng(3);
  const BeamElement element = Make(1.3, 1e4, 7.0, -0.02, 0.1);
  for (int sample = 0; sample < 10; ++sample) {
    const Vector8 e = Deformed(rng, 1.3, 0.2);
    Vector8 f1, f2;
    Matrix8 K;
    const double U0 = element.Energy(e);
    const double U1 = element.EnergyForce(e, &f1);
    const double U2 = element.EnergyForceStiffness(e, &f2, &K);
    EXPECT_NEAR(U1, U0, 1e-13 * std::abs(U0));
    EXPECT_NEAR(U2, U0, 1e-13 * std::abs(U0));
    EXPECT_LE((f1 - f2).cwiseAbs().maxCoeff(), 1e-13 * f1.cwiseAbs().maxCoeff());
  }
}

// The sum-of-squares form is the same energy: |r|^2 / 2 = U, J^T r = dU/de, and J matches
// central differences of r (same step and bound as the derivative test above).
TEST_P(ElementKernels, StrainResidualsAreTheEnergyAsSumOfSquares) {
  std::mt19937 rng(17);
  const BeamElement element = Make(0.7, 5.0e3, 2.0, 0.01, 0.3);
  const int n = element.num_strain_residuals();
  using Residuals = Eigen::Matrix<double, Eigen::Dynamic, 1>;
  using Jacobian = Eigen::Matrix<double, Eigen::Dynamic, 8, Eigen::RowMajor>;
  for (int sample = 0; sample < 10; ++sample) {
    const Vector8 e = Deformed(rng, 0.7, 0.25);
    Residuals r(n), r_only(n), r_plus(n), r_minus(n);
    Jacobian J(n, 8), fd(n, 8);
    element.StrainResidualsJacobian(e, r.data(), J.data());
    element.StrainResiduals(e, r_only.data());
    Vector8 force;
    const double U = element.EnergyForce(e, &force);
    EXPECT_NEAR(0.5 * r.squaredNorm(), U, 1e-13 * U);
    EXPECT_LE((r - r_only).cwiseAbs().maxCoeff(), 1e-14 * r.cwiseAbs().maxCoeff());
    EXPECT_LE((J.transpose() * r - force).cwiseAbs().maxCoeff(), 1e-12 * force.cwiseAbs().maxCoeff());
    const double h = 1e-6;
    for (int k = 0; k < 8; ++k) {
      Vector8 plus = e, minus = e;
      plus(k) += h;
      minus(k) -= h;
      element.StrainResiduals(plus, r_plus.data());
      element.StrainResiduals(minus, r_minus.data());
      fd.col(k) = (r_plus - r_minus) / (2 * h);
    }
    EXPECT_LE((J - fd).cwiseAbs().maxCoeff(), 1e-7 * J.cwiseAbs().maxCoeff()) << "sample " << sample;
  }
}

// About the straight, unstressed reference (rotated and translated), the tangent stiffness
// restricted to transverse positions and slopes, in the element's frame, is the classic
// Hermite beam matrix EI/l^3 [[12, 6l, -12, 6l], ...] for every formulation. EA is made huge
// so any axial leak into the transverse block would show.
class StraightElementKernels : public ::testing::TestWithParam<Entry> {};

TEST_P(StraightElementKernels, SmallDeformationBendingIsHermiteBeam) {
  const double l = 0.6, EA = 1e9, EI = 4.0;
  const BeamElement element = BeamElement::Create(testing::Parameters(GetParam().first, GetParam().second, l, EA, EI));
  for (double theta : {0.0, 0.7, M_PI / 2, 4.0}) {
    Vector8 force;
    Matrix8 K;
    element.EnergyForceStiffness(RigidPlacement(0.3, -1.1, theta, l), &force, &K);
    Eigen::Matrix2d R;
    R << std::cos(theta), -std::sin(theta), std::sin(theta), std::cos(theta);
    Matrix8 T = Matrix8::Zero();  // element-frame coordinates -> global
    for (int k = 0; k < 4; ++k) T.block<2, 2>(2 * k, 2 * k) = R;
    const Matrix8 K_local = T.transpose() * K * T;
    Eigen::Matrix4d transverse;
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b < 4; ++b) transverse(a, b) = K_local(2 * a + 1, 2 * b + 1);
    }
    Eigen::Matrix4d hermite;
    hermite << 12, 6 * l, -12, 6 * l, 6 * l, 4 * l * l, -6 * l, 2 * l * l, -12, -6 * l, 12, -6 * l, 6 * l, 2 * l * l,
        -6 * l, 4 * l * l;
    hermite *= EI / (l * l * l);
    // Round-off: axial entries are EA/l ~ 1.7e9 and the rotation mixes them in with eps.
    const double bound = 64 * kEps * (EA / l + EI / (l * l * l));
    EXPECT_LE((transverse - hermite).cwiseAbs().maxCoeff(), bound) << "theta = " << theta;
  }
}

// A free element about its reference has exactly three zero-energy modes, the rigid ones
// (two translations, one rotation): no quadrature leaves a deformation unresisted. The
// smallest deformation eigenvalue is O(EI/l^3) = O(1) here against a largest O(EA/l) = 1e3,
// the rigid ones round-off of that, O(1e-13): a gap of 1e-8 of the largest separates them.
TEST_P(ElementKernels, FreeElementHasExactlyThreeZeroEnergyModes) {
  const double l = 1.0;
  const BeamElement element = Make(l, 1e3, 1.0);
  for (double theta : {0.0, 0.9}) {
    Vector8 force;
    Matrix8 K;
    element.EnergyForceStiffness(Placed(0.4, -0.2, theta, l), &force, &K);
    const Eigen::SelfAdjointEigenSolver<Matrix8> eigen(K);
    const auto& lambda = eigen.eigenvalues();
    int zero = 0;
    for (int k = 0; k < 8; ++k) zero += std::abs(lambda(k)) <= 1e-8 * lambda(7);
    EXPECT_EQ(zero, 3) << "theta = " << theta << ", eigenvalues " << lambda.transpose();
    EXPECT_GT(lambda(3), 0.1) << "theta = " << theta;  // the softest deformation: bending, O(EI/l^3)
  }
}

// The energy equals its defining integral evaluated independently in the test (see
// IndependentEnergy), with reference strain and curvature where the formulation has them,
// or the strains of the curved reference shape.
// Both sides sum O(10) terms of size O(U): 1e-12 relative is a few hundred roundings.
TEST_P(ElementKernels, EnergyEqualsIndependentQuadrature) {
  std::mt19937 rng(5);
  const double l = 0.9;
  const BeamElement element = Make(l, 300.0, 2.5, 0.015, -0.4);
  for (int sample = 0; sample < 10; ++sample) {
    const Vector8 e = Deformed(rng, l, 0.3);
    const double U = testing::IndependentEnergy(element.parameters(), e);
    EXPECT_NEAR(element.Energy(e), U, 1e-12 * U) << "sample " << sample;
  }
}

// The curved kernels given a straight reference shape are the straight element: its
// reference strains are those of an unstrained straight beam (0 to round-off), so energy,
// force and stiffness agree with the straight kernels' at deformed states to round-off of the
// strains (a few eps relative to the largest entry).
TEST_P(StraightElementKernels, CurvedKernelsOnAStraightReferenceAreTheStraightOnes) {
  const double l = 0.8;
  ElementParameters p = testing::Parameters(GetParam().first, GetParam().second, l, 3e3, 2.0);
  const BeamElement straight = BeamElement::Create(p);
  p.reference_shape = RigidPlacement(1.5, -0.5, 2.0, l);
  const BeamElement curved = BeamElement::Create(p);
  ASSERT_NE(&straight.variants(), &curved.variants());
  std::mt19937 rng(23);
  for (int sample = 0; sample < 10; ++sample) {
    const Vector8 e = testing::RandomDeformedState(rng, l, 0.25);
    Vector8 f_straight, f_curved;
    Matrix8 K_straight, K_curved;
    const double U_straight = straight.EnergyForceStiffness(e, &f_straight, &K_straight);
    const double U_curved = curved.EnergyForceStiffness(e, &f_curved, &K_curved);
    EXPECT_NEAR(U_curved, U_straight, 1e-12 * U_straight) << "sample " << sample;
    EXPECT_LE((f_curved - f_straight).cwiseAbs().maxCoeff(), 1e-12 * f_straight.cwiseAbs().maxCoeff());
    EXPECT_LE((K_curved - K_straight).cwiseAbs().maxCoeff(), 1e-12 * K_straight.cwiseAbs().maxCoeff());
  }
}

INSTANTIATE_TEST_SUITE_P(AllFormulations, ElementKernels,
                         ::testing::Combine(::testing::ValuesIn(AvailableFormulations()), ::testing::Bool()),
                         [](const ::testing::TestParamInfo<Param>& info) {
                           const Entry& entry = std::get<0>(info.param);
                           return entry.first + "_" + entry.second +
                                  (std::get<1>(info.param) ? "_curved" : "_straight");
                         });
INSTANTIATE_TEST_SUITE_P(AllFormulations, StraightElementKernels, ::testing::ValuesIn(AvailableFormulations()),
                         [](const ::testing::TestParamInfo<Entry>& info) {
                           return info.param.first + "_" + info.param.second;
                         });

}  // namespace
}  // namespace ancf
