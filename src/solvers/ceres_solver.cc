#include "solvers/ceres_solver.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <utility>

#include <ceres/ceres.h>

#include <ancf/input_error.h>

#include "assembly/force_assembler.h"
#include "common/kernel_counters.h"

namespace ancf {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Where each dof lives: parameter block (one per node with free coordinates) and offset.
struct BlockLayout {
  std::vector<int> block_of_dof, offset_of_dof;
  std::vector<int> block_start, block_size;
};

BlockLayout MakeLayout(const Model& model) {
  BlockLayout layout;
  int current_node = -1;
  for (int d = 0; d < model.num_dofs(); ++d) {
    const int node = model.DofRaw(d) / 4;
    if (node != current_node) {
      layout.block_start.push_back(d);
      layout.block_size.push_back(0);
      current_node = node;
    }
    layout.block_of_dof.push_back(static_cast<int>(layout.block_start.size()) - 1);
    layout.offset_of_dof.push_back(layout.block_size.back()++);
  }
  return layout;
}

// State shared by all cost functions of one problem: the load factor of the current step.
struct StepState {
  double lambda = 0;
};

// A residual block that reads the raw coordinates of one Gather: N of them (8 for an
// element, 4 for a node). T is mostly identity columns, so it is kept as its nonzeros.
template <int N>
class GatherCost : public ceres::CostFunction {
 protected:
  using Raw = Eigen::Matrix<double, N, 1>;
  // d(residuals)/d(x_local), row-major, up to kMaxRows residuals: no allocation per evaluation.
  static constexpr int kMaxRows = 16;
  using RowJacobian = Eigen::Matrix<double, Eigen::Dynamic, N, Eigen::RowMajor, kMaxRows, N>;

  GatherCost(const Gather& gather, const BlockLayout& layout, const StepState& state, int residuals)
      : state_(state), offset_(gather.offset), offset_rate_(gather.offset_rate) {
    if (gather.raw.size() != N || residuals > kMaxRows) {
      throw std::logic_error("ceres_solver: a residual block of unexpected size");
    }
    set_num_residuals(residuals);
    for (size_t j = 0; j < gather.dofs.size(); ++j) {
      const int block = layout.block_of_dof[gather.dofs[j]];
      if (blocks_.empty() || blocks_.back() != block) {
        blocks_.push_back(block);
        mutable_parameter_block_sizes()->push_back(layout.block_size[block]);
        covered_.push_back(0);
      }
      Column column{static_cast<int>(blocks_.size()) - 1, layout.offset_of_dof[gather.dofs[j]], {}};
      for (int k = 0; k < N; ++k) {
        if (gather.T(k, static_cast<int>(j)) != 0) column.entries.push_back({k, gather.T(k, static_cast<int>(j))});
      }
      ++covered_[column.block];
      columns_.push_back(std::move(column));
    }
  }

  // x_local = T q[dofs] + offset + lambda offset_rate.
  Raw Local(double const* const* parameters) const {
    Raw x = offset_ + state_.lambda * offset_rate_;
    for (const Column& c : columns_) {
      const double q = parameters[c.block][c.offset];
      for (const auto& [k, t] : c.entries) x(k) += t * q;
    }
    return x;
  }

  // Writes d(residuals)/d(blocks) = dr_dx T, column by column.
  void WriteJacobians(const RowJacobian& dr_dx, double** jacobians) const {
    for (size_t b = 0; b < blocks_.size(); ++b) {
      // Every column written below unless the gather reads only some of the block's dofs.
      if (jacobians[b] == nullptr || covered_[b] == parameter_block_sizes()[b]) continue;
      std::fill(jacobians[b], jacobians[b] + num_residuals() * parameter_block_sizes()[b], 0.0);
    }
    for (const Column& c : columns_) {
      double* J = jacobians[c.block];
      if (J == nullptr) continue;
      const int width = parameter_block_sizes()[c.block];
      for (int i = 0; i < num_residuals(); ++i) {
        double sum = 0;
        for (const auto& [k, t] : c.entries) sum += dr_dx(i, k) * t;
        J[i * width + c.offset] = sum;
      }
    }
  }

 public:
  const std::vector<int>& blocks() const { return blocks_; }

 protected:
  const StepState& state_;

