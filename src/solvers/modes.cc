#include "ancf/solvers/modes.h"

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
  modes.omega = solver.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  modes.shapes = solver.eigenvectors();
  return modes;
}

}  // namespace ancf
