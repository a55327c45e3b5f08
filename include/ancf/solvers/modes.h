#pragma once

// Small vibrations about a state: the generalized eigenproblem K phi = omega^2 M phi with the
// tangent K at (q, lambda) and the constant mass matrix M, in the free coordinates. About the
// unloaded straight reference this gives the linear (Euler-Bernoulli and axial) frequencies;
// about a loaded state, the frequencies including geometric stiffening.
//
// Dense (Eigen's GeneralizedSelfAdjointEigenSolver): meant for up to a few thousand dofs.

#include <Eigen/Core>

#include <ancf/model/model.h>

namespace ancf {

struct Modes {
  Eigen::VectorXd omega;   // circular frequencies [rad / time], ascending; rigid modes ~0
  Eigen::MatrixXd shapes;  // one column per frequency, M-normalized, in the free coordinates
};

// @throws InputError when a beam has no mass (rhoA = 0) or a follower load makes K unsymmetric.
Modes ComputeModes(const Model& model, const Eigen::VectorXd& q, double lambda);

}  // namespace ancf