 private:
  struct Column {
    int block;                                    // index into blocks_
    int offset;                                   // within the block
    std::vector<std::pair<int, double>> entries;  // (raw index, T entry), nonzeros only
  };
  Raw offset_, offset_rate_;
  std::vector<int> blocks_;      // parameter blocks, in order of first use
  std::vector<int> covered_;     // per block: how many of its dofs the gather reads
  std::vector<Column> columns_;  // per gather dof
};

// Strain residuals of one element.
class ElementCost : public GatherCost<8> {
 public:
  ElementCost(const ModelElement& element, const BlockLayout& layout, const StepState& state)
      : GatherCost(element.gather, layout, state, element.element.num_strain_residuals()), element_(element.element) {}

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const Vector8 e = Local(parameters);
    if (jacobians == nullptr) {
      element_.StrainResiduals(e, residuals);
    } else {
      RowJacobian J(num_residuals(), 8);
      element_.StrainResidualsJacobian(e, residuals, J.data());
      WriteJacobians(J, jacobians);
    }
    for (int i = 0; i < num_residuals(); ++i) {
      if (!std::isfinite(residuals[i])) return false;
    }
    return true;
  }

 private:
  const BeamElement& element_;
};

// The loads on one node as r = sqrt(2 (C + V)), V = -lambda [Q.(x - x_start) + M (phi - phi_start)].
class NodeLoadCost : public GatherCost<4> {
 public:
  NodeLoadCost(const Gather& gather, const Eigen::Vector4d& Q, double moment, double length_scale,
               const BlockLayout& layout, const StepState& state)
      : GatherCost(gather, layout, state, 1), Q_(Q), moment_(moment), length_scale_(length_scale) {}

  // A new step: V is measured from x_start, and C bounds -V over any displacement of the
  // node by up to two structure lengths and any turn of its slope up to pi, with a factor 2
  // to spare (|Q.dx| <= |Q| 2L, |M turn| <= |M| pi): C + V stays positive wherever the step
  // can go, and a trial point beyond that is rejected (Evaluate returns false). The 1e-300
  // keeps the root defined for a node whose loads vanish at lambda = 0.
  void StartStep(const Eigen::Vector4d& x_start, double lambda) {
    x_start_ = x_start;
    C_ = 4 * std::abs(lambda) *
             (Q_.head<2>().norm() * length_scale_ + Q_.tail<2>().norm() * 2 + std::abs(moment_) * kPi) +
         1e-300;
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const Eigen::Vector4d x = Local(parameters);
    const Eigen::Vector2d s = x.tail<2>(), s0 = x_start_.tail<2>();
    const double lambda = state_.lambda;
    const double turn = TurnAngle(s0, s);
    const double V = -lambda * (Q_.dot(x - x_start_) + moment_ * turn);
    if (!(C_ + V > 0)) return false;  // outside the region where the square root exists
    residuals[0] = std::sqrt(2 * (C_ + V));
    if (jacobians != nullptr) {
      Eigen::Vector4d dV = -lambda * Q_;
      dV.tail<2>() -= lambda * moment_ * Eigen::Vector2d(-s.y(), s.x()) / s.squaredNorm();
      const RowJacobian dr = dV.transpose() / residuals[0];
      WriteJacobians(dr, jacobians);
    }
    return true;
  }

 private:
  Eigen::Vector4d Q_;
  double moment_;
  double length_scale_;
  Eigen::Vector4d x_start_ = Eigen::Vector4d::Zero();
  double C_ = 0;
};

// Equilibrium form: R and K assembled once per evaluation point by the callback (each
// element kernel runs once, however many residual blocks read its output); each node's
// residual block copies its rows of R and K.
class AssembleAtEvaluationPoint : public ceres::EvaluationCallback {
 public:
  AssembleAtEvaluationPoint(const ForceAssembler& system, const Eigen::VectorXd& q, const StepState& state)
      : system_(system), q_(q), state_(state) {}

  void PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) override {
    if (!new_evaluation_point && (have_tangent_ || !evaluate_jacobians)) return;
    system_.Evaluate(q_, state_.lambda, &R_, evaluate_jacobians ? &K_ : nullptr);
    have_tangent_ = evaluate_jacobians;
  }

  const Eigen::VectorXd& R() const { return R_; }
  const SparseMatrix& K() const { return K_; }

 private:
  const ForceAssembler& system_;
  const Eigen::VectorXd& q_;
  const StepState& state_;
  Eigen::VectorXd R_;
  SparseMatrix K_;
  bool have_tangent_ = false;
};

