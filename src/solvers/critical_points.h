#pragma once

// Where the tangent turns singular between two converged points of a path (their inertias
// differ): regula falsi (Illinois) on the eigenvalue of the scaled tangent that crosses zero,
// bracketed by the inertia, so every trial point keeps the root between its ends.

#include <optional>

#include <ancf/solvers/static_solver.h>

#include "solvers/path_corrector.h"

namespace ancf {

// The points between a and b are found at load factors between theirs (`on_plane` false: a
// load-controlled path, along which lambda is monotonic), or on planes normal to the chord
// b - a (arc-length paths, where lambda may turn back). `after` is a's index in the path.
// Empty when a trial point does not converge. @pre corrector->symmetric(); a's and b's
// negative_pivots differ and are >= 0. May throw StopRun from the iteration observer.
std::optional<CriticalPoint> LocateCriticalPoint(PathCorrector* corrector, const PathPoint& a, const PathPoint& b,
                                                 bool on_plane, int after);

}  // namespace ancf
