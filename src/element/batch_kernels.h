#pragma once

// The batched element kernels of one instruction set (generated/batch_registry.h): each
// evaluates `width` elements at once, lane j of entry k at [k * width + j]. The per-ISA
// translation units (batch_kernels_<isa>.cc) are compiled with their ISA's flags and include
// nothing but this header, the generated kernels and their ISA's intrinsics, so no inline
// function compiled for a wider ISA can be linked into code that runs on a narrower CPU.

#include <ancf/element/kernel_isa.h>

namespace ancf::generated {
using BatchKernel = void (*)(const double* e, const double* in, double* out);
}  // namespace ancf::generated

namespace ancf {

// Entries per lane of a batched kernel's element constants (generated::kBatchInputs) and of
// its largest output (U, dU/de and d2U/de2).
constexpr int kBatchInputs = 13;
constexpr int kBatchMaxOutputs = 73;

struct BatchKernelSet {
  KernelIsa isa;
  int width;
  // [formulation and rule, as generated::kFormulationKernels][curved][variant, as KernelVariants]
  const generated::BatchKernel (*kernels)[2][5];
};

// @pre KernelIsaSupported(isa).
const BatchKernelSet& BatchKernels(KernelIsa isa);

// One per translation unit; the x86 ones exist only where the build targets x86-64.
const BatchKernelSet& ScalarBatchKernels();
const BatchKernelSet& Sse2BatchKernels();
const BatchKernelSet& Avx2BatchKernels();
const BatchKernelSet& Avx512BatchKernels();

}  // namespace ancf
