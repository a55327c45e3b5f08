#pragma once

// Independent references for the element tests: hand-written Hermite functions (Eq. 2),
// Gauss-Legendre rules computed here by Newton's method on the Legendre recurrence (not taken
// from the code generator), and reproducible random states.

#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include <ancf/element/beam_element.h>

namespace ancf::testing {

// Hermite functions of Eq. 2 and their first and second derivatives with respect to x.
struct Hermite {
  double N[4], dN[4], ddN[4];
  Hermite(double xi, double l) {
    N[0] = 1 - 3 * xi * xi + 2 * xi * xi * xi;
    N[1] = l * (xi - 2 * xi * xi + xi * xi * xi);
    N[2] = 3 * xi * xi - 2 * xi * xi * xi;
    N[3] = l * (xi * xi * xi - xi * xi);
    dN[0] = (-6 * xi + 6 * xi * xi) / l;
    dN[1] = 1 - 4 * xi + 3 * xi * xi;
    dN[2] = (6 * xi - 6 * xi * xi) / l;
    dN[3] = 3 * xi * xi - 2 * xi;
    ddN[0] = (-6 + 12 * xi) / (l * l);
    ddN[1] = (-4 + 6 * xi) / l;
    ddN[2] = (6 - 12 * xi) / (l * l);
    ddN[3] = (6 * xi - 2) / l;
  }
  // sum_k f[k] * (e[2k], e[2k+1])
  static Eigen::Vector2d Apply(const double f[4], const Vector8& e) {
    Eigen::Vector2d r = Eigen::Vector2d::Zero();
    for (int k = 0; k < 4; ++k) r += f[k] * e.segment<2>(2 * k);
    return r;
  }
};

// n-point Gauss-Legendre rule on [0, 1]: (node, weight) pairs.
inline std::vector<std::pair<double, double>> GaussLegendreUnit(int n) {
  std::vector<std::pair<double, double>> rule;
  for (int i = 1; i <= n; ++i) {
    double x = std::cos(M_PI * (i - 0.25) / (n + 0.5));
    double dp = 0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p0 = 1, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1);
      const double step = p1 / dp;
      x -= step;
      if (std::abs(step) < 1e-16) break;
    }
    rule.emplace_back((1 - x) / 2, 1 / ((1 - x * x) * dp * dp));
  }
  return rule;
}

// A strongly deformed state: a rigid placement at a random angle and translation, plus
// random nodal perturbations of relative size `amplitude` (strains and slope rotations of
// that order).
inline Vector8 RandomDeformedState(std::mt19937& rng, double l, double amplitude) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Vector8 e = RigidPlacement(3 * unit(rng), 3 * unit(rng), 4 * unit(rng), l);
  for (int k = 0; k < 8; ++k) {
    const bool position = (k % 4) < 2;
    e(k) += amplitude * unit(rng) * (position ? l : 1.0);
  }
  return e;
}

// The strains of a state at the points where the energy is integrated, each with the
// stiffness times quadrature weight times length it enters with: U = sum c (z - z0)^2 / 2.
// The chord-frame model (Eq. 12): r'.i - 1 and r''.j at 12 points, exact for its quartic
// integrand; the Gauss models at their own rule (lobatto_3_3: Simpson's rule on the axial term).
struct WeightedStrain {
  double c, z;
  bool axial;  // else bending: the reference value without a reference shape is eps0 or kappa0
};
inline std::vector<WeightedStrain> IndependentStrains(const ElementParameters& p, const Vector8& e) {
  const double l = p.length;
  std::vector<WeightedStrain> out;
  if (p.formulation == "chord_frame") {
    const Eigen::Vector2d chord = e.segment<2>(4) - e.segment<2>(0);
    const Eigen::Vector2d i = chord / chord.norm();
    const Eigen::Vector2d j(-i.y(), i.x());
    for (const auto& [xi, w] : GaussLegendreUnit(12)) {
      const Hermite H(xi, l);
      out.push_back({p.EA * w * l, Hermite::Apply(H.dN, e).dot(i) - 1, true});  // du_l/dx
      out.push_back({p.EI * w * l, Hermite::Apply(H.ddN, e).dot(j), false});    // d2u_t/dx2
    }
    return out;
  }
  const bool green = p.formulation == "berzeri_shabana";
  const bool reduced = p.quadrature == "gauss_4_2";
  const bool lobatto = p.quadrature == "lobatto_3_3";
  const std::vector<std::pair<double, double>> axial =
      lobatto ? std::vector<std::pair<double, double>>{{0.0, 1.0 / 6}, {0.5, 2.0 / 3}, {1.0, 1.0 / 6}}
              : GaussLegendreUnit(reduced ? 4 : 5);
  for (const auto& [xi, w] : axial) {
    const Eigen::Vector2d r1 = Hermite::Apply(Hermite(xi, l).dN, e);
    out.push_back({p.EA * w * l, green ? (r1.squaredNorm() - 1) / 2 : r1.norm() - 1, true});
  }
  for (const auto& [xi, w] : GaussLegendreUnit(reduced ? 2 : 3)) {
    const Hermite H(xi, l);
    const Eigen::Vector2d r1 = Hermite::Apply(H.dN, e);
    const Eigen::Vector2d r2 = Hermite::Apply(H.ddN, e);
    const double cross = r1.x() * r2.y() - r1.y() * r2.x();
    out.push_back({p.EI * w * l, green ? cross / std::pow(r1.norm(), 3) : cross / r1.squaredNorm(), false});
  }
  return out;
}

// The element's strain energy evaluated straight from its definition (formulation.md), with
// strains measured from those of the reference shape at the same points (a curved element),
// or from eps0 and kappa0 (a straight one). Uses none of the generated code.
inline double IndependentEnergy(const ElementParameters& p, const Vector8& e) {
  const std::vector<WeightedStrain> strains = IndependentStrains(p, e);
  std::vector<WeightedStrain> reference;
  if (p.reference_shape) reference = IndependentStrains(p, *p.reference_shape);
  double U = 0;
  for (size_t k = 0; k < strains.size(); ++k) {
    const double z0 =
        p.reference_shape ? reference[k].z : (strains[k].axial ? p.reference_strain : p.reference_curvature);
    U += 0.5 * strains[k].c * (strains[k].z - z0) * (strains[k].z - z0);
  }
  return U;
}

inline ElementParameters Parameters(const std::string& formulation, const std::string& rule, double l, double EA,
                                    double EI) {
  ElementParameters p;
  p.length = l;
  p.EA = EA;
  p.EI = EI;
  p.rhoA = 1.0;
  p.formulation = formulation;
  p.quadrature = rule;
  return p;
}

}  // namespace ancf::testing