class NodeEquilibriumCost : public ceres::CostFunction {
 public:
  // Rows: the dofs of parameter block `block`; columns: every block coupled to it in K.
  NodeEquilibriumCost(int block, const BlockLayout& layout, const SparseMatrix& pattern,
                      const AssembleAtEvaluationPoint& assembled)
      : first_(layout.block_start[block]), assembled_(assembled) {
    const int rows = layout.block_size[block];
    set_num_residuals(rows);
    // K is symmetric in pattern: the columns coupled to these rows are the rows of these columns.
    for (int r = 0; r < rows; ++r) {
      for (SparseMatrix::InnerIterator it(pattern, first_ + r); it; ++it) {
        const int b = layout.block_of_dof[it.row()];
        if (std::find(blocks_.begin(), blocks_.end(), b) == blocks_.end()) blocks_.push_back(b);
      }
    }
    std::sort(blocks_.begin(), blocks_.end());
    for (int b : blocks_) mutable_parameter_block_sizes()->push_back(layout.block_size[b]);
    // Each (row, column) of the Jacobian and where K keeps it: K is read column by column.
    for (size_t k = 0; k < blocks_.size(); ++k) {
      const int width = layout.block_size[blocks_[k]];
      for (int c = 0; c < width; ++c) {
        const int column = layout.block_start[blocks_[k]] + c;
        for (SparseMatrix::InnerIterator it(pattern, column); it; ++it) {
          if (it.row() < first_ || it.row() >= first_ + rows) continue;
          entries_.push_back({static_cast<int>(k), static_cast<int>((it.row() - first_) * width + c),
                              static_cast<int>(&it.value() - pattern.valuePtr())});
        }
      }
    }
  }

  const std::vector<int>& blocks() const { return blocks_; }

  bool Evaluate(double const* const*, double* residuals, double** jacobians) const override {
    for (int r = 0; r < num_residuals(); ++r) residuals[r] = assembled_.R()(first_ + r);
    if (jacobians == nullptr) return true;
    for (size_t k = 0; k < blocks_.size(); ++k) {
      if (jacobians[k] != nullptr) {
        std::fill(jacobians[k], jacobians[k] + num_residuals() * parameter_block_sizes()[k], 0.0);
      }
    }
    const double* values = assembled_.K().valuePtr();
    for (const Entry& e : entries_) {
      if (jacobians[e.block] != nullptr) jacobians[e.block][e.offset] = values[e.value];
    }
    return true;
  }

 private:
  struct Entry {
    int block, offset, value;
  };
  int first_;
  const AssembleAtEvaluationPoint& assembled_;
  std::vector<int> blocks_;
  std::vector<Entry> entries_;
};

ceres::LinearSolverType LinearSolverOf(CeresOptions::LinearSolver solver) {
  switch (solver) {
    case CeresOptions::LinearSolver::kSparseNormalCholesky: return ceres::SPARSE_NORMAL_CHOLESKY;
    case CeresOptions::LinearSolver::kDenseQr: return ceres::DENSE_QR;
    case CeresOptions::LinearSolver::kDenseNormalCholesky: return ceres::DENSE_NORMAL_CHOLESKY;
    case CeresOptions::LinearSolver::kCgnr: return ceres::CGNR;
  }
  return ceres::SPARSE_NORMAL_CHOLESKY;
}

// Hands each Ceres iteration to a function; a StopRun it throws aborts the solve (exceptions
// must not cross Ceres) and is kept to be thrown again once Ceres has returned.
class IterationForwarder : public ceres::IterationCallback {
 public:
  explicit IterationForwarder(std::function<void(const ceres::IterationSummary&)> forward)
      : forward_(std::move(forward)) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    try {
      forward_(summary);
    } catch (const StopRun& stop) {
      stop_ = stop;
      return ceres::SOLVER_ABORT;
    }
    return ceres::SOLVER_CONTINUE;
  }
  // Throws the StopRun caught during the last solve, if any.
  void Rethrow() {
    if (!stop_) return;
    const StopRun stop = *stop_;
    stop_.reset();
    throw stop;
  }

 private:
  std::function<void(const ceres::IterationSummary&)> forward_;
  std::optional<StopRun> stop_;
};

