// The batched kernels one element at a time: the portable path, and the reference the vector
// paths are tested against.
#include <cmath>

#include <ancf/generated/batch_registry.h>

#include "element/batch_kernels.h"

namespace ancf {
static_assert(kBatchInputs == generated::kBatchInputs);

namespace {

struct Lanes {
  using V = double;
  static double Sqrt(double x) { return std::sqrt(x); }
};

constexpr BatchKernelSet kKernels{KernelIsa::kScalar, 1, generated::BatchKernelTable<Lanes>::kernels};

}  // namespace

const BatchKernelSet& ScalarBatchKernels() {
  return kKernels;
}

}  // namespace ancf
