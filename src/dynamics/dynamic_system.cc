#include "dynamics/dynamic_system.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/QR>

#include <ancf/input_error.h>

#include "assembly/mass_matrix.h"
#include "common/check.h"
#include "common/kernel_counters.h"

namespace ancf {

DynamicSystem::DynamicSystem(const Model& model, const DampingOptions& damping)
    : model_(model), forces_(model), constraints_(model), damping_(damping) {
  if (const std::string follower = model.FirstFollowerLoad(); !follower.empty()) {
    throw InputError(follower, "follower loads are not supported in dynamics yet");
  }
  // M in K's pattern (M's entries are a subset), so iteration matrices are value-wise sums.
  M_ = SparseMatrix(forces_.pattern() * 0.0 + AssembleMassMatrix(model));
  ANCF_CHECK(M_.nonZeros() == forces_.pattern().nonZeros());
  M_nonzeros_ = M_.pruned(0.0, 0.0);
  for (const LoadSpec& load : model.loads()) {
    if (load.function && (load.function->type != TimeFunction::Type::kConstant || load.function->value != 1)) {
      constant_loads_ = false;
    }
  }
}

std::vector<double> DynamicSystem::LoadFactors(double t) const {
  if (constant_loads_) return {};
  std::vector<double> factors;
  for (const LoadSpec& load : model_.loads()) factors.push_back(load.function ? (*load.function)(t)(0) : 1.0);
  return factors;
}

void DynamicSystem::Forces(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double t, Eigen::VectorXd* F,
                           SparseMatrix* K, SparseMatrix* C) const {
  const std::vector<double> factors = LoadFactors(t);
  forces_.Evaluate(q, 1.0, F, K, factors.empty() ? nullptr : &factors);
  AddDamping(q, v, F, C);
}

void DynamicSystem::DiscreteGradientForces(const Eigen::VectorXd& q0, const Eigen::VectorXd& q1,
                                           const Eigen::VectorXd& v_mid, double t_mid, Eigen::VectorXd* F,
                                           SparseMatrix* K, SparseMatrix* C) const {
  const std::vector<double> factors = LoadFactors(t_mid);
  forces_.DiscreteGradient(q0, q1, 1.0, F, K, factors.empty() ? nullptr : &factors);
  if (damping_.active()) AddDamping(0.5 * (q0 + q1), v_mid, F, C);
}

void DynamicSystem::AddDamping(const Eigen::VectorXd& q, const Eigen::VectorXd& v, Eigen::VectorXd* F,
                               SparseMatrix* C) const {
  if (!damping_.active()) return;
  if (C != nullptr) {
    if (C->nonZeros() != M_.nonZeros()) *C = M_;
    Eigen::Map<Eigen::VectorXd>(C->valuePtr(), C->nonZeros()).setZero();
  }
  if (damping_.strain_rate > 0) forces_.AddStrainRateDamping(q, v, damping_.strain_rate, F, C);
  if (damping_.mass_proportional > 0) {
    kernel_counters::Add(kernel_counters::kDamping, 1);
    *F += damping_.mass_proportional * (M_ * v);
    if (C != nullptr) {
      Eigen::Map<Eigen::VectorXd>(C->valuePtr(), C->nonZeros()) +=
          damping_.mass_proportional * Eigen::Map<const Eigen::VectorXd>(M_.valuePtr(), M_.nonZeros());
    }
  }
}

Eigen::Vector3d DynamicSystem::Momentum(const Eigen::VectorXd& x, const Eigen::VectorXd& x_dot) const {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  auto cross = [](double ax, double ay, double bx, double by) { return ax * by - ay * bx; };
  // M_e = mbar (x) I_2 over the 4 nodal 2-vectors (position, slope, position, slope); the
  // position shape functions sum to 1, so the momentum is sum over position rows of mbar e'.
  for (const ModelElement& e : model_.elements()) {
    const Matrix8 M = e.element.MassMatrix();
    const std::vector<int>& raw = e.gather.raw;
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b < 4; ++b) {
        const double m = M(2 * a, 2 * b);
        const double ax = x(raw[2 * a]), ay = x(raw[2 * a + 1]);
        const double bx = x_dot(raw[2 * b]), by = x_dot(raw[2 * b + 1]);
        if (a % 2 == 0) p.head<2>() += m * Eigen::Vector2d(bx, by);
        p(2) += m * cross(ax, ay, bx, by);
      }
    }
  }
  for (size_t b = 0; b < model_.bodies().size(); ++b) {
    const BodySpec& body = model_.bodies()[b];
    const int v = model_.BodyRawIndex(static_cast<int>(b), 0);
    p.head<2>() += body.mass * x_dot.segment<2>(v);
    p(2) += body.mass * cross(x(v), x(v + 1), x_dot(v), x_dot(v + 1)) + body.inertia * x_dot(v + 2);
  }
  return p;
}

