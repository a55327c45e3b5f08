// The batched kernels on SSE2, 2 lanes (compiled with the flags src/CMakeLists.txt gives this file).
#include <immintrin.h>

#include <ancf/generated/batch_registry.h>

#include "element/batch_kernels.h"

namespace ancf {
namespace {

struct Lanes {
  typedef double V __attribute__((vector_size(16)));
  static V Sqrt(V x) { return (V)_mm_sqrt_pd((__m128d)x); }
};

constexpr BatchKernelSet kKernels{KernelIsa::kSse2, 16 / 8, generated::BatchKernelTable<Lanes>::kernels};

}  // namespace

const BatchKernelSet& Sse2BatchKernels() {
  return kKernels;
}

}  // namespace ancf
