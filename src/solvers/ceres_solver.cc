#include "solvers/ceres_solver.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "assembly/static_system.h"
#include "common/input_error.h"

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

// A residual block that reads the raw coordinates of one Gather.
class GatherCost : public ceres::CostFunction {
 protected:
  GatherCost(const Gather& gather, const BlockLayout& layout, const StepState& state, int residuals)
      : gather_(gather), state_(state) {
    set_num_residuals(residuals);
    for (int dof : gather.dofs) {
      const int block = layout.block_of_dof[dof];
      if (blocks_.empty() || blocks_.back() != block) {
        blocks_.push_back(block);
        mutable_parameter_block_sizes()->push_back(layout.block_size[block]);
      }
      column_.push_back({static_cast<int>(blocks_.size()) - 1, layout.offset_of_dof[dof]});
    }
  }

  // x_local = T q[dofs] + offset + lambda offset_rate.
  Eigen::VectorXd Local(double const* const* parameters) const {
    Eigen::VectorXd x = gather_.offset + state_.lambda * gather_.offset_rate;
    for (size_t j = 0; j < column_.size(); ++j) {
      x += gather_.T.col(j) * parameters[column_[j].first][column_[j].second];
    }
    return x;
  }

  // Writes d(residuals)/d(blocks) from d(residuals)/d(x_local) (row-major rows x raw).
  void WriteJacobians(const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& dr_dx,
                      double** jacobians) const {
    const Eigen::MatrixXd dr_dq = dr_dx * gather_.T;
    for (size_t b = 0; b < blocks_.size(); ++b) {
      if (jacobians[b] == nullptr) continue;
      std::fill(jacobians[b], jacobians[b] + num_residuals() * parameter_block_sizes()[b], 0.0);
    }
    for (size_t j = 0; j < column_.size(); ++j) {
      double* J = jacobians[column_[j].first];
      if (J == nullptr) continue;
      const int width = parameter_block_sizes()[column_[j].first];
      for (int i = 0; i < num_residuals(); ++i) J[i * width + column_[j].second] = dr_dq(i, j);
    }
  }

 public:
  const std::vector<int>& blocks() const { return blocks_; }

 protected:
  const Gather& gather_;
  const StepState& state_;
  std::vector<int> blocks_;                   // parameter blocks, in order of first use
  std::vector<std::pair<int, int>> column_;   // per gather dof: (index into blocks_, offset)
};

