// The batched kernels on AVX-512F, 8 lanes (compiled with the flags src/CMakeLists.txt gives this file).
#include <immintrin.h>

#include <ancf/generated/batch_registry.h>

#include "element/batch_kernels.h"

namespace ancf {
namespace {

struct Lanes {
  typedef double V __attribute__((vector_size(64)));
  // The masked form with every lane set: GCC 12's _mm512_sqrt_pd passes _mm512_undefined_pd(),
  // which its own -W(maybe-)uninitialized flags.
  static V Sqrt(V x) { return (V)_mm512_mask_sqrt_pd((__m512d)x, 0xFF, (__m512d)x); }
};

constexpr BatchKernelSet kKernels{KernelIsa::kAvx512, 64 / 8, generated::BatchKernelTable<Lanes>::kernels};

}  // namespace

const BatchKernelSet& Avx512BatchKernels() {
  return kKernels;
}

}  // namespace ancf
