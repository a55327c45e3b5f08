#include "model/beam_sampling.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/format.h"

namespace ancf {
namespace {

// Axial strain |r'| - 1 and curvature of a point of the cubic.
Eigen::Vector2d Measures(const CurvePoint& p) {
  const double stretch = p.slope.norm();
  const double cross = p.slope.x() * p.second.y() - p.slope.y() * p.second.x();
  return {stretch - 1, stretch > 0 ? cross / (stretch * stretch * stretch) : 0.0};
}

// Three digits: a warning's figure, not a result.
std::string Brief(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

// r'(u) of the cubic through the element's nodal vector, summed as EvaluateCubic sums it.
Eigen::Vector2d Slope(const Vector8& e, double l, double u) {
  const double u2 = u * u;
  const double dN[4] = {6 * (u2 - u) / l, 1 - 4 * u + 3 * u2, 6 * (u - u2) / l, 3 * u2 - 2 * u};
  Eigen::Vector2d slope = Eigen::Vector2d::Zero();
  for (int k = 0; k < 4; ++k) slope += dN[k] * e.segment<2>(2 * k);
  return slope;
}

}  // namespace

CurvePoint EvaluateCubic(const Vector8& e, double l, double u) {
  const double u2 = u * u, u3 = u2 * u;
  const double N[4] = {1 - 3 * u2 + 2 * u3, l * (u - 2 * u2 + u3), 3 * u2 - 2 * u3, l * (u3 - u2)};
  const double ddN[4] = {(12 * u - 6) / (l * l), (6 * u - 4) / l, (6 - 12 * u) / (l * l), (6 * u - 2) / l};
  CurvePoint p{Eigen::Vector2d::Zero(), Slope(e, l, u), Eigen::Vector2d::Zero()};
  for (int k = 0; k < 4; ++k) {
    p.r += N[k] * e.segment<2>(2 * k);
    p.second += ddN[k] * e.segment<2>(2 * k);
  }
  return p;
}

Vector8 ElementVector(const ModelElement& element, const Eigen::VectorXd& x) {
  Vector8 e;
  for (int c = 0; c < 8; ++c) e(c) = x(element.gather.raw[c]);
  return e;
}

SectionState EvaluateSection(const Model& model, int element, const Eigen::VectorXd& x, double u) {
  const ModelElement& m = model.elements()[element];
  const ElementParameters& p = m.element.parameters();
  const CurvePoint now = EvaluateCubic(ElementVector(m, x), p.length, u);
  const CurvePoint reference = EvaluateCubic(ElementVector(m, model.reference()), p.length, u);
  // The stress-free state: the reference shape (curved beams), or a straight beam's
  // prescribed reference strain and curvature.
  const Eigen::Vector2d stress_free = Measures(reference) + Eigen::Vector2d(p.reference_strain, p.reference_curvature);
  const Eigen::Vector2d measures = Measures(now) - stress_free;
  SectionState s;
  s.position = now.r;
  s.displacement = now.r - reference.r;
  s.stretch = now.slope.norm();
  if (s.stretch > 0) s.direction = now.slope / s.stretch;
  s.strain = measures(0);
  s.curvature = measures(1);
  s.axial_force = p.EA * s.strain;
  s.bending_moment = p.EI * s.curvature;
  return s;
}

std::optional<StrainExcess> CheckStrains(const Model& model, const Eigen::VectorXd& x) {
  // The nodes and the 3-point Gauss points: where every rule integrates, or close to it.
  const double g = 0.5 * std::sqrt(0.6);
  const double points[5] = {0, 0.5 - g, 0.5, 0.5 + g, 1};
  std::optional<StrainExcess> worst;
  int first = 0;  // index of the current beam's first element
  const std::vector<ModelElement>& elements = model.elements();
  for (size_t k = 0; k < elements.size(); ++k) {
    if (k > 0 && elements[k].beam != elements[k - 1].beam) first = static_cast<int>(k);
    // EvaluateSection's strain from the slopes alone (a path checks every state it kept).
    const ElementParameters& p = elements[k].element.parameters();
    const Vector8 e = ElementVector(elements[k], x), e_reference = ElementVector(elements[k], model.reference());
    for (const double u : points) {
      const double stretch = Slope(e, p.length, u).norm();
      const double strain = (stretch - 1) - ((Slope(e_reference, p.length, u).norm() - 1) + p.reference_strain);
      // A NaN strain counts too: it is outside every band.
      const bool outside = !(std::abs(strain) <= kStrainBand);
      if (outside && (!worst || !(std::abs(strain) <= std::abs(worst->strain)))) {
        worst = StrainExcess{elements[k].beam, static_cast<int>(k) - first, u, strain, stretch};
      }
    }
  }
  return worst;
}

std::string DescribeStrainExcess(const Model& model, const StrainExcess& excess) {
  const BeamSpec& beam = model.beams()[excess.beam];
  std::ostringstream text;
  text << beam.path << " (" << Quote(beam.name) << ") element " << excess.element << " of " << beam.elements
       << " at x/l = " << Brief(excess.u) << ": axial strain " << Brief(excess.strain)
       << " (|r'| = " << Brief(excess.stretch) << "), beyond |strain| " << Brief(kStrainBand)
       << ": outside the small-strain range of the elements' strain measures and linear material law, or a mesh "
          "too coarse for the shape; do not trust this state";
  return text.str();
}

}  // namespace ancf