// Strain residuals of one element.
class ElementCost : public GatherCost {
 public:
  ElementCost(const ModelElement& element, const BlockLayout& layout, const StepState& state)
      : GatherCost(element.gather, layout, state, element.element.num_strain_residuals()),
        element_(element.element) {}

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const Vector8 e = Local(parameters);
    if (jacobians == nullptr) {
      element_.StrainResiduals(e, residuals);
    } else {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J(num_residuals(), 8);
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
class NodeLoadCost : public GatherCost {
 public:
  NodeLoadCost(const Gather& gather, const Eigen::Vector4d& Q, double moment, double length_scale,
               const BlockLayout& layout, const StepState& state)
      : GatherCost(gather, layout, state, 1), Q_(Q), moment_(moment), length_scale_(length_scale) {}

  // A new step: V is measured from x_start, and C bounds -V over any displacement of the
  // node by up to two structure lengths and any turn of its slope up to pi.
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
    const double turn = std::atan2(s0.x() * s.y() - s0.y() * s.x(), s0.dot(s));
    const double V = -lambda * (Q_.dot(x - x_start_) + moment_ * turn);
    if (!(C_ + V > 0)) return false;  // outside the region where the square root exists
    residuals[0] = std::sqrt(2 * (C_ + V));
    if (jacobians != nullptr) {
      Eigen::Vector4d dV = -lambda * Q_;
      dV.tail<2>() -= lambda * moment_ * Eigen::Vector2d(-s.y(), s.x()) / s.squaredNorm();
      const Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor> dr = dV.transpose() / residuals[0];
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

class CeresStepSolver : public StepSolver {
 public:
  CeresStepSolver(const Model& model, const StaticOptions& options)
      : model_(model), options_(options), system_(model), layout_(MakeLayout(model)),
        q_(model.ReferenceDofs()) {
    problem_options_.cost_function_ownership = ceres::TAKE_OWNERSHIP;
    problem_ = std::make_unique<ceres::Problem>(problem_options_);
    for (size_t b = 0; b < layout_.block_start.size(); ++b) {
      problem_->AddParameterBlock(q_.data() + layout_.block_start[b], layout_.block_size[b]);
    }
    for (const ModelElement& element : model.elements()) {
      AddResidual(new ElementCost(element, layout_, state_));
    }
    // Loads grouped by node: forces and moments, and the distributed loads' nodal vector.
    std::map<int, std::pair<Eigen::Vector4d, double>> node_loads;
    for (const NodalLoad& load : model.nodal_loads()) {
      if (load.type == LoadSpec::Type::kFollower) {
        throw InputError(load.path, "a follower load has no potential, so the ceres solver "
                                    "(which minimizes the total potential energy) cannot take "
                                    "it; use \"solver\": \"newton\"");
      }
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
      gathers_.push_back(std::make_unique<Gather>(
          model.MakeGather({node_raw, node_raw + 1, node_raw + 2, node_raw + 3})));
      if (gathers_.back()->dofs.empty()) continue;  // a fully supported node does no work
      node_costs_.push_back(new NodeLoadCost(*gathers_.back(), load.first, load.second,
                                             model.length_scale(), layout_, state_));
      node_raw_.push_back(node_raw);
      AddResidual(node_costs_.back());
    }

    solver_options_.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    solver_options_.max_num_iterations = 20 * options.max_iterations;
    solver_options_.parameter_tolerance = options.tolerance;
    solver_options_.function_tolerance = 1e-16;
    solver_options_.logging_type = ceres::SILENT;
    solver_options_.num_threads = 1;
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
    const double start_scale = system_.Evaluate(q_, lambda, &R, nullptr);
    solver_options_.gradient_tolerance = options_.tolerance * start_scale;
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options_, problem_.get(), &summary);
    result.iterations = static_cast<int>(summary.iterations.size()) - 1;
    *q = q_;
    result.force_scale = system_.Evaluate(q_, lambda, &R, nullptr);
    result.residual_norm = R.lpNorm<Eigen::Infinity>();
    if (!std::isfinite(result.residual_norm)) {
      result.status = StaticSummary::Status::kNonFinite;
      result.message = "the residual is not finite";
    } else if (summary.termination_type == ceres::CONVERGENCE) {
      result.status = StaticSummary::Status::kConverged;
    } else {
      result.status = StaticSummary::Status::kNotConverged;
      result.message = "Ceres: " + summary.message;
    }
    return result;
  }

 private:
  void AddResidual(GatherCost* cost) {
    std::vector<double*> blocks;
    for (int b : cost->blocks()) blocks.push_back(q_.data() + layout_.block_start[b]);
    problem_->AddResidualBlock(cost, nullptr, blocks);
  }

  const Model& model_;
  const StaticOptions options_;
  StaticSystem system_;
  BlockLayout layout_;
  Eigen::VectorXd q_;  // parameter block storage
  StepState state_;
  ceres::Problem::Options problem_options_;
  std::unique_ptr<ceres::Problem> problem_;
  std::vector<std::unique_ptr<Gather>> gathers_;
  std::vector<NodeLoadCost*> node_costs_;  // owned by problem_
  std::vector<int> node_raw_;
  ceres::Solver::Options solver_options_;
};

}  // namespace

std::unique_ptr<StepSolver> MakeCeresStepSolver(const Model& model, const StaticOptions& options) {
  return std::make_unique<CeresStepSolver>(model, options);
}

}  // namespace ancf
