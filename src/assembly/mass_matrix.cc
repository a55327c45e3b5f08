#include "assembly/mass_matrix.h"

#include <vector>

#include <ancf/input_error.h>

#include "common/kernel_counters.h"

namespace ancf {

SparseMatrix AssembleMassMatrix(const Model& model) {
  for (const BeamSpec& beam : model.beams()) {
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
  // A body's coordinates are those of its centre of mass: M = diag(m, m, J), mapped like
  // any raw coordinate (a body coordinate is a dof unless a linear constraint removes it).
  for (size_t b = 0; b < model.bodies().size(); ++b) {
    const BodySpec& body = model.bodies()[b];
    for (int c = 0; c < 3; ++c) {
      const double m = c < 2 ? body.mass : body.inertia;
      const auto& terms = model.raw(model.BodyRawIndex(static_cast<int>(b), c)).terms;
      for (const auto& [i, ti] : terms) {
        for (const auto& [j, tj] : terms) entries.emplace_back(i, j, m * ti * tj);
      }
    }
  }
  SparseMatrix M(model.num_dofs(), model.num_dofs());
  M.setFromTriplets(entries.begin(), entries.end());  // sums the shared nodes' entries
  kernel_counters::Add(kernel_counters::kMassMatrix, 1);
  return M;
}

}  // namespace ancf
