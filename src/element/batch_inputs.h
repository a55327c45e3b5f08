#pragma once

// An element's constants into lane j of a batched kernel's `in` (batch_kernels.h): kept out of
// batch_kernels.h, which the per-ISA units include and which must stay free of Eigen.

#include <ancf/generated/kernel_types.h>

#include "element/batch_kernels.h"

namespace ancf {

// in[k * width + j] = l, EA, EI, eps0, kappa0, then the reference strains z0 (KernelInput's
// order, generated::kBatchInputs entries).
inline void PackBatchInput(const generated::KernelInput& element, int j, int width, double* in) {
  const double fields[5] = {element.l, element.EA, element.EI, element.eps0, element.kappa0};
  for (int k = 0; k < kBatchInputs; ++k) in[k * width + j] = k < 5 ? fields[k] : element.reference_strains[k - 5];
}

}  // namespace ancf
