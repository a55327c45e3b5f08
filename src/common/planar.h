#pragma once

// Planar rotation shared by the scene reader (body points), the joints and the output.

#include <cmath>

#include <Eigen/Core>

namespace ancf {

// p turned by `angle` (counter-clockwise, radians).
inline Eigen::Vector2d Rotate(double angle, const Eigen::Vector2d& p) {
  const double c = std::cos(angle), s = std::sin(angle);
  return Eigen::Vector2d(c * p.x() - s * p.y(), s * p.x() + c * p.y());
}

}  // namespace ancf