class CeresStepSolver : public StepSolver {
 public:
  CeresStepSolver(const Model& model, const StaticOptions& options)
      : model_(model),
        options_(options),
        system_(model),
        layout_(MakeLayout(model)),
        q_(model.ReferenceDofs()),
        reference_(model.ReferenceDofs()) {
    problem_options_.cost_function_ownership = ceres::TAKE_OWNERSHIP;
    const bool equilibrium = options.ceres.form == CeresOptions::Form::kEquilibrium;
    if (equilibrium) {
      assembled_ = std::make_unique<AssembleAtEvaluationPoint>(system_, q_, state_);
      problem_options_.evaluation_callback = assembled_.get();
    }
    problem_ = std::make_unique<ceres::Problem>(problem_options_);
    for (size_t b = 0; b < layout_.block_start.size(); ++b) {
      problem_->AddParameterBlock(q_.data() + layout_.block_start[b], layout_.block_size[b]);
    }
    ConfigureSolver(options);
    solver_options_.callbacks.push_back(&forwarder_);
    if (equilibrium) {
      for (size_t b = 0; b < layout_.block_start.size(); ++b) {
        auto* cost = new NodeEquilibriumCost(static_cast<int>(b), layout_, system_.pattern(), *assembled_);
        std::vector<double*> blocks;
        for (int k : cost->blocks()) blocks.push_back(q_.data() + layout_.block_start[k]);
        problem_->AddResidualBlock(cost, nullptr, blocks);
      }
      return;
    }
    for (const ModelElement& element : model.elements()) {
      AddResidual(new ElementCost(element, layout_, state_));
    }
    // Loads grouped by node: forces and moments, and the distributed loads' nodal vector.
    std::map<int, std::pair<Eigen::Vector4d, double>> node_loads;
    if (const std::string follower = model.FirstFollowerLoad(); !follower.empty()) {
      throw InputError(follower,
                       "a follower load has no potential, so the ceres solver "
                       "(which minimizes the total potential energy) cannot take "
                       "it; use \"solver\": \"newton\"");
    }
    for (const NodalLoad& load : model.nodal_loads()) {
      auto& [Q, moment] = node_loads.try_emplace(load.node_raw, Eigen::Vector4d::Zero(), 0.0).first->second;
      if (load.type == LoadSpec::Type::kForce) Q.head<2>() += load.value;
      if (load.type == LoadSpec::Type::kMoment) moment += load.moment;
    }
    const Eigen::VectorXd& distributed = model.distributed_load();
    for (int v = 0; v < distributed.size(); ++v) {
      if (distributed(v) == 0) continue;
      auto& entry = node_loads.try_emplace(v - v % 4, Eigen::Vector4d::Zero(), 0.0).first->second;
      entry.first(v % 4) += distributed(v);
    }
    for (const auto& [node_raw, load] : node_loads) {
      gathers_.push_back(
          std::make_unique<Gather>(model.MakeGather({node_raw, node_raw + 1, node_raw + 2, node_raw + 3})));
      if (gathers_.back()->dofs.empty()) continue;  // a fully supported node does no work
      node_costs_.push_back(
          new NodeLoadCost(*gathers_.back(), load.first, load.second, model.length_scale(), layout_, state_));
      node_raw_.push_back(node_raw);
      AddResidual(node_costs_.back());
    }
  }

  const char* name() const override { return "ceres"; }

