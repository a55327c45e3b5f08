#pragma once

// The sparse matrix types of the assembly and the solvers: column-major for tangents, mass
// and iteration matrices; row-major for the constraint Jacobian G, built row by row.

#include <Eigen/SparseCore>

namespace ancf {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using RowSparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

}  // namespace ancf
