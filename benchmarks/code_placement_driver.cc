// One generated kernel timed in a loop, for benchmarks/code_placement.sh: the same object code
// linked at different offsets. Prints the best of 9 CPU-time medians, ns per call.
#include <algorithm>
#include <cstdio>
#include <time.h>

#include "gerstmayr_irschik.h"

namespace {

double ThreadSeconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

}  // namespace

int main() {
  using namespace ancf::generated;
  Vector8 e;
  e << 0.1, -0.2, 0.95, 0.3, 0.58, -0.05, 0.9, -0.1;  // a strongly deformed element of length 0.5
  KernelInput in;
  in.l = 0.5;
  in.EA = 1e4;
  in.EI = 10;
  Vector8 g;
  Matrix8 h;
  double best = 1e9, sum = 0;
  constexpr int kCalls = 100000;
  for (int rep = 0; rep < 9; ++rep) {
    const double t0 = ThreadSeconds();
    for (int i = 0; i < kCalls; ++i) {
      sum += GerstmayrIrschikGauss53EnergyGradientHessian(e, in, &g, &h);
      asm volatile("" : : "r"(&g), "r"(&h) : "memory");
    }
    best = std::min(best, (ThreadSeconds() - t0) / kCalls * 1e9);
  }
  std::printf("%.1f\n", sum == 0 ? -1.0 : best);
}
