#include "assembly/discrete_gradient.h"

#include <cmath>
#include <limits>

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
  const Vector8 m = 0.5 * (x0 + x1);
  const Vector8 delta = x1 - x0;
  if (hessian != nullptr) {
    element.EnergyForceStiffness(m, gradient, hessian);
  } else {
    element.EnergyForce(m, gradient);
  }
  const double U0 = element.Energy(x0);
  const double U1 = element.Energy(x1);
  // U1 - U0 first: exact when the two are within a factor 2 of each other (a small or nearly
  // rigid step), so what is left is the energies' own rounding and that of g . Delta.
  const double N = (U1 - U0) - gradient->dot(delta);
  const Vector8 d = RigidComplement(m, delta);
  // Left out when N is round-off, or when d is too short for its direction to be more than
  // round-off (which also keeps d . Delta away from zero: an exactly rigid step has d = 0).
  // Not-a-number compares false: it reaches the gradient, for the caller to see.
  if (std::abs(N) <= kNoiseFactor * NoiseOfN(element, U0, U1, *gradient, m, delta) ||
      d.norm() <= kNoiseFactor * kEps * delta.norm()) {
    return;
  }
  *gradient += (N / d.dot(delta)) * d;
}

}  // namespace ancf
