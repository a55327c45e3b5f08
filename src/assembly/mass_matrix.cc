#include "assembly/mass_matrix.h"

#include <vector>

#include "common/input_error.h"

namespace ancf {

SparseMatrix AssembleMassMatrix(const Model& model) {
  for (const BeamSpec& beam : model.scene().beams) {
    if (!(beam.section.rhoA > 0)) {
      throw InputError(beam.path + ".rhoA", "modes and dynamics need mass: must be > 0, got 0");
    }
  }
  std::vector<Eigen::Triplet<double>> entries;
  for (const ModelElement& e : model.elements()) {
    const Eigen::MatrixXd M = e.gather.T.transpose() * e.element.MassMatrix() * e.gather.T;
    for (int j = 0; j < M.cols(); ++j) {
      for (int i = 0; i < M.rows(); ++i) {
        if (M(i, j) != 0) entries.emplace_back(e.gather.dofs[i], e.gather.dofs[j], M(i, j));
      }
    }
  }
  SparseMatrix M(model.num_dofs(), model.num_dofs());
  M.setFromTriplets(entries.begin(), entries.end());  // sums the shared nodes' entries
  return M;
}

}  // namespace ancf
