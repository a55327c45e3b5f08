#pragma once

// The equations of motion of a Model, shared by every integrator:
//
//     M q'' + F(q, q', t) + G(q)^T lambda = 0,    g(q, t) = 0,
//
// with M the constant mass matrix (beams, Eq. 8, and rigid bodies), F = R(q, t) + D(q, q')
// the internal forces minus the loads (each load times its time function) plus damping, and
// g the multiplier constraints (constraints.h). Only what the model needs is evaluated: no
// damping kernels without damping, no load factors when every load is constant, no
// multiplier algebra without multiplier constraints, and the stiffness kernels only when an
// implicit integrator asks for K.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseLU>

#include <ancf/model/model.h>
#include <ancf/solvers/time_integration.h>

#include "assembly/force_assembler.h"
#include "dynamics/constraints.h"
#include "linalg/sparse_ldlt.h"
#include "linalg/sparse_matrix.h"

namespace ancf {

class DynamicSystem {
 public:
  // @throws InputError when a beam has no mass or a follower load is present.
  DynamicSystem(const Model& model, const DampingOptions& damping);

  const Model& model() const { return model_; }
  const ForceAssembler& forces() const { return forces_; }
  const ConstraintSet& constraints() const { return constraints_; }
  // M in K's sparsity pattern (ForceAssembler::pattern()).
  const SparseMatrix& mass() const { return M_; }
  // M x, from M's own nonzeros (half of K's pattern: a beam's x and y rows do not couple in
  // M), so the product costs half; the same sums as mass() * x, as the terms left out are 0.
  void MassTimes(const Eigen::VectorXd& x, Eigen::VectorXd* out) const { out->noalias() = M_nonzeros_ * x; }
  bool damped() const { return damping_.active(); }

  // Each load's time function at t (Model::loads() order); empty when every load is
  // constant at 1, so the static assembly runs unchanged.
  std::vector<double> LoadFactors(double t) const;

  // F(q, v, t); unless null, K = dF/dq and C = dF/dv (pattern(); C only when damped()).
  // K holds the exact stiffness of R; damping's dependence on q through the strain
  // Jacobians is left out of K (the Newton iteration then converges linearly, not
  // quadratically, when strain-rate damping is on).
  void Forces(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double t, Eigen::VectorXd* F, SparseMatrix* K,
              SparseMatrix* C) const;

  // Forces with the internal force from the discrete gradient of the strain energy between
  // q0 and q1 (ForceAssembler::DiscreteGradient), for energy-momentum schemes: loads at
  // q_mid = (q0 + q1) / 2 with their time functions at t_mid, damping at (q_mid, v_mid), K at
  // q_mid (the correction term's derivative left out). Then F . (q1 - q0) is exactly
  // U(q1) - U(q0), minus exactly the work f(t_mid) Q . (x1 - x0) of dead forces, distributed
  // loads and gravity (constant generalized forces: linear potentials), plus
  // h v_mid . D(q_mid, v_mid) when v_mid = (q1 - q0) / h. A moment's generalized force turns
  // with the slope: at the midpoint slope it works 2 M tan(phi/2) over a turn phi at constant
  // slope length, not M phi, so for moments the energy identity holds only to
  // M (phi - 2 tan(phi/2)) ~ -M phi^3 / 12 per step (docs/dynamics.md, "Discrete gradient").
  void DiscreteGradientForces(const Eigen::VectorXd& q0, const Eigen::VectorXd& q1, const Eigen::VectorXd& v_mid,
                              double t_mid, Eigen::VectorXd* F, SparseMatrix* K, SparseMatrix* C) const;

  // Kinetic energy v^T M v / 2, and the linear and angular momentum (about the origin) of
  // the raw state x, x' (beams: integral of rhoA r x r'; bodies: m X x X' + J angle').
  double KineticEnergy(const Eigen::VectorXd& v) const { return 0.5 * v.dot(M_nonzeros_ * v); }
  Eigen::Vector3d Momentum(const Eigen::VectorXd& x, const Eigen::VectorXd& x_dot) const;
  // The power the damping dissipates, v^T D(q, v) >= 0 (0 without damping).
  double DampingPower(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const;

 private:
  // Adds the damping force at (q, v) to F and, unless null, sets C (Forces).
  void AddDamping(const Eigen::VectorXd& q, const Eigen::VectorXd& v, Eigen::VectorXd* F, SparseMatrix* C) const;

  const Model& model_;
  ForceAssembler forces_;
  ConstraintSet constraints_;
  SparseMatrix M_;
  SparseMatrix M_nonzeros_;  // M_ without its structural zeros
  DampingOptions damping_;
  bool constant_loads_ = true;
};

// The linear system of one Newton iteration of an implicit step,
//     [S  G^T] [dq]   [top   ]
//     [G   0 ] [mu] = [bottom],    S = M + s (K + sum lambda_k d2g_k/dq2) + s_C C,
// factorized by LDL^T when there are no multipliers and by LU otherwise; the symbolic
// analysis is done once per run (the pattern never changes).
class ImplicitStepMatrix {
 public:
  explicit ImplicitStepMatrix(const DynamicSystem& system) : system_(system) {}
  // False when the matrix is singular.
  bool Factorize(const SparseMatrix& K, const SparseMatrix* C, double s, double s_C, const Eigen::VectorXd& q,
                 const Eigen::VectorXd& lambda, const RowSparseMatrix* G);
  // The M-block alone (s = 0) with the constraint rows: initial conditions.
  bool FactorizeMass(const RowSparseMatrix* G);
  // True when the factorized matrix is the iteration matrix of a step with these s, s_C
  // (at some earlier state): what modified Newton reuses.
  bool Holds(double s, double s_C) const { return s == s_ && s_C == s_C_; }
  void Solve(const Eigen::VectorXd& top, const Eigen::VectorXd& bottom, Eigen::VectorXd* dq, Eigen::VectorXd* mu);

 private:
  bool FactorizeSaddle(const SparseMatrix& S, const RowSparseMatrix& G, const std::vector<Eigen::Triplet<double>>& H);

  const DynamicSystem& system_;
  SparseMatrix S_;
  SparseLDLT ldlt_;
  Eigen::SparseLU<SparseMatrix, Eigen::COLAMDOrdering<int>> lu_;
  SparseMatrix A_;                                // the saddle-point matrix; its pattern is fixed on first use
  std::vector<int> S_slots_, G_slots_, H_slots_;  // where each source entry goes in A_
  std::vector<Eigen::Triplet<double>> H_;
  double s_ = -1, s_C_ = -1;  // of the factorized matrix; -1: none, or M alone
  bool saddle_ = false;
};

// Consistent initial conditions at t: the velocities nearest to v0 in the kinetic-energy
// norm that satisfy G v + g_t = 0, then the accelerations and multipliers of
// M q'' + G^T lambda = -F, G q'' = gamma. @throws InputError naming the first constraint
// that q0 violates, or when the initial system is singular (a constraint set that is
// redundant or locks the mechanism).
struct ConsistentStart {
  Eigen::VectorXd v, qdd, lambda;
};
ConsistentStart MakeConsistentStart(const DynamicSystem& system, ImplicitStepMatrix* solver, const Eigen::VectorXd& q0,
                                    const Eigen::VectorXd& v0, double t0);

}  // namespace ancf