double DynamicSystem::DampingPower(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
  if (!damping_.active()) return 0;
  Eigen::VectorXd D = damping_.mass_proportional * (M_ * v);
  if (damping_.strain_rate > 0) forces_.AddStrainRateDamping(q, v, damping_.strain_rate, &D, nullptr);
  return v.dot(D);
}

bool ImplicitStepMatrix::Factorize(const SparseMatrix& K, const SparseMatrix* C, double s, double s_C,
                                   const Eigen::VectorXd& q, const Eigen::VectorXd& lambda, const RowSparseMatrix* G) {
  const SparseMatrix& M = system_.mass();
  s_ = s_C_ = -1;
  if (S_.nonZeros() != M.nonZeros()) S_ = M;
  auto values = [](const SparseMatrix& A) { return Eigen::Map<const Eigen::VectorXd>(A.valuePtr(), A.nonZeros()); };
  Eigen::Map<Eigen::VectorXd> S(S_.valuePtr(), S_.nonZeros());
  S = values(M) + s * values(K);
  if (C != nullptr) S += s_C * values(*C);
  bool factorized;
  if (G == nullptr) {
    saddle_ = false;
    if (!ldlt_.analyzed()) ldlt_.Analyze(S_);
    factorized = ldlt_.Factorize(S_);
  } else {
    H_.clear();
    system_.constraints().AddMultiplierHessian(q, lambda, &H_);
    for (Eigen::Triplet<double>& h : H_) h = Eigen::Triplet<double>(h.row(), h.col(), s * h.value());
    factorized = FactorizeSaddle(S_, *G, H_);
  }
  if (factorized) {
    s_ = s;
    s_C_ = s_C;
  }
  return factorized;
}

bool ImplicitStepMatrix::FactorizeMass(const RowSparseMatrix* G) {
  s_ = s_C_ = -1;
  if (G == nullptr) {
    saddle_ = false;
    if (!ldlt_.analyzed()) ldlt_.Analyze(system_.mass());
    return ldlt_.Factorize(system_.mass());
  }
  return FactorizeSaddle(system_.mass(), *G, {});
}

namespace {

// Index into A's values of entry (row, col), which must be in A's pattern.
int SlotOf(const SparseMatrix& A, int row, int col) {
  const int* begin = A.innerIndexPtr() + A.outerIndexPtr()[col];
  const int* end = A.innerIndexPtr() + A.outerIndexPtr()[col + 1];
  const int* found = std::lower_bound(begin, end, row);
  ANCF_CHECK(found != end && *found == row);
  return static_cast<int>(found - A.innerIndexPtr());
}

}  // namespace

