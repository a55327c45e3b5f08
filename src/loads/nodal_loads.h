#pragma once

// Generalized forces of nodal loads on one node's coordinates (x, y, slope_x, slope_y), at
// load factor 1, and their Jacobians (formulation.md, "Loads"):
//   force:    Q = (F, 0, 0), constant;
//   moment:   Q = (0, 0, M_z (-s_y, s_x) / |s|^2), the gradient of M_z atan2(s_y, s_x);
//   follower: Q = (f_t t + f_n n, 0, 0), t = s/|s|, n = k x t, turning with the slope.
// The Jacobian enters the tangent stiffness as -lambda * Q_D_x.

#include <Eigen/Core>

#include <ancf/model/model_spec.h>

namespace ancf {

// @pre Q, Q_D_x != nullptr. `value` is the force (global) or follower (tangent frame)
// vector; `moment` the moment.
void NodalLoadForce(LoadSpec::Type type, const Eigen::Vector2d& value, double moment, const Eigen::Vector4d& node,
                    Eigen::Vector4d* Q, Eigen::Matrix4d* Q_D_x);

}  // namespace ancf