  Result Solve(double lambda, Eigen::VectorXd* q) override {
    Result result;
    state_.lambda = lambda;
    q_ = *q;
    const Eigen::VectorXd x = model_.Expand(q_, lambda);
    for (size_t n = 0; n < node_costs_.size(); ++n) {
      node_costs_[n]->StartStep(x.segment<4>(node_raw_[n]), lambda);
    }
    Eigen::VectorXd R;
    // Energy form: the gradient is R itself, in force units, judged against the forces of
    // the last converged state or the loads at lambda (the unstressed reference's), not the
    // start's: the secant predictor's start can be stretched, its forces 1e4 times the
    // answer's (S2), and that scale stopped Ceres 2e-6 short. Equilibrium form: K R, which
    // has no natural scale, so only the step and cost tolerances stop it.
    const double scale = std::max(converged_scale_, system_.Evaluate(reference_, lambda, &R, nullptr));
    solver_options_.gradient_tolerance =
        options_.ceres.form == CeresOptions::Form::kEnergy ? options_.tolerance * scale : 0.0;
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options_, problem_.get(), &summary);
    forwarder_.Rethrow();
    // Ceres evaluates the energy form's residuals element by element: counted here, once.
    if (options_.ceres.form == CeresOptions::Form::kEnergy) {
      kernel_counters::Add(kernel_counters::kStrainResiduals,
                           static_cast<long>(summary.num_residual_evaluations + summary.num_jacobian_evaluations) *
                               static_cast<long>(model_.elements().size()));
    }
    result.iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
    *q = q_;
    result.force_scale = system_.Evaluate(q_, lambda, &R, nullptr);
    if (summary.termination_type == ceres::CONVERGENCE) converged_scale_ = result.force_scale;
    result.residual_norm = R.lpNorm<Eigen::Infinity>();
    if (!std::isfinite(result.residual_norm)) {
      result.status = SolveStatus::kNonFinite;
      result.message = "the residual is not finite";
    } else if (summary.termination_type == ceres::CONVERGENCE) {
      result.status = SolveStatus::kConverged;
    } else {
      result.status = SolveStatus::kNotConverged;
      result.message = "Ceres: " + summary.message;
    }
    return result;
  }

 private:
  void ConfigureSolver(const StaticOptions& options) {
    solver_options_.linear_solver_type = LinearSolverOf(options.ceres.linear_solver);
    solver_options_.trust_region_strategy_type =
        options.ceres.trust_region == CeresOptions::TrustRegion::kDogleg ? ceres::DOGLEG : ceres::LEVENBERG_MARQUARDT;
    solver_options_.max_num_iterations = kIterationsPerNewton * options.max_iterations;
    solver_options_.parameter_tolerance = options.tolerance;
    solver_options_.function_tolerance = 1e-16;
    solver_options_.logging_type = ceres::SILENT;
    solver_options_.num_threads = 1;
    // Start as Gauss-Newton (the largest radius Ceres allows: LM's damping 1/radius on the
    // Jacobi-scaled J^T J is 1e-16) instead of Ceres' 1e4, whose damping 1e-4 dwarfs the
    // bending modes of the scaled J^T J (~EI/(EA L^2) ~ 1e-7 at EA L^2/EI = 1e7): every step
    // became a gradient step, and LM's radius grows only ~1 % an iteration at a relative
    // decrease near 0.5. S2 (k = 1, 8 steps) failed its second step three times at 1000
    // iterations and took 50 steps, 4027 iterations; now 8 steps, 211 (docs/static-solver.md).
    // A first step that overshoots costs ~9 rejections more: each divides the radius by a
    // factor that doubles (2, 4, 8, ...). Dogleg's radius bounds the step itself, and it
    // took more iterations from 1e16 (S1: 89, 153, 445 at EA L^2/EI = 1e3, 1e5, 1e7 against
    // 52, 122, 426), so it keeps Ceres' start.
    if (solver_options_.trust_region_strategy_type == ceres::LEVENBERG_MARQUARDT) {
      solver_options_.initial_trust_region_radius = solver_options_.max_trust_region_radius;
    }
  }

  // Ceres' budget per step, in units of the options' Newton iterations: LM needs ~500
  // iterations at EA L^2/EI = 1e9 where Newton needs 8 (docs/static-solver.md).
  static constexpr int kIterationsPerNewton = 20;

  template <int N>
  void AddResidual(GatherCost<N>* cost) {
    std::vector<double*> blocks;
    for (int b : cost->blocks()) blocks.push_back(q_.data() + layout_.block_start[b]);
    problem_->AddResidualBlock(cost, nullptr, blocks);
  }

  const Model& model_;
  const StaticOptions options_;
  ForceAssembler system_;
  BlockLayout layout_;
  Eigen::VectorXd q_;  // parameter block storage
  const Eigen::VectorXd reference_;
  StepState state_;
  std::unique_ptr<AssembleAtEvaluationPoint> assembled_;  // equilibrium form only
  ceres::Problem::Options problem_options_;
  std::unique_ptr<ceres::Problem> problem_;
  std::vector<std::unique_ptr<Gather>> gathers_;
  std::vector<NodeLoadCost*> node_costs_;  // owned by problem_
  std::vector<int> node_raw_;
  double converged_scale_ = 0;  // force scale of the last converged state
  ceres::Solver::Options solver_options_;
  IterationForwarder forwarder_{[this](const ceres::IterationSummary& s) {
    if (s.iteration > 0) Report(state_.lambda, s.iteration, s.gradient_max_norm);
  }};
};

}  // namespace

std::unique_ptr<StepSolver> MakeCeresStepSolver(const Model& model, const StaticOptions& options) {
  return std::make_unique<CeresStepSolver>(model, options);
}

}  // namespace ancf
