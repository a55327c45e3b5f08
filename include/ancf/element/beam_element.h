#pragma once

// One planar ANCF beam element (seed paper, Eq. 1-12): parameters, validation, and evaluation
// of its strain energy, internal force and tangent stiffness through the generated kernels.
//
// Nodal vector e = [r(0), r'(0), r(l), r'(l)] in the global frame (Eq. 3-4). Sign
// convention: the internal force is +dU/de and the tangent stiffness d2U/de2, so static
// equilibrium reads dU/de = Q. Units are the caller's, as long as they are consistent.
//
// Use BeamElement::Create for validated construction; evaluate only the variant you need:
// Energy() costs a fraction of EnergyGradientHessian().

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include <ancf/generated/kernel_registry.h>

namespace ancf {

using Vector8 = generated::Vector8;
using Matrix8 = generated::Matrix8;

// The cross-section and material of a beam: everything an element needs but its length.
struct BeamSection {
  double EA = 0;                            // axial stiffness > 0
  double EI = 0;                            // bending stiffness >= 0
  double rhoA = 0;                          // mass per unit length >= 0
  std::string formulation = "chord_frame";  // see AvailableFormulations()
  std::string quadrature;                   // empty: the formulation's default rule
  double reference_strain = 0;              // eps0, straight beams of formulations that support it
  double reference_curvature = 0;           // kappa0 [1/length], idem (gerstmayr_irschik)
};

struct ElementParameters : BeamSection {
  double length = 0;  // reference length l > 0: the parameter x of r(x) runs over [0, l]
  // A curved element: the nodal vector e0 of its stress-free shape (slopes of about unit
  // length, so that x is close to arc length). Every formulation then measures its strains
  // from those of e0 at the same points (docs/kernels.md, "Curved reference"). Empty: the
  // straight element, stress-free at every rigid placement of [0, l] (Eq. 5-6).
  std::optional<Vector8> reference_shape;
};

// (formulation, quadrature) pairs with generated kernels; the first rule listed for a
// formulation is its default.
std::vector<std::pair<std::string, std::string>> AvailableFormulations();

class BeamElement {
 public:
  // Validates `parameters`; throws InputError whose path is `path` + "." + the field name
  // (e.g. "beams[0].EI: must be >= 0, got -1").
  static BeamElement Create(const ElementParameters& parameters, const std::string& path = "element");

  const ElementParameters& parameters() const { return parameters_; }
  const generated::FormulationKernels& kernels() const { return *kernels_; }
  // The variants this element calls: kernels().curved with a reference shape, else straight.
  const generated::KernelVariants& variants() const { return *variants_; }
  // What batched evaluation needs (assembly): the index of kernels() in
  // generated::kFormulationKernels, whether variants() are the curved ones, and the constants.
  int kernel_index() const { return static_cast<int>(kernels_ - generated::kFormulationKernels); }
  bool curved() const { return variants_ == &kernels_->curved; }
  const generated::KernelInput& kernel_input() const { return input_; }

  double Energy(const Vector8& e) const;
  // @pre force != nullptr.
  double EnergyForce(const Vector8& e, Vector8* force) const;
  // @pre force, stiffness != nullptr. stiffness is symmetric.
  double EnergyForceStiffness(const Vector8& e, Vector8* force, Matrix8* stiffness) const;

  // The energy as a sum of squares, U = |r|^2 / 2, r of size num_strain_residuals(): the
  // strains at the quadrature points weighted by sqrt(stiffness * weight), for least-squares
  // solvers. @pre r != nullptr (and J != nullptr: row-major num_strain_residuals() x 8).
  int num_strain_residuals() const { return kernels_->num_strain_residuals; }
  void StrainResiduals(const Vector8& e, double* r) const;
  void StrainResidualsJacobian(const Vector8& e, double* r, double* J) const;

  // Constant mass matrix (Eq. 8), rhoA * l * [...].
  Matrix8 MassMatrix() const;
  // Consistent nodal vector of a constant load q per unit length.
  Vector8 DistributedLoad(const Eigen::Vector2d& q) const;

 private:
  BeamElement(const ElementParameters& parameters, const generated::FormulationKernels* kernels);

  ElementParameters parameters_;
  const generated::FormulationKernels* kernels_;
  const generated::KernelVariants* variants_;
  generated::KernelInput input_;
};

// Generalized force of a point moment M_z on a node whose slope is s (formulation.md,
// "Loads"): Q = M_z (-s_y, s_x) / |s|^2 on that node's slope coordinates; Q_D_s = dQ/ds.
// @pre Q, Q_D_s != nullptr.
void PointMomentForce(const Eigen::Vector2d& s, double M_z, Eigen::Vector2d* Q, Eigen::Matrix2d* Q_D_s);

// Nodal vector of the element of length l placed rigidly at (X0, Y0) and rotated by theta
// (Eq. 5-6).
Vector8 RigidPlacement(double X0, double Y0, double theta, double l);

}  // namespace ancf
