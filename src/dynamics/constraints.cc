#include "dynamics/constraints.h"

#include <ceres/jet.h>

#include <ancf/input_error.h>

#include "common/check.h"
#include "common/planar.h"

namespace ancf {
namespace {

constexpr int kMaxLocal = 8;
using Jet1 = ceres::Jet<double, kMaxLocal>;
using Jet2 = ceres::Jet<Jet1, kMaxLocal>;

// A constant as a scalar of type T (nested Jets take no plain doubles in arithmetic).
template <typename T>
struct Lift {
  static T Of(double x) { return T(x); }
};
template <typename T, int N>
struct Lift<ceres::Jet<T, N>> {
  static ceres::Jet<T, N> Of(double x) { return ceres::Jet<T, N>(Lift<T>::Of(x)); }
};

}  // namespace

template <typename T>
void ConstraintSet::Local(const Item& item, const T* y, T* g) {
  using std::cos;
  using std::sin;
  const auto K = [](double x) { return Lift<T>::Of(x); };
  // Global position of a point from its local coordinates (a body rotates its point).
  auto position = [&K](int size, const T* c, const Eigen::Vector2d& p, T* P) {
    if (size == 0) {
      P[0] = K(p.x());
      P[1] = K(p.y());
    } else if (size == 3) {
      P[0] = c[0] + cos(c[2]) * K(p.x()) - sin(c[2]) * K(p.y());
      P[1] = c[1] + sin(c[2]) * K(p.x()) + cos(c[2]) * K(p.y());
    } else {
      P[0] = c[0];
      P[1] = c[1];
    }
  };
  const T* ya = y;
  const T* yb = y + item.size_a;
  const T angle_b = item.size_b == 3 ? yb[2] : K(0);
  T Pa[2], Pb[2];
  switch (item.type) {
    case Item::Type::kRevolute:
    case Item::Type::kRigid: {
      position(item.size_a, ya, item.point_a, Pa);
      position(item.size_b, yb, item.point_b, Pb);
      g[0] = Pa[0] - Pb[0];
      g[1] = Pa[1] - Pb[1];
      if (item.type == Item::Type::kRigid) {
        // The node's slope stays along b's rotated reference direction: s x d = 0.
        const T dx = cos(angle_b) * K(item.direction.x()) - sin(angle_b) * K(item.direction.y());
        const T dy = sin(angle_b) * K(item.direction.x()) + cos(angle_b) * K(item.direction.y());
        g[2] = ya[2] * dy - ya[3] * dx;
      }
      break;
    }
    case Item::Type::kPrismatic: {
      position(item.size_a, ya, item.point_a, Pa);
      position(item.size_b, yb, item.point_b, Pb);
      const T nx = cos(angle_b) * K(item.direction.x()) - sin(angle_b) * K(item.direction.y());
      const T ny = sin(angle_b) * K(item.direction.x()) + cos(angle_b) * K(item.direction.y());
      g[0] = nx * (Pa[0] - Pb[0]) + ny * (Pa[1] - Pb[1]);
      if (item.size_a == 3) g[1] = ya[2] - angle_b - K(item.reference);
      break;
    }
    case Item::Type::kDrive: g[0] = y[0] - K(item.reference); break;
  }
}

ConstraintSet::ConstraintSet(const Model& model) : num_dofs_(model.num_dofs()) {
  auto raw_of = [&](const PointRef& p, bool with_slope, std::vector<int>* raw) {
    switch (p.kind) {
      case PointRef::Kind::kNode:
        for (int c = 0; c < (with_slope ? 4 : 2); ++c) raw->push_back(model.RawIndex(p.node, c));
        return with_slope ? 4 : 2;
      case PointRef::Kind::kBody:
        for (int c = 0; c < 3; ++c) raw->push_back(model.BodyRawIndex(p.body, c));
        return 3;
      case PointRef::Kind::kGround: break;
    }
    return 0;
  };
  auto angle_of = [&](const PointRef& p) {
    return p.kind == PointRef::Kind::kBody ? model.bodies()[p.body].angle : 0.0;
  };
  for (const PointJointSpec& joint : model.point_joints()) {
    Item item;
    item.path = joint.path;
    std::vector<int> raw;
    const bool rigid = joint.type == PointJointSpec::Type::kRigid;
    item.size_a = raw_of(joint.a, rigid, &raw);
    item.size_b = raw_of(joint.b, false, &raw);
    item.point_a = joint.a.point;
    item.point_b = joint.b.point;
    switch (joint.type) {
      case PointJointSpec::Type::kRevolute:
        item.type = Item::Type::kRevolute;
        item.rows = 2;
        break;
      case PointJointSpec::Type::kRigid:
        item.type = Item::Type::kRigid;
        item.rows = 3;
        item.direction = Rotate(-angle_of(joint.b),
                                model.reference().segment<2>(model.RawIndex(joint.a.node, kSlopeX)).normalized());
        break;
      case PointJointSpec::Type::kPrismatic:
        item.type = Item::Type::kPrismatic;
        item.rows = item.size_a == 3 ? 2 : 1;
        item.direction = Rotate(-angle_of(joint.b), Eigen::Vector2d(-joint.axis.y(), joint.axis.x()));
        item.reference = angle_of(joint.a) - angle_of(joint.b);
        break;
    }
    item.gather = model.MakeGather(raw);
    items_.push_back(std::move(item));
  }
  for (const DriveSpec& drive : model.drives()) {
    Item item;
    item.type = Item::Type::kDrive;
    item.path = drive.path;
    item.size_a = 1;
    item.rows = 1;
    const int v = model.BodyRawIndex(drive.body, drive.coordinate);
    item.reference = model.reference()(v);
    item.function = drive.function;
    item.gather = model.MakeGather({v});
    items_.push_back(std::move(item));
  }
  for (size_t k = 0; k < items_.size(); ++k) {
    Item& item = items_[k];
    ANCF_CHECK(item.size_a + item.size_b <= kMaxLocal);
    item.first_row = num_rows_;
    num_rows_ += item.rows;
    G_nonzeros_ += item.rows * static_cast<int>(item.gather.dofs.size());
    row_item_.insert(row_item_.end(), item.rows, static_cast<int>(k));
  }
}

const std::string& ConstraintSet::RowPath(int k) const {
  return items_[row_item_[k]].path;
}

void ConstraintSet::EvaluateItem(const Item& item, const Eigen::VectorXd& q, Eigen::VectorXd* g, Eigen::MatrixXd* J,
                                 std::vector<Eigen::MatrixXd>* H) const {
  const Gather& gather = item.gather;
  const int n = item.size_a + item.size_b;
  Eigen::VectorXd y = gather.offset + gather.offset_rate;  // load factor 1, as dynamics runs
  for (size_t j = 0; j < gather.dofs.size(); ++j) y += gather.T.col(j) * q(gather.dofs[j]);
  g->resize(item.rows);
  J->setZero(item.rows, n);
  if (H == nullptr) {
    Jet1 yy[kMaxLocal], gg[3];
    for (int i = 0; i < n; ++i) yy[i] = Jet1(y(i), i);
    Local(item, yy, gg);
    for (int r = 0; r < item.rows; ++r) {
      (*g)(r) = gg[r].a;
      for (int i = 0; i < n; ++i) (*J)(r, i) = gg[r].v[i];
    }
    return;
  }
  Jet2 yy[kMaxLocal], gg[3];
  for (int i = 0; i < n; ++i) yy[i] = Jet2(Jet1(y(i), i), i);
  Local(item, yy, gg);
  H->assign(item.rows, Eigen::MatrixXd::Zero(n, n));
  for (int r = 0; r < item.rows; ++r) {
    (*g)(r) = gg[r].a.a;
    for (int i = 0; i < n; ++i) {
      (*J)(r, i) = gg[r].a.v[i];
      for (int j = 0; j < n; ++j) (*H)[r](i, j) = gg[r].v[i].v[j];
    }
  }
}

void ConstraintSet::Evaluate(const Eigen::VectorXd& q, double t, Eigen::VectorXd* g,
                             Eigen::SparseMatrix<double, Eigen::RowMajor, int>* G) const {
  g->setZero(num_rows_);
  // Row r of G holds exactly its item's dofs, ascending, and the items' rows follow one
  // another: the values in row-major order are the items' Gq, row by row. The pattern is
  // set once; later calls write the values in place.
  if (G != nullptr && (G->rows() != num_rows_ || G->cols() != num_dofs_ || G->nonZeros() != G_nonzeros_)) {
    std::vector<Eigen::Triplet<double>> pattern;
    for (const Item& item : items_) {
      for (int r = 0; r < item.rows; ++r) {
        for (int dof : item.gather.dofs) pattern.emplace_back(item.first_row + r, dof, 0.0);
      }
    }
    G->resize(num_rows_, num_dofs_);
    G->setFromTriplets(pattern.begin(), pattern.end());
    ANCF_CHECK(G->nonZeros() == G_nonzeros_);
  }
  double* values = G != nullptr ? G->valuePtr() : nullptr;
  Eigen::VectorXd gi;
  Eigen::MatrixXd Ji;
  for (const Item& item : items_) {
    EvaluateItem(item, q, &gi, &Ji, nullptr);
    if (item.type == Item::Type::kDrive) gi(0) -= item.function(t)(0);
    g->segment(item.first_row, item.rows) = gi;
    if (G == nullptr) continue;
    const Eigen::MatrixXd Gq = Ji * item.gather.T;
    for (int r = 0; r < item.rows; ++r) {
      for (Eigen::Index j = 0; j < Gq.cols(); ++j) *values++ = Gq(r, j);
    }
  }
}

void ConstraintSet::AddMultiplierHessian(const Eigen::VectorXd& q, const Eigen::VectorXd& mu,
                                         std::vector<Eigen::Triplet<double>>* H) const {
  Eigen::VectorXd gi;
  Eigen::MatrixXd Ji;
  std::vector<Eigen::MatrixXd> Hi;
  for (const Item& item : items_) {
    if (item.type == Item::Type::kDrive) continue;  // linear
    EvaluateItem(item, q, &gi, &Ji, &Hi);
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(Ji.cols(), Ji.cols());
    for (int r = 0; r < item.rows; ++r) sum += mu(item.first_row + r) * Hi[r];
    const Eigen::MatrixXd Hq = item.gather.T.transpose() * sum * item.gather.T;
    for (int j = 0; j < Hq.cols(); ++j) {
      for (int i = 0; i < Hq.rows(); ++i) H->emplace_back(item.gather.dofs[i], item.gather.dofs[j], Hq(i, j));
    }
  }
}

void ConstraintSet::AddHessianPattern(std::vector<Eigen::Triplet<double>>* H) const {
  for (const Item& item : items_) {
    if (item.type == Item::Type::kDrive) continue;
    for (int i : item.gather.dofs) {
      for (int j : item.gather.dofs) H->emplace_back(i, j, 0.0);
    }
  }
}

Eigen::VectorXd ConstraintSet::TimeDerivative(double t) const {
  Eigen::VectorXd gt = Eigen::VectorXd::Zero(num_rows_);
  for (const Item& item : items_) {
    if (item.type == Item::Type::kDrive) gt(item.first_row) = -item.function(t)(1);
  }
  return gt;
}

Eigen::VectorXd ConstraintSet::AccelerationRightSide(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                                     double t) const {
  Eigen::VectorXd gamma = Eigen::VectorXd::Zero(num_rows_);
  Eigen::VectorXd gi;
  Eigen::MatrixXd Ji;
  std::vector<Eigen::MatrixXd> Hi;
  for (const Item& item : items_) {
    if (item.type == Item::Type::kDrive) {
      gamma(item.first_row) = item.function(t)(2);  // -(d2g/dt2) = f''
      continue;
    }
    EvaluateItem(item, q, &gi, &Ji, &Hi);
    Eigen::VectorXd vl(item.gather.dofs.size());
    for (size_t j = 0; j < item.gather.dofs.size(); ++j) vl(j) = v(item.gather.dofs[j]);
    const Eigen::VectorXd y_dot = item.gather.T * vl;
    for (int r = 0; r < item.rows; ++r) gamma(item.first_row + r) = -y_dot.dot(Hi[r] * y_dot);
  }
  return gamma;
}

}  // namespace ancf
