#include "ancf/element/kernel_isa.h"

#include <cstdlib>
#include <string>

#include <ancf/input_error.h>

#include "common/check.h"
#include "element/batch_kernels.h"

namespace ancf {
namespace {

constexpr KernelIsa kAll[] = {KernelIsa::kScalar, KernelIsa::kSse2, KernelIsa::kAvx2, KernelIsa::kAvx512};

KernelIsa FromEnvironment(const char* name) {
  std::string known;
  for (KernelIsa isa : kAll) {
    if (name == std::string(KernelIsaName(isa))) {
      if (!KernelIsaSupported(isa)) {
        throw InputError("ANCF_KERNEL_ISA", std::string("\"") + name + "\" is not supported by this CPU or build");
      }
      return isa;
    }
    known += std::string(known.empty() ? "" : ", ") + KernelIsaName(isa);
  }
  throw InputError("ANCF_KERNEL_ISA", std::string("unknown kernel path \"") + name + "\"; known: " + known);
}

KernelIsa Widest() {
  KernelIsa best = KernelIsa::kScalar;
  for (KernelIsa isa : kAll) {
    if (KernelIsaSupported(isa)) best = isa;
  }
  return best;
}

}  // namespace

const char* KernelIsaName(KernelIsa isa) {
  switch (isa) {
    case KernelIsa::kScalar: return "scalar";
    case KernelIsa::kSse2: return "sse2";
    case KernelIsa::kAvx2: return "avx2";
    case KernelIsa::kAvx512: return "avx512";
  }
  return "?";
}

int KernelIsaWidth(KernelIsa isa) {
  switch (isa) {
    case KernelIsa::kScalar: return 1;
    case KernelIsa::kSse2: return 2;
    case KernelIsa::kAvx2: return 4;
    case KernelIsa::kAvx512: return 8;
  }
  return 1;
}

bool KernelIsaSupported(KernelIsa isa) {
#ifdef ANCF_X86_KERNELS
  // libgcc's checks include the OS's saving of the wider registers (XCR0).
  switch (isa) {
    case KernelIsa::kScalar:
    case KernelIsa::kSse2: return true;
    case KernelIsa::kAvx2: return __builtin_cpu_supports("avx2");
    case KernelIsa::kAvx512: return __builtin_cpu_supports("avx512f");
  }
  return false;
#else
  return isa == KernelIsa::kScalar;
#endif
}

KernelIsa DefaultKernelIsa() {
  const char* name = std::getenv("ANCF_KERNEL_ISA");
  return name != nullptr && *name != '\0' ? FromEnvironment(name) : Widest();
}

const BatchKernelSet& BatchKernels(KernelIsa isa) {
  ANCF_CHECK(KernelIsaSupported(isa));
  switch (isa) {
#ifdef ANCF_X86_KERNELS
    case KernelIsa::kSse2: return Sse2BatchKernels();
    case KernelIsa::kAvx2: return Avx2BatchKernels();
    case KernelIsa::kAvx512: return Avx512BatchKernels();
#endif
    default: return ScalarBatchKernels();
  }
}

}  // namespace ancf
