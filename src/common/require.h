#pragma once

// The value checks every layer makes on user input, with one wording: a number must be
// finite first ("must be finite, got nan"), then of the right sign ("must be > 0, got -1").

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

}  // namespace ancf
