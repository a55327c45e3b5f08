#pragma once

// The ranges of the solvers' options that StaticOptions::Validate and
// DynamicOptions::Validate share, and the memory a run may keep (docs/scene-format.md,
// "Ranges", gives each one and why).

#include <string>

#include "common/format.h"
#include "common/require.h"

namespace ancf {

// Newton's step test, relative to the structure's size: below 1e-16 it asks for less than
// one rounding of a coordinate; above 1e-3 the accepted state is not an equilibrium (or a
// time step) worth the name.
inline constexpr double kMinNewtonTolerance = 1e-16;
inline constexpr double kMaxNewtonTolerance = 1e-3;
// Newton converges in a few iterations when it converges at all; the cap bounds the time one
// failing step costs (and keeps Ceres' 20 per unit within an int).
inline constexpr int kMaxIterations = 1000;
// What a run keeps in memory as it goes: the static path one state vector per converged step
// (8 bytes per dof), a dynamic run one time_series row per sample.
inline constexpr double kStoredStateBudget = 1024.0 * 1024 * 1024;  // bytes
inline constexpr long kMaxLoadSteps = 1000000;
inline constexpr long kMaxSamples = 1000000;
// Arc-length paths: a target load factor, a path length and a step within +-1e6 (loads are
// scaled by them: beyond, the scene's loads are mis-sized); the steps a path takes when its
// max_steps does not say (fewer when the memory budget is smaller).
inline constexpr double kMaxLoadFactor = 1e6;
inline constexpr int kMaxArcSteps = 10000;

inline void RequireNewtonTolerance(double value, const std::string& path) {
  RequirePositiveIn(value, kMinNewtonTolerance, kMaxNewtonTolerance, path);
}

inline void RequireIterations(int value, const std::string& path) {
  RequireCount(value, 1, kMaxIterations, path, "Newton converges in a few or not at all");
}

}  // namespace ancf
