#include "ancf/solvers/modes.h"

#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include <ancf/input_error.h>

#include "assembly/force_assembler.h"
#include "assembly/mass_matrix.h"

namespace ancf {

Modes ComputeModes(const Model& model, const Eigen::VectorXd& q, double lambda) {
  const Eigen::MatrixXd M_dense(AssembleMassMatrix(model));
  if (const std::string follower = model.FirstFollowerLoad(); !follower.empty()) {
    throw InputError(follower, "a follower load makes the tangent unsymmetric: no real modes");
  }
  const ForceAssembler system(model);
  Eigen::VectorXd R;
  SparseMatrix K;
  system.Evaluate(q, lambda, &R, &K);
  const Eigen::MatrixXd K_dense(K);
  // Only the lower triangles are read; K's is exact (the kernels fill both from one value).
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(K_dense, M_dense);
  Modes modes;
  modes.omega_squared = solver.eigenvalues();
  modes.shapes = solver.eigenvectors();
  const double zero = 100 * std::numeric_limits<double>::epsilon() * modes.omega_squared.cwiseAbs().maxCoeff();
  modes.omega.resize(modes.omega_squared.size());
  for (Eigen::Index k = 0; k < modes.omega_squared.size(); ++k) {
    const double w2 = modes.omega_squared(k);
    modes.omega(k) = std::copysign(std::sqrt(std::abs(w2)), w2);
    modes.kinds.push_back(std::abs(w2) <= zero ? ModeKind::kZeroEnergy
                                               : (w2 < 0 ? ModeKind::kUnstable : ModeKind::kVibration));
  }
  return modes;
}

}  // namespace ancf
