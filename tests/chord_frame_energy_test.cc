// The seed's chord-frame energy (Eq. 9-12), which the generator integrates in closed form,
// against a direct evaluation of Eq. 12 (testing::IndependentEnergy: chord frame i, j from
// the end nodes, u_l' = r'.i - 1 and u_t'' = r''.j from the full Hermite interpolation,
// 12-point Gauss-Legendre, exact for the quartic integrand) over lengths and slenderness.

#include <random>

#include <gtest/gtest.h>

#include <ancf/element/beam_element.h>

#include "test_support.h"

namespace ancf {
namespace {

// Random strongly deformed states, several element lengths and stiffness ratios.
TEST(ChordFrameEnergy, EqualsDirectQuadratureOfEquation12) {
  std::mt19937 rng(13);
  for (double l : {0.05, 1.0, 12.0}) {
    for (double ratio : {1e-2, 1.0, 1e4}) {  // EA l^2 / EI
      const double EA = 1e3, EI = EA * l * l / ratio;
      const ElementParameters p = testing::Parameters("chord_frame", "exact", l, EA, EI);
      const BeamElement element = BeamElement::Create(p);
      for (int sample = 0; sample < 10; ++sample) {
        const Vector8 e = testing::RandomDeformedState(rng, l, 0.3);
        const double reference = testing::IndependentEnergy(p, e);
        // The reference sums 12 terms of O(U), the kernel a few quadratic forms: a few
        // hundred eps of U, limited by the translation cancelled in r(x) - r(0).
        EXPECT_NEAR(element.Energy(e), reference, 1e-12 * reference) << "l = " << l << ", EA l^2/EI = " << ratio;
      }
    }
  }
}

}  // namespace
}  // namespace ancf
