#pragma once

// The constant mass matrix of a Model in its free coordinates, M_q = sum_k T_k^T M_e T_k
// (Eq. 7-8 per element, assembled as in the finite element method). It depends on nothing
// that changes during a run: assemble it once. Static solves never call this.

#include <ancf/model/model.h>

#include "assembly/force_assembler.h"

namespace ancf {

// @throws InputError naming the beam when a beam has no mass (rhoA = 0): modes and dynamics
// need M positive definite.
SparseMatrix AssembleMassMatrix(const Model& model);

}  // namespace ancf
