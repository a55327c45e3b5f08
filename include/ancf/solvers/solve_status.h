#pragma once

// How a solve ended: shared by the static path, the vibration modes' preload and the time
// integrators. A solve never throws on numerical trouble; its summary carries one of these.

#include <string>

namespace ancf {

enum class SolveStatus {
  kConverged,     // reached the end (load factor 1, end time)
  kNotConverged,  // a step failed at the smallest allowed size, or the run was stopped
  kSingular,      // the tangent is singular: a mechanism or missing supports
  kNonFinite,     // NaN or infinity in the residual
};

// "converged", "not_converged", "singular", "non_finite": the names result files use.
const char* StatusName(SolveStatus status);

// Thrown by a solve's observer to stop it (an interrupt, a time limit, a divergence guard):
// the solve ends with status not converged, message `reason`, and what it computed so far.
struct StopRun {
  std::string reason;
};

}  // namespace ancf
