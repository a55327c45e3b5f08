// The three elastic models describe the same beam: they agree to first order in the
// deformation and differ measurably once strains and rotations relative to the chord are large.

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <ancf/element/beam_element.h>

#include "test_support.h"

namespace ancf {
namespace {

// Largest relative energy difference between the formulations at e = rigid + delta * v.
double RelativeSpread(double delta) {
  const double l = 0.8, EA = 2e3, EI = 5.0;
  Vector8 v;  // a fixed mix of stretch, bending and shear-like slope turns
  v << 0.0, 0.0, 0.3, 0.9, 0.5 * l, -0.2 * l, -0.4, -0.7;
  const Vector8 e = RigidPlacement(0.2, 0.4, 0.9, l) + delta * v;
  std::vector<double> energies;
  for (const auto& [formulation, rule] : AvailableFormulations()) {
    // Lobatto's 3 axial points (Simpson's rule) integrate the square of a quadratic axial
    // strain with an O(1) error on one element (5/2 times the energy of the mode whose strain
    // is the second Legendre polynomial), an error that vanishes with the mesh, not with delta.
    if (rule.rfind("lobatto", 0) == 0) continue;
    energies.push_back(BeamElement::Create(testing::Parameters(formulation, rule, l, EA, EI)).Energy(e));
  }
  double spread = 0;
  for (double U : energies) spread = std::max(spread, std::abs(U - energies[0]) / energies[0]);
  return spread;
}

// U = O(delta^2) for every model and the models differ by O(delta^3), so the relative
// spread shrinks like delta: dividing delta by 10 divides it by 10 (within a factor 1.5 for
// the next-order term), and it is small in absolute terms.
TEST(Formulations, AgreeToFirstOrderForSmallStrains) {
  const double spread_3 = RelativeSpread(1e-3);
  const double spread_4 = RelativeSpread(1e-4);
  EXPECT_LT(spread_3, 1e-2);
  EXPECT_GT(spread_3 / spread_4, 10 / 1.5);
  EXPECT_LT(spread_3 / spread_4, 10 * 1.5);
}

// At 30 % deformation the models are different theories: more than 1 % apart in energy.
TEST(Formulations, DifferMeasurablyForLargeStrains) {
  EXPECT_GT(RelativeSpread(0.3), 1e-2);
}

}  // namespace
}  // namespace ancf
