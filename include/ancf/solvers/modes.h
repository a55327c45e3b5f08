#pragma once

// Small vibrations about a state: the generalized eigenproblem K phi = omega^2 M phi with the
// tangent K at (q, lambda) and the constant mass matrix M, in the free coordinates. About the
// unloaded straight reference this gives the linear (Euler-Bernoulli and axial) frequencies;
// about a loaded state, the frequencies including geometric stiffening.
//
// Dense (Eigen's GeneralizedSelfAdjointEigenSolver): meant for up to a few thousand dofs.

#include <vector>

#include <Eigen/Core>

#include <ancf/model/model.h>

namespace ancf {

// What a mode says of the state: it vibrates (omega^2 > 0); it costs no energy (omega^2 zero
// to the eigensolver's round-off, |omega^2| <= 100 eps max|omega^2|: a rigid motion or a
// mechanism); or the state is unstable along it (omega^2 < 0, its magnitude the square of the
// rate at which a disturbance grows).
enum class ModeKind { kVibration, kZeroEnergy, kUnstable };
inline constexpr const char* kModeKindNames[] = {"vibration", "zero_energy", "unstable"};

struct Modes {
  Eigen::VectorXd omega_squared;  // eigenvalues, ascending, as computed: never clamped
  // Circular frequencies [rad / time]: sqrt(omega^2), and -sqrt(-omega^2) for an unstable
  // mode (the sign flags it; the magnitude is its growth rate).
  Eigen::VectorXd omega;
  std::vector<ModeKind> kinds;
  Eigen::MatrixXd shapes;  // one column per frequency, M-normalized, in the free coordinates
};

// @throws InputError when a beam has no mass (rhoA = 0) or a follower load makes K unsymmetric.
Modes ComputeModes(const Model& model, const Eigen::VectorXd& q, double lambda);

}  // namespace ancf
