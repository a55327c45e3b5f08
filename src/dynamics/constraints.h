#pragma once

// The constraints that elimination cannot take (model.h): joints with points (revolute,
// rigid and prismatic, between beam nodes, rigid bodies and the ground; nonlinear in a
// body's angle) and drives (a body coordinate prescribed in time). They are enforced with
// Lagrange multipliers,
//
//     M q'' + F(q, q', t) + G(q)^T lambda = 0,    g(q, t) = 0,    G = dg/dq,
//
// and evaluated exactly: each constraint is a function of a few raw coordinates (at most 8),
// differentiated twice by nested forward-mode automatic differentiation, so G, the
// multipliers' tangent sum_k lambda_k d2g_k/dq2 and the acceleration-level term d2g/dq2(v, v)
// are exact. Time enters only through drives, additively: g = c - c_ref - f(t), so
// dg/dt = -f'(t), d2g/dt2 = -f''(t) and G does not depend on t.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <ancf/model/model.h>

namespace ancf {

class ConstraintSet {
 public:
  explicit ConstraintSet(const Model& model);

  int num_rows() const { return num_rows_; }
  bool empty() const { return num_rows_ == 0; }
  // The scene path of the constraint that row k belongs to ("joints[2]", "drives[0]").
  const std::string& RowPath(int k) const;
  // The first constraint's path, for solvers that refuse multipliers.
  std::string FirstPath() const { return items_.empty() ? "" : items_.front().path; }

  // g(q, t); unless null, G = dg/dq (num_rows x num_dofs, a fixed pattern), and H +=
  // sum_k mu_k d2g_k/dq2 as (row, col, value) triplets in dof indices.
  void Evaluate(const Eigen::VectorXd& q, double t, Eigen::VectorXd* g,
                Eigen::SparseMatrix<double, Eigen::RowMajor, int>* G) const;
  void AddMultiplierHessian(const Eigen::VectorXd& q, const Eigen::VectorXd& mu,
                            std::vector<Eigen::Triplet<double>>* H) const;
  // dg/dt, and the right side of the acceleration-level equation G q'' = gamma:
  // gamma = -(d2g/dq2 (v, v) + d2g/dt2).
  Eigen::VectorXd TimeDerivative(double t) const;
  Eigen::VectorXd AccelerationRightSide(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double t) const;
  // Every (dof, dof) pair any multiplier Hessian can touch, so a caller can fix a pattern.
  void AddHessianPattern(std::vector<Eigen::Triplet<double>>* H) const;

 private:
  struct Item;
  template <typename T>
  static void Local(const Item& item, const T* y, T* g);
  // Value, gradient (rows x size) and, unless null, Hessians (rows of size x size) of one item.
  void EvaluateItem(const Item& item, const Eigen::VectorXd& q, Eigen::VectorXd* g, Eigen::MatrixXd* J,
                    std::vector<Eigen::MatrixXd>* H) const;

  struct Item {
    enum class Type { kRevolute, kRigid, kPrismatic, kDrive } type;
    // The local coordinate layout: point a's raw coordinates (2 for a node position, 4 for a
    // node with its slope, 3 for a body, 0 for the ground), then point b's.
    int size_a = 0, size_b = 0;
    Eigen::Vector2d point_a = Eigen::Vector2d::Zero(), point_b = Eigen::Vector2d::Zero();  // body frame or ground
    Eigen::Vector2d direction = Eigen::Vector2d::UnitX();  // rigid: slope in b's frame; prismatic: normal in b's frame
    double reference = 0;   // prismatic between bodies: reference angle a - b; drive: c_ref
    TimeFunction function;  // drive
    int rows = 0, first_row = 0;
    Gather gather;
    std::string path;
  };
  std::vector<Item> items_;
  std::vector<int> row_item_;
  int num_rows_ = 0;
  int num_dofs_ = 0;
  int G_nonzeros_ = 0;
};

}  // namespace ancf
