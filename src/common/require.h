#pragma once

// The value checks every layer makes on user input, with one wording: a number must be
// finite first ("must be finite, got nan"), then of the right sign ("must be > 0, got -1"),
// then in its range ("must be in [1e-16, 0.001], got 0.5"). The ranges are stated in
// docs/scene-format.md ("Ranges").

#include <cmath>
#include <string>

#include <Eigen/Core>

#include <ancf/input_error.h>

#include "common/format.h"

namespace ancf {

inline void RequireFinite(double value, const std::string& path) {
  if (!std::isfinite(value)) throw InputError(path, "must be finite, got " + Show(value));
}

inline void RequireFinite(const Eigen::Vector2d& v, const std::string& path) {
  if (!v.allFinite()) throw InputError(path, "must be finite, got (" + Show(v.x()) + ", " + Show(v.y()) + ")");
}

inline void RequirePositive(double value, const std::string& path) {
  RequireFinite(value, path);
  if (!(value > 0)) throw InputError(path, "must be > 0, got " + Show(value));
}

inline void RequireNonNegative(double value, const std::string& path) {
  RequireFinite(value, path);
  if (value < 0) throw InputError(path, "must be >= 0, got " + Show(value));
}

// Every physical magnitude (lengths, radii, stiffnesses, masses, inertias, loads, times) lies
// in [kMinMagnitude, kMaxMagnitude]. The element's tangent has terms EI/l^3, the Ceres
// equilibrium form squares them (EI^2/l^6) and the dynamics divide by the mass (rhoA l): at
// most eight magnitudes multiplied, so within 1e+-30 every such product stays in 1e+-240,
// inside the normal doubles with room for the mesh's sums and O(1) coordinates.
inline constexpr double kMinMagnitude = 1e-30;
inline constexpr double kMaxMagnitude = 1e30;

inline void RequireInRange(double value, double low, double high, const std::string& path) {
  RequireFinite(value, path);
  if (!(value >= low && value <= high)) {
    throw InputError(path, "must be in [" + Show(low) + ", " + Show(high) + "], got " + Show(value));
  }
}

// A positive value in [low, high]: the sign is named first ("must be > 0, got -1").
inline void RequirePositiveIn(double value, double low, double high, const std::string& path) {
  RequirePositive(value, path);
  RequireInRange(value, low, high, path);
}

// A positive magnitude.
inline void RequireMagnitude(double value, const std::string& path) {
  RequirePositiveIn(value, kMinMagnitude, kMaxMagnitude, path);
}

// A magnitude that may be 0 (EI of a string, rhoA of a massless beam, no damping).
inline void RequireMagnitudeOrZero(double value, const std::string& path) {
  RequireNonNegative(value, path);
  if (value != 0 && !(value >= kMinMagnitude && value <= kMaxMagnitude)) {
    throw InputError(path,
                     "must be 0 or in [" + Show(kMinMagnitude) + ", " + Show(kMaxMagnitude) + "], got " + Show(value));
  }
}

// A signed quantity (a coordinate, a load component): any size up to kMaxMagnitude.
inline void RequireBounded(double value, const std::string& path) {
  RequireFinite(value, path);
  if (!(std::abs(value) <= kMaxMagnitude)) {
    throw InputError(path, "must be within +-" + Show(kMaxMagnitude) + ", got " + Show(value));
  }
}

inline void RequireBounded(const Eigen::Vector2d& v, const std::string& path) {
  RequireFinite(v, path);
  if (!(v.cwiseAbs().maxCoeff() <= kMaxMagnitude)) {
    throw InputError(path,
                     "must be within +-" + Show(kMaxMagnitude) + ", got (" + Show(v.x()) + ", " + Show(v.y()) + ")");
  }
}

// A beam's stiffness matrix holds bending terms down to ~EI/L^3 (its softest mode, L its
// length) next to axial ones ~EA/l (l an element's length). Beyond EA L^3/(EI l) = 1e14 the
// bending is within ~50 roundings of the axial terms, and the static solver's pivot test
// (1e-14 of a pivot's own diagonal) calls the tangent singular. A string is EI = 0.
inline void RequireResolvableBending(double EA, double EI, double length, double element_length,
                                     const std::string& path) {
  constexpr double kMaxRatio = 1e14;
  const double ratio = EA * length * length / EI * (length / element_length);
  if (EI > 0 && ratio > kMaxRatio) {
    throw InputError(path, "EA L^3/(EI l) = " + Show(ratio) + " (L = " + Show(length) +
                               ", element l = " + Show(element_length) +
                               ") exceeds 1e14: the bending stiffness drowns in the round-off "
                               "of the axial one (EI = 0 makes a string), got " +
                               Show(EI));
  }
}

// A count in [low, high]; `why` (may be empty) says where the cap comes from.
inline void RequireCount(long value, long low, long high, const std::string& path, const std::string& why = "") {
  if (value < low) throw InputError(path, "must be >= " + std::to_string(low) + ", got " + std::to_string(value));
  if (value > high) {
    throw InputError(path, "at most " + std::to_string(high) + (why.empty() ? "" : " (" + why + ")") + ", got " +
                               std::to_string(value));
  }
}

}  // namespace ancf
