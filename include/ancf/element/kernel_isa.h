#pragma once

// The instruction set the element kernels run on in assembly. The assembler evaluates its
// elements in batches, one element per SIMD lane (docs/kernels.md, "Batched kernels"), with
// the widest instruction set the CPU offers, chosen at run time: a portable build runs
// everywhere and uses AVX2 or AVX-512 where the CPU has them. Every path performs the same
// IEEE operations on each element as the scalar kernels (no contraction into fused
// multiply-adds), so all give bit-identical results.

namespace ancf {

enum class KernelIsa {
  kScalar,  // one element at a time
  kSse2,    // 2 lanes (every x86-64 CPU)
  kAvx2,    // 4 lanes
  kAvx512,  // 8 lanes (AVX-512F)
};

const char* KernelIsaName(KernelIsa isa);  // "scalar", "sse2", "avx2", "avx512"
int KernelIsaWidth(KernelIsa isa);         // elements per batch: 1, 2, 4, 8
// Whether this build has the path and this CPU and OS can run it (scalar: always).
bool KernelIsaSupported(KernelIsa isa);
// The widest supported path, or the one the environment variable ANCF_KERNEL_ISA names
// (scalar, sse2, avx2, avx512: to compare paths or to rule one out). Throws InputError with
// path "ANCF_KERNEL_ISA" if it names an unknown or unsupported path.
KernelIsa DefaultKernelIsa();

}  // namespace ancf
