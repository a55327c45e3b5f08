#pragma once

// Small vibrations about a state: the generalized eigenproblem K phi = omega^2 M phi with the
// tangent K at (q, lambda) and the constant mass matrix M, in the free coordinates. About the
// unloaded straight reference this gives the linear (Euler-Bernoulli and axial) frequencies;
// about a loaded state, the frequencies including geometric stiffening.
//
// Two methods (docs/eigen-analyses.md): dense (Eigen's GeneralizedSelfAdjointEigenSolver, every
// mode, time ~ dofs^3) and sparse (Spectra's shift-invert Lanczos on the sparse K and M, the
// lowest modes only, time ~ dofs), the lowest modes checked against the Sylvester inertia of
// LDL^T(K - sigma M) so that none below the highest reported one is missed.

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <ancf/model/model.h>

namespace ancf {

enum class EigenMethod { kAuto, kDense, kSparse };
// "auto", "dense", "sparse": the names scene files and Python use, in EigenMethod order.
inline constexpr const char* kEigenMethodNames[] = {"auto", "dense", "sparse"};
// kAuto's crossover: dense up to this many dofs (benchmarks/README.md, "Eigen-solves": the
// sparse path is faster from ~100 dofs on; below, dense gives every mode in ~2 ms).
inline constexpr int kDenseEigenDofs = 100;

// A phase of a long eigen-solve, for progress displays.
struct EigenProgress {
  std::string phase;       // "factorization", "lanczos", "inertia check", "dense"
  int factorizations = 0;  // LDL^T factorizations so far (shift search and checks)
  long operations = 0;     // operator applications (one solve each) so far
  double shift = 0;        // the shift of the latest factorization
};
// Sees each phase and each Lanczos step; may throw StopRun to interrupt the solve.
using EigenObserver = std::function<void(const EigenProgress&)>;

struct EigenOptions {
  int count = 0;  // lowest modes wanted; 0: all of them (dense)
  EigenMethod method = EigenMethod::kAuto;
  EigenObserver observer;
};

// What a mode says of the state: it vibrates (omega^2 > 0); it costs no energy (|omega^2| at
// the eigensolver's round-off, <= 100 eps times the largest |omega^2|) and is a rigid motion
// of the model (in the span of the translations and the rotation, to round-off) or a
// mechanism (any other); or the state is unstable along it (omega^2 < 0, its magnitude the
// square of the rate at which a disturbance grows).
enum class ModeKind { kVibration, kRigidBody, kMechanism, kUnstable };
inline constexpr const char* kModeKindNames[] = {"vibration", "rigid_body", "mechanism", "unstable"};

struct Modes {
  Eigen::VectorXd omega_squared;  // eigenvalues, ascending, as computed: never clamped
  // Circular frequencies [rad / time]: sqrt(omega^2), and -sqrt(-omega^2) for an unstable
  // mode (the sign flags it; the magnitude is its growth rate).
  Eigen::VectorXd omega;
  std::vector<ModeKind> kinds;
  Eigen::MatrixXd shapes;  // one column per frequency, M-normalized, in the free coordinates
  // Unstable modes of the state, all of them (not only those reported): its count of
  // eigenvalues below -(zero threshold), from the dense spectrum or the inertia.
  int unstable = 0;
  std::string method;   // "dense" or "sparse"
  std::string warning;  // fewer modes than asked for, or a method the request did not fit
};

// The `options.count` lowest modes (all when 0 or more than the dofs, with a warning then).
// @throws InputError when a beam has no mass (rhoA = 0) or a follower load makes K
// unsymmetric; std::runtime_error when Lanczos does not converge.
Modes ComputeModes(const Model& model, const Eigen::VectorXd& q, double lambda, const EigenOptions& options = {});

}  // namespace ancf
