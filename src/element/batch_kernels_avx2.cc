// The batched kernels on AVX2, 4 lanes (compiled with the flags src/CMakeLists.txt gives this file).
#include <immintrin.h>

#include <ancf/generated/batch_registry.h>

#include "element/batch_kernels.h"

namespace ancf {
namespace {

struct Lanes {
  typedef double V __attribute__((vector_size(32)));
  static V Sqrt(V x) { return (V)_mm256_sqrt_pd((__m256d)x); }
};

constexpr BatchKernelSet kKernels{KernelIsa::kAvx2, 32 / 8, generated::BatchKernelTable<Lanes>::kernels};

}  // namespace

const BatchKernelSet& Avx2BatchKernels() {
  return kKernels;
}

}  // namespace ancf
