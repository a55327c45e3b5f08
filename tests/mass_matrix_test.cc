// The generated mass matrix against the seed paper's Eq. 8, entry by entry.

#include <gtest/gtest.h>

#include <ancf/element/beam_element.h>

#include "test_support.h"

namespace ancf {
namespace {

// Eq. 8 typed in from the paper, independently of the code generator.
Matrix8 PaperMassMatrix(double m, double l) {
  const double a = 13.0 / 35, b = 11.0 * l / 210, c = 9.0 / 70, d = -13.0 * l / 420;
  const double f = l * l / 105, g = 13.0 * l / 420, h = -l * l / 140;
  Matrix8 M = Matrix8::Zero();
  const double upper[4][4] = {{a, b, c, d}, {0, f, g, h}, {0, 0, a, -b}, {0, 0, 0, f}};
  for (int i = 0; i < 4; ++i) {
    for (int j = i; j < 4; ++j) {
      for (int axis = 0; axis < 2; ++axis) {
        M(2 * i + axis, 2 * j + axis) = m * upper[i][j];
        M(2 * j + axis, 2 * i + axis) = m * upper[i][j];
      }
    }
  }
  return M;
}

// M equals Eq. 8 to round-off for several masses and lengths.
TEST(MassMatrix, EqualsPaperEquation8) {
  for (double l : {1e-3, 0.25, 1.0, 7.5, 120.0}) {
    for (double rhoA : {1e-2, 1.0, 7850.0 * 1e-4}) {
      ElementParameters p = testing::Parameters("chord_frame", "", l, 1.0, 1.0);
      p.rhoA = rhoA;
      const Matrix8 M = BeamElement::Create(p).MassMatrix();
      const Matrix8 expected = PaperMassMatrix(rhoA * l, l);
      // Each entry is one or two roundings of a product of three numbers.
      EXPECT_LE((M - expected).cwiseAbs().maxCoeff(), 4e-16 * expected.cwiseAbs().maxCoeff())
          << "l = " << l << ", rhoA = " << rhoA;
      EXPECT_EQ((M - M.transpose()).cwiseAbs().maxCoeff(), 0.0);
    }
  }
}

// A unit rigid translation carries the whole mass: t^T M t = m (formulation.md checks).
TEST(MassMatrix, TranslationCarriesTotalMass) {
  ElementParameters p = testing::Parameters("chord_frame", "", 2.5, 1.0, 1.0);
  p.rhoA = 3.0;
  const Matrix8 M = BeamElement::Create(p).MassMatrix();
  Vector8 t;
  t << 1, 0, 0, 0, 1, 0, 0, 0;
  EXPECT_NEAR(t.dot(M * t), 7.5, 1e-14);
  t << 0, 1, 0, 0, 0, 1, 0, 0;
  EXPECT_NEAR(t.dot(M * t), 7.5, 1e-14);
}

// Kinetic energy of a rigid rotation about the first node equals the rod's I*w^2/2,
// I = m l^2 / 3 (the Hermite field represents rigid motion exactly, Eq. 5-6).
TEST(MassMatrix, RigidRotationKineticEnergy) {
  const double l = 1.7, rhoA = 2.0, omega = 0.9, theta = 0.4;
  ElementParameters p = testing::Parameters("chord_frame", "", l, 1.0, 1.0);
  p.rhoA = rhoA;
  const Matrix8 M = BeamElement::Create(p).MassMatrix();
  const Eigen::Vector2d n(-std::sin(theta), std::cos(theta));  // d(angle) of (cos, sin)
  Vector8 edot;
  edot << 0, 0, omega * n.x(), omega * n.y(), l * omega * n.x(), l * omega * n.y(), omega * n.x(), omega * n.y();
  const double m = rhoA * l;
  EXPECT_NEAR(0.5 * edot.dot(M * edot), 0.5 * m * l * l / 3 * omega * omega, 1e-13);
}

}  // namespace
}  // namespace ancf
