// Reference meshes of straight, circular and general curved beams (model_spec.h).

#include "model/beam_mesh.h"

#include <cmath>
#include <string>

#include <ancf/input_error.h>

namespace ancf {
namespace {

Eigen::Vector2d LeftNormal(const Eigen::Vector2d& t) {
  return {-t.y(), t.x()};
}

// |dr/dxi| of the Hermite cubic from (p0, l t0) to (p1, l t1), integrated over xi in [0, 1]
// by 16 three-point Gauss panels (exact for quintics on each panel; the integrand is smooth).
double HermiteArcLength(const Eigen::Vector2d& p0, const Eigen::Vector2d& t0, const Eigen::Vector2d& p1,
                        const Eigen::Vector2d& t1, double l) {
  constexpr int kPanels = 16;
  const double a = std::sqrt(0.6);
  const double nodes[3] = {-a, 0, a}, weights[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  const Eigen::Vector2d chord = p1 - p0;
  double length = 0;
  for (int panel = 0; panel < kPanels; ++panel) {
    for (int g = 0; g < 3; ++g) {
      const double xi = (panel + 0.5 * (1 + nodes[g])) / kPanels;
      // dr/dxi = N3'(xi) (p1 - p0) + l (N2^' t0 + N4^' t1), since N1' = -N3'.
      const Eigen::Vector2d slope =
          6 * xi * (1 - xi) * chord + l * ((1 - 4 * xi + 3 * xi * xi) * t0 + (3 * xi * xi - 2 * xi) * t1);
      length += 0.5 * weights[g] * slope.norm() / kPanels;
    }
  }
  return length;
}

// The element length l of one curve interval: the arc length of its own Hermite cubic, whose
// slopes are l times the unit tangents, so that x runs at about unit speed. Found as the
// fixed point of l -> arc length(l), which converges fast (its derivative vanishes for a
// straight interval); an interval whose tangents turn too far back has none.
double CurveElementLength(const BeamSpec& beam, int k) {
  const Eigen::Vector2d& p0 = beam.points[k];
  const Eigen::Vector2d& p1 = beam.points[k + 1];
  const Eigen::Vector2d& t0 = beam.tangents[k];
  const Eigen::Vector2d& t1 = beam.tangents[k + 1];
  double l = (p1 - p0).norm();
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double next = HermiteArcLength(p0, t0, p1, t1, l);
    if (!(next > 0) || !std::isfinite(next) || next > 1e3 * (p1 - p0).norm()) break;
    if (std::abs(next - l) <= 1e-14 * next) return next;  // any l near the arc length serves: e0 is stress-free
    l = next;
  }
  throw InputError(beam.path + ".points[" + std::to_string(k + 1) + "]",
                   "no element length makes the Hermite cubic from points[" + std::to_string(k) +
                       "] run at unit speed: its tangents turn too far from the chord for one element");
}

}  // namespace

BeamMesh MeshBeam(const BeamSpec& beam) {
  BeamMesh mesh;
  const int n = beam.elements;
  switch (beam.shape) {
    case BeamSpec::Shape::kStraight:
      for (int node = 0; node <= n; ++node) {
        mesh.position.push_back(beam.start + beam.direction * (beam.length * node / n));
        mesh.tangent.push_back(beam.direction);
      }
      mesh.element_length.assign(n, beam.length / n);
      break;
    case BeamSpec::Shape::kArc: {
      // Signed radius: the centre is on the left for a counterclockwise arc.
      const double radius = std::copysign(beam.radius, beam.angle);
      const Eigen::Vector2d normal = LeftNormal(beam.direction);
      for (int node = 0; node <= n; ++node) {
        const double turn = beam.angle * node / n;
        const double s = std::sin(turn), versine = 2 * std::pow(std::sin(turn / 2), 2);  // 1 - cos
        mesh.position.push_back(beam.start + radius * (s * beam.direction + versine * normal));
        mesh.tangent.push_back(std::cos(turn) * beam.direction + s * normal);
      }
      mesh.element_length.assign(n, beam.length / n);
      break;
    }
    case BeamSpec::Shape::kCurve:
      for (size_t k = 0; k < beam.points.size(); ++k) {
        mesh.position.push_back(beam.points[k]);
        mesh.tangent.push_back(beam.tangents[k]);  // unit vectors (ModelBuilder::AddBeam)
      }
      for (int k = 0; k < n; ++k) mesh.element_length.push_back(CurveElementLength(beam, k));
      break;
  }
  return mesh;
}

ElementParameters ElementOf(const BeamSpec& beam, const BeamMesh& mesh, int k) {
  ElementParameters element;
  static_cast<BeamSection&>(element) = beam.section;
  element.length = mesh.element_length[k];
  if (beam.shape != BeamSpec::Shape::kStraight) {
    Vector8 e0;
    e0 << mesh.position[k], mesh.tangent[k], mesh.position[k + 1], mesh.tangent[k + 1];
    element.reference_shape = e0;
  }
  return element;
}

}  // namespace ancf
