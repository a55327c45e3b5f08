#pragma once

// Process-wide counts of the expensive evaluations, so tests can check that a scene computes
// only what it needs (a static solve never assembles the mass matrix, an explicit integrator
// never evaluates a stiffness kernel, a scene without gravity never calls the distributed-load
// kernel).
//
// Each assembly adds its number of element kernel calls once, after its loop: one relaxed
// atomic add per assembly, never one per element, so counting costs nothing measurable and
// is safe from any thread. Callers that count (grep kernel_counters::Add):
//   energy, gradient, hessian   ForceAssembler::Evaluate (gradient or hessian), StrainEnergy,
//                               DiscreteGradient (two energies and a gradient or hessian)
//   distributed_load            BeamElement::DistributedLoad (Model::Build, once per element)
//   mass_matrix                 AssembleMassMatrix (one per assembly of the whole model)
//   strain_residuals, damping   the callers of the strain-residual and damping kernels

#include <atomic>

namespace ancf::kernel_counters {

enum Counter {
  kEnergy,           // element energy kernel calls
  kGradient,         // energy + gradient (internal force) kernel calls
  kHessian,          // energy + gradient + Hessian (tangent stiffness) kernel calls
  kStrainResiduals,  // strain-residual kernel calls, with or without the Jacobian
  kMassMatrix,       // mass-matrix assemblies of a whole model
  kDistributedLoad,  // distributed/gravity load kernel calls (one per element and load)
  kDamping,          // damping evaluations (dynamics)
  kNumCounters
};

struct Snapshot {
  long energy = 0, gradient = 0, hessian = 0, strain_residuals = 0, mass_matrix = 0, distributed_load = 0, damping = 0;
};

inline std::atomic<long> counts[kNumCounters];

inline void Add(Counter counter, long n) {
  counts[counter].fetch_add(n, std::memory_order_relaxed);
}

inline void Reset() {
  for (std::atomic<long>& c : counts) c.store(0, std::memory_order_relaxed);
}

inline Snapshot Read() {
  auto get = [](Counter c) { return counts[c].load(std::memory_order_relaxed); };
  Snapshot s;
  s.energy = get(kEnergy);
  s.gradient = get(kGradient);
  s.hessian = get(kHessian);
  s.strain_residuals = get(kStrainResiduals);
  s.mass_matrix = get(kMassMatrix);
  s.distributed_load = get(kDistributedLoad);
  s.damping = get(kDamping);
  return s;
}

}  // namespace ancf::kernel_counters
