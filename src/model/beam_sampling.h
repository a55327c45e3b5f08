#pragma once

// Continuum measures of the beams' interpolated shape at points of their elements: the VTK
// point data (io/vtk_files.h) and the strain sanity check of converged states (static solver,
// integrators). They are measures of the Hermite cubic r(x) itself, the same for every
// formulation: axial strain |r'| - 1 and curvature (r' x r'') / |r'|^3, each minus its value
// in the stress-free state (the reference shape of a curved beam, a straight beam's
// reference_strain and reference_curvature). They are not the formulation's internal strain
// measures (chord frame, Green strain, K = r' x r'' / |r'|^2), which agree with them to first
// order in the strain, and not evaluated at its quadrature points.

#include <optional>
#include <string>

#include <Eigen/Core>

#include <ancf/model/model.h>

namespace ancf {

// r, r' and r'' (derivatives in the element's parameter x in [0, l]) at u = x / l of the
// element of length l with nodal vector e (Eq. 2-4).
struct CurvePoint {
  Eigen::Vector2d r, slope, second;
};
CurvePoint EvaluateCubic(const Vector8& e, double l, double u);

// The element's 8 raw coordinates of the raw vector x (positions, or velocities).
Vector8 ElementVector(const ModelElement& element, const Eigen::VectorXd& x);

struct SectionState {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d displacement = Eigen::Vector2d::Zero();  // from the reference shape at the same u
  Eigen::Vector2d direction = Eigen::Vector2d::Zero();     // unit tangent r'/|r'| (0 where r' = 0)
  double stretch = 0;                                      // |r'|
  double strain = 0;                                       // |r'| - 1 minus the stress-free value
  double curvature = 0;                                    // (r' x r'')/|r'|^3 minus the stress-free value
  double axial_force = 0;                                  // EA strain
  double bending_moment = 0;                               // EI curvature
};

// Element `element` (index into Model::elements()) of the raw state x at u in [0, 1].
SectionState EvaluateSection(const Model& model, int element, const Eigen::VectorXd& x, double u);

// Beyond this |axial strain| a state is reported as outside the elements' range: their strain
// measures differ from each other by O(strain^2) (Green strain (|r'|^2 - 1)/2 is 5 % above
// |r'| - 1 at 0.1) and their material law is linear, so a result there says more about the
// choice of measure than about the structure.
inline constexpr double kStrainBand = 0.1;

// The point of largest |strain| among every element's nodes and 3-point Gauss points.
struct StrainExcess {
  int beam = 0, element = 0;  // element: index within its beam
  double u = 0;               // x / l within the element
  double strain = 0, stretch = 0;
};
// The largest |strain| of state x when it exceeds kStrainBand, else nothing.
std::optional<StrainExcess> CheckStrains(const Model& model, const Eigen::VectorXd& x);
// "beams[0] (\"tip\") element 3 of 8 at x/l = 0.5: axial strain -1 (|r'| = 1e-10), beyond ...":
// the interpolated shape is strained beyond the elements' range, or the mesh cannot follow it
// (a bend sharper than its elements resolve).
std::string DescribeStrainExcess(const Model& model, const StrainExcess& excess);

}  // namespace ancf
