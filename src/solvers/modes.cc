#include "solvers/modes.h"

#include <Eigen/Eigenvalues>

#include "assembly/mass_matrix.h"
#include "assembly/static_system.h"
#include "common/input_error.h"

namespace ancf {

Modes ComputeModes(const Model& model, const Eigen::VectorXd& q, double lambda) {
  for (const BeamSpec& beam : model.scene().beams) {
    if (!(beam.section.rhoA > 0)) throw InputError(beam.path + ".rhoA", "vibration modes need mass: must be > 0, got 0");
  }
  const StaticSystem system(model);
  if (!system.symmetric()) {
    throw InputError("loads", "follower loads make the tangent unsymmetric: no real modes");
  }
  Eigen::VectorXd R;
  SparseMatrix K;
  system.Evaluate(q, lambda, &R, &K);
  const Eigen::MatrixXd K_dense(K), M_dense(AssembleMassMatrix(model));
  // Only the lower triangles are read; K's is exact (the kernels fill both from one value).
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(K_dense, M_dense);
  Modes modes;
  modes.omega = solver.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  modes.shapes = solver.eigenvectors();
  return modes;
}

}  // namespace ancf