bool ImplicitStepMatrix::FactorizeSaddle(const SparseMatrix& S, const RowSparseMatrix& G,
                                         const std::vector<Eigen::Triplet<double>>& H) {
  saddle_ = true;
  const int n = static_cast<int>(S.rows()), m = static_cast<int>(G.rows());
  // The pattern once (S's, G's in both blocks, every multiplier Hessian entry, the zero
  // diagonal of the multiplier block whatever G's values), with where each source entry
  // goes; then every factorization only writes values.
  if (A_.rows() != n + m) {
    std::vector<Eigen::Triplet<double>> entries;
    system_.constraints().AddHessianPattern(&entries);
    for (int j = 0; j < S.outerSize(); ++j) {
      for (SparseMatrix::InnerIterator it(S, j); it; ++it) entries.emplace_back(it.row(), it.col(), 0.0);
    }
    for (int i = 0; i < G.outerSize(); ++i) {
      for (RowSparseMatrix::InnerIterator it(G, i); it; ++it) {
        entries.emplace_back(n + i, it.col(), 0.0);
        entries.emplace_back(it.col(), n + i, 0.0);
      }
      entries.emplace_back(n + i, n + i, 0.0);
    }
    A_.resize(n + m, n + m);
    A_.setFromTriplets(entries.begin(), entries.end());
    A_.makeCompressed();
    for (int j = 0; j < S.outerSize(); ++j) {
      for (SparseMatrix::InnerIterator it(S, j); it; ++it) S_slots_.push_back(SlotOf(A_, it.row(), it.col()));
    }
    for (int i = 0; i < G.outerSize(); ++i) {
      for (RowSparseMatrix::InnerIterator it(G, i); it; ++it) {
        G_slots_.push_back(SlotOf(A_, n + i, it.col()));
        G_slots_.push_back(SlotOf(A_, it.col(), n + i));
      }
    }
    lu_.analyzePattern(A_);
  }
  // The Hessian's triplets come in the same order every call.
  if (H_slots_.size() != H.size()) {
    H_slots_.clear();
    for (const Eigen::Triplet<double>& h : H) H_slots_.push_back(SlotOf(A_, h.row(), h.col()));
  }
  ANCF_CHECK(static_cast<size_t>(S.nonZeros()) == S_slots_.size() &&
             static_cast<size_t>(2 * G.nonZeros()) == G_slots_.size());
  double* a = A_.valuePtr();
  A_.coeffs().setZero();
  for (size_t k = 0; k < S_slots_.size(); ++k) a[S_slots_[k]] += S.valuePtr()[k];
  for (size_t k = 0; k < G_slots_.size(); ++k) a[G_slots_[k]] = G.valuePtr()[k / 2];
  for (size_t k = 0; k < H_slots_.size(); ++k) a[H_slots_[k]] += H[k].value();
  lu_.factorize(A_);
  return lu_.info() == Eigen::Success;
}

void ImplicitStepMatrix::Solve(const Eigen::VectorXd& top, const Eigen::VectorXd& bottom, Eigen::VectorXd* dq,
                               Eigen::VectorXd* mu) {
  if (!saddle_) {
    *dq = ldlt_.Solve(top);
    mu->resize(0);
    return;
  }
  Eigen::VectorXd rhs(top.size() + bottom.size());
  rhs << top, bottom;
  const Eigen::VectorXd x = lu_.solve(rhs);
  *dq = x.head(top.size());
  *mu = x.tail(bottom.size());
}

namespace {

// "joints[1]", "joints[1] and drives[0]": each item once, in row order.
std::string ListRowPaths(const ConstraintSet& constraints, const std::vector<int>& rows) {
  std::vector<std::string> paths;
  for (int k : rows) {
    if (std::find(paths.begin(), paths.end(), constraints.RowPath(k)) == paths.end()) {
      paths.push_back(constraints.RowPath(k));
    }
  }
  std::string out;
  for (size_t k = 0; k < paths.size(); ++k) out += (k == 0 ? "" : k + 1 == paths.size() ? " and " : ", ") + paths[k];
  return out;
}

// G restricted to the dofs it touches, transposed: one dense column per constraint row
// (multiplier rows are few, and each touches at most 8 dofs).
Eigen::MatrixXd TouchedTranspose(const RowSparseMatrix& G) {
  std::vector<int> touched;
  for (int i = 0; i < G.outerSize(); ++i) {
    for (RowSparseMatrix::InnerIterator it(G, i); it; ++it) touched.push_back(static_cast<int>(it.col()));
  }
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  Eigen::MatrixXd Gt = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(touched.size()), G.rows());
  for (int i = 0; i < G.outerSize(); ++i) {
    for (RowSparseMatrix::InnerIterator it(G, i); it; ++it) {
      Gt(std::lower_bound(touched.begin(), touched.end(), static_cast<int>(it.col())) - touched.begin(), i) =
          it.value();
    }
  }
  return Gt;
}

