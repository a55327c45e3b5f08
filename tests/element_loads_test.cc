// Load kernels: the consistent distributed-load vector against direct quadrature of S^T q,
// and the point-moment force against the virtual work of M_z on the tangent angle.

#include <cmath>

#include <gtest/gtest.h>

#include <ancf/element/beam_element.h>

#include "test_support.h"

namespace ancf {
namespace {

// int_0^l S^T q dx by a 6-point rule (the integrand is cubic: exact).
TEST(DistributedLoad, EqualsQuadratureOfShapeFunctions) {
  for (double l : {0.1, 1.0, 9.0}) {
    const BeamElement element = BeamElement::Create(testing::Parameters("chord_frame", "", l, 1, 1));
    const Eigen::Vector2d q(3.0, -9.81 * 7.8);
    Vector8 reference = Vector8::Zero();
    for (const auto& [xi, w] : testing::GaussLegendreUnit(6)) {
      const testing::Hermite H(xi, l);
      for (int k = 0; k < 4; ++k) reference.segment<2>(2 * k) += H.N[k] * q * w * l;
    }
    const Vector8 Q = element.DistributedLoad(q);
    EXPECT_LE((Q - reference).cwiseAbs().maxCoeff(), 1e-14 * reference.cwiseAbs().maxCoeff());
    // The resultant is q l on the positions (slopes carry moments only).
    EXPECT_NEAR(Q(0) + Q(4), q.x() * l, 1e-13 * std::abs(q.x() * l));
    EXPECT_NEAR(Q(1) + Q(5), q.y() * l, 1e-13 * std::abs(q.y() * l));
  }
}

// Q = M_z grad(atan2(s_y, s_x)) by central differences, and Q_D_s by differences of Q.
// h = 1e-6 on |s| ~ 1: truncation ~1e-12, round-off ~1e-10; bound 1e-8 relative.
TEST(PointMoment, MatchesVirtualWorkOfTangentAngle) {
  const double M_z = 2.5, h = 1e-6;
  for (const Eigen::Vector2d& s : {Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(0.3, -1.2), Eigen::Vector2d(-0.8, 0.05),
                                   Eigen::Vector2d(-1e-3, 2e-3)}) {
    Eigen::Vector2d Q;
    Eigen::Matrix2d Q_D_s;
    PointMomentForce(s, M_z, &Q, &Q_D_s);
    const double scale = M_z / s.squaredNorm();
    for (int k = 0; k < 2; ++k) {
      const double step = h * s.norm();
      Eigen::Vector2d plus = s, minus = s;
      plus(k) += step;
      minus(k) -= step;
      const double fd = M_z * (std::atan2(plus.y(), plus.x()) - std::atan2(minus.y(), minus.x())) / (2 * step);
      EXPECT_NEAR(Q(k), fd, 1e-8 * scale * s.norm());
      Eigen::Vector2d Qp, Qm;
      Eigen::Matrix2d unused;
      PointMomentForce(plus, M_z, &Qp, &unused);
      PointMomentForce(minus, M_z, &Qm, &unused);
      const Eigen::Vector2d fd_column = (Qp - Qm) / (2 * step);
      EXPECT_LE((Q_D_s.col(k) - fd_column).cwiseAbs().maxCoeff(), 1e-7 * scale);
    }
  }
}

}  // namespace
}  // namespace ancf
