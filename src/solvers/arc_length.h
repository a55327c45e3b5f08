#pragma once

// Arc-length continuation along an equilibrium path (ArcLengthOptions; docs/static-solver.md,
// "Arc length"): tangent predictor, Ramm's updated-plane corrector (PathCorrector), the
// tangent's inertia at every converged point, and critical points located where it changes.

#include <string>

#include <ancf/solvers/static_solver.h>

#include "solvers/path_corrector.h"

namespace ancf {

struct ArcLengthLimits {
  double target = 1;             // the load factor to land on
  int max_steps = 0;             // steps from the start
  bool steps_are_a_stop = true;  // reaching max_steps is what was asked (else: a failure)
  double max_path_length = 0;    // 0: none
  double first_step = 0, max_step = 0, min_step = 0;
};

// Follows the path from summary->path.back() (whose negative_pivots it sets), appending each
// converged point and critical point and counting iterations, rejected steps, residual and
// force scale into *summary; sets its status and message. @pre corrector->Calibrate passed.
// StopRun from the observers ends it and passes on, the points so far kept.
void TraceArcLength(PathCorrector* corrector, const ArcLengthLimits& limits, const StaticObserver& observe,
                    StaticSummary* summary);

}  // namespace ancf
