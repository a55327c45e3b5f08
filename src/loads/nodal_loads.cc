#include "loads/nodal_loads.h"

#include <ancf/element/beam_element.h>
#include <ancf/input_error.h>

#include "common/check.h"

namespace ancf {

void NodalLoadForce(LoadSpec::Type type, const Eigen::Vector2d& value, double moment, const Eigen::Vector4d& node,
                    Eigen::Vector4d* Q, Eigen::Matrix4d* Q_D_x) {
  ANCF_CHECK(Q != nullptr && Q_D_x != nullptr);
  Q->setZero();
  Q_D_x->setZero();
  const Eigen::Vector2d s = node.tail<2>();
  switch (type) {
    case LoadSpec::Type::kForce: Q->head<2>() = value; break;
    case LoadSpec::Type::kMoment: {
      Eigen::Vector2d Qs;
      Eigen::Matrix2d Qs_D_s;
      PointMomentForce(s, moment, &Qs, &Qs_D_s);
      Q->tail<2>() = Qs;
      Q_D_x->bottomRightCorner<2, 2>() = Qs_D_s;
      break;
    }
    case LoadSpec::Type::kFollower: {
      const double norm = s.norm();
      const Eigen::Vector2d t = s / norm;
      Eigen::Matrix2d rotate;  // f_t I + f_n k x
      rotate << value.x(), -value.y(), value.y(), value.x();
      Q->head<2>() = rotate * t;
      // dt/ds = (I - t t^T) / |s|
      Q_D_x->topRightCorner<2, 2>() = rotate * (Eigen::Matrix2d::Identity() - t * t.transpose()) / norm;
      break;
    }
    default: ANCF_CHECK(false && "not a nodal load");
  }
}

}  // namespace ancf
