#include "assembly/discrete_gradient.h"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "common/check.h"

namespace ancf {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// The element's rotation generator at m, A m with the positions taken about their mean: A m
// less its translation components, so that {t_x, t_y, w} is an orthogonal basis of the rigid
// motions (t_x . A m = -(y1 + y2), t_y . A m = x1 + x2), and its entries are free of the
// element's distance from the origin.
Vector8 RotationGenerator(const Vector8& m) {
  const Eigen::Vector2d centre = 0.5 * (m.segment<2>(0) + m.segment<2>(4));
  Vector8 w;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d p = k % 2 == 0 ? Eigen::Vector2d(m.segment<2>(2 * k) - centre) : m.segment<2>(2 * k);
    w.segment<2>(2 * k) = Eigen::Vector2d(-p.y(), p.x());
  }
  return w;
}

// P v: v less its components along the rigid motions at m. (An element whose nodes coincide
// and whose slopes are zero has no rotation generator; then only translations are removed.)
}  // namespace

Vector8 RigidComplement(const Vector8& m, Vector8 v) {
  const Vector8 w = RotationGenerator(m);
  const double ww = w.squaredNorm();
  // Gram-Schmidt against an orthogonal basis, twice: the first pass leaves components of
  // about eps |v| along the basis, which matter when P v is much shorter than v (a nearly
  // rigid step); the second leaves about eps |P v|.
  for (int pass = 0; pass < 2; ++pass) {
    const Eigen::Vector2d mean = 0.5 * (v.segment<2>(0) + v.segment<2>(4));
    v.segment<2>(0) -= mean;
    v.segment<2>(4) -= mean;
    if (ww > 0) v -= (v.dot(w) / ww) * w;
  }
  return v;
}

// The element's state halfway through its step's rigid part: the chord's turn theta from x0
// to x1, each end turned by half of it towards the other about its centre, averaged, at the
// mean centre. It is the rigid motion's own midpoint when x1 is a rigid image of x0, where
// m = (x0 + x1) / 2 is shrunk by cos(theta / 2): evaluated at m, the gradient would carry a
// spurious compression, and the correction N d / (d . Delta) would then tend, as the
// deformation of a nearly rigid step vanishes, to a force of that size along whatever
// direction the deformation has (a residual that jumps under Newton's iterates: a step in 40
// failed to converge on a free beam spinning 6 rad/s at h = 1e-3). Away from rigid steps
// it is m + O(|Delta|^2), so the scheme stays second order.
Vector8 TurnedMidpoint(const Vector8& x0, const Vector8& x1) {
  const Eigen::Vector2d c0 = 0.5 * (x0.segment<2>(0) + x0.segment<2>(4));
  const Eigen::Vector2d c1 = 0.5 * (x1.segment<2>(0) + x1.segment<2>(4));
  const Eigen::Vector2d a = x0.segment<2>(4) - x0.segment<2>(0), b = x1.segment<2>(4) - x1.segment<2>(0);
  const double half = 0.5 * std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
  const Eigen::Rotation2Dd forward(half), back(-half);
  const Eigen::Vector2d zero = Eigen::Vector2d::Zero(), centre = 0.5 * (c0 + c1);
  Vector8 m;
  for (int k = 0; k < 4; ++k) {
    const bool position = k % 2 == 0;  // slopes turn, positions turn about the centre
    const Eigen::Vector2d p0 = x0.segment<2>(2 * k) - (position ? c0 : zero);
    const Eigen::Vector2d p1 = x1.segment<2>(2 * k) - (position ? c1 : zero);
    m.segment<2>(2 * k) = 0.5 * (forward * p0 + back * p1) + (position ? centre : zero);
  }
  return m;
}

namespace {

// |rho(x)|: the chord and the two slopes, the coordinates the generated kernels work in.
double RelativeSize(const Vector8& x) {
  return std::sqrt((x.segment<2>(4) - x.segment<2>(0)).squaredNorm() + x.segment<2>(2).squaredNorm() +
                   x.segment<2>(6).squaredNorm());
}

// The rounding error of N = (U1 - U0) - g . Delta, to a constant: the sums (eps |U|), the
// products g_i Delta_i, the kernels' own error, and the data's (x1 - x0 has the rounding of
// coordinates of size |rho|: eps |g| |rho|). With U = |r|^2 / 2 over strain residuals
// r_i = sqrt(c_i) (z_i - z0_i), a strain z_i computed to eps Z_i makes U off by
// sum r_i sqrt(c_i) eps Z_i <= eps sqrt(2 U) sqrt(sum c_i Z_i^2) (Cauchy-Schwarz), and
// sum c_i Z_i^2 ~ EA l (axial strains, O(1) terms) + EI l (6 / l)^2 (curvatures, from
// r'' = 6 d / l^2 + ...): far above eps U at small strains.
double NoiseOfN(const BeamElement& element, double U0, double U1, const Vector8& g, const Vector8& m,
                const Vector8& delta) {
  const ElementParameters& p = element.parameters();
  const double k = p.EA * p.length + 36 * p.EI / p.length;
  const double U = std::abs(U0) + std::abs(U1);
  return kEps * (U + g.norm() * (delta.norm() + RelativeSize(m)) + std::sqrt(2 * U * k));
}

}  // namespace

void ElementDiscreteGradient(const BeamElement& element, const Vector8& x0, const Vector8& x1, Vector8* gradient,
                             Matrix8* hessian) {
  ANCF_CHECK(gradient != nullptr);
  const Vector8 turned = TurnedMidpoint(x0, x1);
  if (hessian != nullptr) {
    element.EnergyForceStiffness(turned, gradient, hessian);
  } else {
    element.EnergyForce(turned, gradient);
  }
  CorrectDiscreteGradient(element, x0, x1, element.Energy(x0), element.Energy(x1), gradient);
}

void CorrectDiscreteGradient(const BeamElement& element, const Vector8& x0, const Vector8& x1, double U0, double U1,
                             Vector8* gradient) {
  ANCF_CHECK(gradient != nullptr);
  const Vector8 m = 0.5 * (x0 + x1);
  const Vector8 delta = x1 - x0;
  // Orthogonal to the rigid motions at m, as the momentum identities need (it is to those at
  // the turned state).
  *gradient = RigidComplement(m, *gradient);
  // U1 - U0 first: exact when the two are within a factor 2 of each other (a small or nearly
  // rigid step), so what is left is the energies' own rounding and that of g . Delta.
  const double N = (U1 - U0) - gradient->dot(delta);
  const Vector8 d = RigidComplement(m, delta);
  // Left out when d is too short for its direction to be more than round-off (which also
  // keeps d . Delta away from zero: an exactly rigid step has d = 0), and when N is round-off.
  // Between noise and twice it the correction is phased in linearly: a switch would make the
  // step's residual jump as Newton's iterate crosses it (measured on a spinning free beam: a
  // step in 40 failed to converge at h = 1e-3). Not-a-number compares false: it reaches the
  // gradient, for the caller to see.
  if (d.norm() <= kNoiseFactor * kEps * delta.norm()) return;
  const double noise = kNoiseFactor * NoiseOfN(element, U0, U1, *gradient, m, delta);
  const double weight = std::abs(N) >= 2 * noise ? 1.0 : std::abs(N) <= noise ? 0.0 : std::abs(N) / noise - 1;
  if (weight == 0) return;
  *gradient += (weight * N / d.dot(delta)) * d;
}

}  // namespace ancf
