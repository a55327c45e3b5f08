#pragma once

// The core's effective clock, measured: a chain of dependent integer adds retires one a cycle
// on every x86-64 core, so adds per CPU second is cycles per second. This VM's clock moves
// between runs (boost against the host's load, benchmarks/README.md "Bimodal kernel
// timings"), and times move with it; cycles do not.

#include <time.h>

namespace ancf::bench {

inline double ThreadSeconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// Runs `adds` dependent adds; returns the CPU time they took.
inline double AddChainSeconds(long adds) {
  long x = 0;
  const double t0 = ThreadSeconds();
  for (long i = 0; i < adds / 8; ++i) {
#if defined(__x86_64__)
    asm volatile(
        "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\t"
        "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0"
        : "+r"(x));
#else
    x += 8;
    asm volatile("" : "+r"(x));
#endif
  }
  return ThreadSeconds() - t0;
}

// Cycles per second now: the best of 5 chains of 2^21 adds (about 0.6 ms each).
inline double CyclesPerSecond() {
  constexpr long kAdds = 1L << 21;
  double best = 1e9;
  for (int k = 0; k < 5; ++k) {
    const double s = AddChainSeconds(kAdds);
    if (s < best) best = s;
  }
  return kAdds / best;
}

}  // namespace ancf::bench