// With M positive definite, [M G^T; G 0] is singular exactly when G's rows are dependent
// (constraints that lock the mechanism while independent leave it regular).
// The rows are taken in order: the first that is a combination of the rows kept before it
// (least squares by a QR of their transposes; residual below 1e-10 of its norm) is thrown,
// named with the rows that combination uses. Returns when every row is independent.
void ThrowDependentRows(const ConstraintSet& constraints, const RowSparseMatrix& G) {
  const Eigen::MatrixXd Gt = TouchedTranspose(G);
  std::vector<int> kept;
  for (int k = 0; k < Gt.cols(); ++k) {
    const double norm = Gt.col(k).norm();
    if (norm == 0) {
      throw InputError(constraints.RowPath(k),
                       "this constraint moves no free coordinate: what it joins is held already by supports or "
                       "eliminated joints (a redundant constraint)");
    }
    if (kept.empty()) {
      kept.push_back(k);
      continue;
    }
    Eigen::MatrixXd A(Gt.rows(), static_cast<Eigen::Index>(kept.size()));
    for (size_t j = 0; j < kept.size(); ++j) A.col(static_cast<Eigen::Index>(j)) = Gt.col(kept[j]);
    const Eigen::VectorXd c = A.colPivHouseholderQr().solve(Gt.col(k));
    if ((A * c - Gt.col(k)).norm() > 1e-10 * norm) {
      kept.push_back(k);
      continue;
    }
    std::vector<int> involved;
    for (size_t j = 0; j < kept.size(); ++j) {
      if (std::abs(c(static_cast<Eigen::Index>(j))) > 1e-10 * c.cwiseAbs().maxCoeff()) involved.push_back(kept[j]);
    }
    involved.push_back(k);
    throw InputError(constraints.RowPath(k),
                     "redundant (linearly dependent) constraints: " + ListRowPaths(constraints, involved) +
                         "; remove one, or free a coordinate they hold twice");
  }
}

}  // namespace

ConsistentStart MakeConsistentStart(const DynamicSystem& system, ImplicitStepMatrix* solver, const Eigen::VectorXd& q0,
                                    const Eigen::VectorXd& v0, double t0) {
  const ConstraintSet& constraints = system.constraints();
  const Model& model = system.model();
  ConsistentStart start;
  Eigen::VectorXd g, F, unused;
  RowSparseMatrix G;
  const bool constrained = !constraints.empty();
  if (constrained) {
    constraints.Evaluate(q0, t0, &g, &G);
    const double tolerance = 1e-9 * model.length_scale();
    for (int k = 0; k < g.size(); ++k) {
      if (std::abs(g(k)) > tolerance) {
        std::ostringstream message;
        message << "the start violates this constraint by " << g(k) << " (row " << k << ")";
        throw InputError(constraints.RowPath(k), message.str());
      }
    }
  }
  if (!solver->FactorizeMass(constrained ? &G : nullptr)) {
    if (constrained) ThrowDependentRows(constraints, G);
    throw InputError(constrained ? constraints.FirstPath() : std::string("bodies"),
                     "the initial mass and constraint matrix is singular: redundant constraints, or a "
                     "constraint set that locks the mechanism");
  }
  const SparseMatrix& M = system.mass();
  if (constrained) {
    solver->Solve(M * v0, -constraints.TimeDerivative(t0), &start.v, &unused);
  } else {
    start.v = v0;
  }
  system.Forces(q0, start.v, t0, &F, nullptr, nullptr);
  const Eigen::VectorXd gamma = constrained ? constraints.AccelerationRightSide(q0, start.v, t0) : Eigen::VectorXd();
  solver->Solve(-F, gamma, &start.qdd, &start.lambda);
  if (!start.qdd.allFinite() || !start.lambda.allFinite()) {
    throw InputError("analysis", "the initial accelerations are not finite (singular mass or constraint matrix)");
  }
  return start;
}

}  // namespace ancf
