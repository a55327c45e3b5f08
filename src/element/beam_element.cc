#include "ancf/element/beam_element.h"

#include <algorithm>
#include <cmath>

#include <ancf/generated/element_loads.h>
#include <ancf/input_error.h>

#include "common/check.h"
#include "common/kernel_counters.h"
#include "common/require.h"

namespace ancf {
namespace {

const generated::FormulationKernels* FindKernels(const ElementParameters& p, const std::string& path) {
  std::string known_formulations;
  std::string known_rules;
  for (int k = 0; k < generated::kNumFormulationKernels; ++k) {
    const generated::FormulationKernels& entry = generated::kFormulationKernels[k];
    if (known_formulations.find(entry.formulation) == std::string::npos) {
      known_formulations += std::string(known_formulations.empty() ? "" : ", ") + entry.formulation;
    }
    if (p.formulation != entry.formulation) continue;
    if (p.quadrature.empty() || p.quadrature == entry.rule) return &entry;
    known_rules += std::string(known_rules.empty() ? "" : ", ") + entry.rule;
  }
  if (known_rules.empty()) {
    throw InputError(path + ".formulation",
                     "unknown formulation \"" + p.formulation + "\"; known: " + known_formulations);
  }
  throw InputError(path + ".quadrature",
                   "formulation \"" + p.formulation + "\" has no rule \"" + p.quadrature + "\"; known: " + known_rules);
}

// A curved element's stress-free shape is its geometry: a prescribed strain on top of it is
// refused rather than guessed at. (That the strains at its points exist is checked once they
// are computed, in Create.)
void CheckReferenceShape(const ElementParameters& p, const std::string& path) {
  for (const auto& [value, field] :
       {std::pair{p.reference_strain, ".reference_strain"}, std::pair{p.reference_curvature, ".reference_curvature"}}) {
    if (value != 0) {
      throw InputError(path + field, "a curved beam is stress-free in its own shape; got " + Show(value));
    }
  }
  if (!p.reference_shape->allFinite()) throw InputError(path + ".reference_shape", "must be finite");
}

}  // namespace

std::vector<std::pair<std::string, std::string>> AvailableFormulations() {
  std::vector<std::pair<std::string, std::string>> out;
  for (int k = 0; k < generated::kNumFormulationKernels; ++k) {
    out.emplace_back(generated::kFormulationKernels[k].formulation, generated::kFormulationKernels[k].rule);
  }
  return out;
}

BeamElement BeamElement::Create(const ElementParameters& p, const std::string& path) {
  RequireMagnitude(p.length, path + ".length");
  RequireMagnitude(p.EA, path + ".EA");
  RequireMagnitudeOrZero(p.EI, path + ".EI");
  RequireMagnitudeOrZero(p.rhoA, path + ".rhoA");
  RequireFinite(p.reference_strain, path + ".reference_strain");
  RequireBounded(p.reference_curvature, path + ".reference_curvature");
  const generated::FormulationKernels* kernels = FindKernels(p, path);
  if (p.reference_shape) CheckReferenceShape(p, path);
  if (!kernels->uses_reference_strain) {
    if (p.reference_strain != 0) {
      throw InputError(path + ".reference_strain", "formulation \"" + p.formulation +
                                                       "\" has a straight, unstrained "
                                                       "reference only; got " +
                                                       Show(p.reference_strain));
    }
    if (p.reference_curvature != 0) {
      throw InputError(path + ".reference_curvature", "formulation \"" + p.formulation +
                                                          "\" has a straight, unstrained "
                                                          "reference only; got " +
                                                          Show(p.reference_curvature));
    }
  }
  BeamElement element(p, kernels);
  if (p.reference_shape) {
    const double* z0 = element.input_.reference_strains;
    if (!std::all_of(z0, z0 + kernels->num_strain_residuals, [](double z) { return std::isfinite(z); })) {
      throw InputError(path + ".reference_shape", "its strains are not finite (a slope of zero length?)");
    }
  }
  return element;
}

BeamElement::BeamElement(const ElementParameters& p, const generated::FormulationKernels* kernels)
    : parameters_(p), kernels_(kernels), variants_(p.reference_shape ? &kernels->curved : &kernels->straight) {
  parameters_.quadrature = kernels->rule;
  input_.l = p.length;
  input_.EA = p.EA;
  input_.EI = p.EI;
  input_.eps0 = p.reference_strain;
  input_.kappa0 = p.reference_curvature;
  if (p.reference_shape) kernels->strains(*p.reference_shape, input_, input_.reference_strains);
}

double BeamElement::Energy(const Vector8& e) const {
  return variants_->energy(e, input_);
}

double BeamElement::EnergyForce(const Vector8& e, Vector8* force) const {
  ANCF_CHECK(force != nullptr);
  return variants_->energy_gradient(e, input_, force);
}

double BeamElement::EnergyForceStiffness(const Vector8& e, Vector8* force, Matrix8* stiffness) const {
  ANCF_CHECK(force != nullptr && stiffness != nullptr);
  return variants_->energy_gradient_hessian(e, input_, force, stiffness);
}

void BeamElement::StrainResiduals(const Vector8& e, double* r) const {
  ANCF_CHECK(r != nullptr);
  variants_->strain_residuals(e, input_, r);
}

void BeamElement::StrainResidualsJacobian(const Vector8& e, double* r, double* J) const {
  ANCF_CHECK(r != nullptr && J != nullptr);
  variants_->strain_residuals_jacobian(e, input_, r, J);
}

Matrix8 BeamElement::MassMatrix() const {
  Matrix8 M;
  generated::MassMatrix(parameters_.length, parameters_.rhoA, &M);
  return M;
}

Vector8 BeamElement::DistributedLoad(const Eigen::Vector2d& q) const {
  Vector8 Q;
  generated::DistributedLoad(parameters_.length, q.x(), q.y(), &Q);
  // Counted per call: it runs once per element and load in Model::Build, never per iteration.
  kernel_counters::Add(kernel_counters::kDistributedLoad, 1);
  return Q;
}

void PointMomentForce(const Eigen::Vector2d& s, double M_z, Eigen::Vector2d* Q, Eigen::Matrix2d* Q_D_s) {
  ANCF_CHECK(Q != nullptr && Q_D_s != nullptr);
  generated::PointMoment(s, M_z, Q, Q_D_s);
}

Vector8 RigidPlacement(double X0, double Y0, double theta, double l) {
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  Vector8 e;
  e << X0, Y0, c, s, X0 + l * c, Y0 + l * s, c, s;
  return e;
}

}  // namespace ancf
