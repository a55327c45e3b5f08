#include "solvers/error_control.h"

#include <algorithm>
#include <cmath>

namespace ancf {

ErrorControl::ErrorControl(const DynamicOptions& options, const Eigen::VectorXd& position_scale, int order)
    : atol_q_(options.absolute_tolerance * position_scale),
      atol_v_(options.absolute_tolerance * position_scale / options.end_time),
      rtol_(options.relative_tolerance),
      exponent_(-1.0 / (order + 1)) {}

double ErrorControl::SquaredSum(const Eigen::VectorXd& error, const Eigen::VectorXd& atol, const Eigen::VectorXd& y0,
                                const Eigen::VectorXd& y1) const {
  const Eigen::VectorXd scale = atol + rtol_ * y0.cwiseAbs().cwiseMax(y1.cwiseAbs());
  return error.cwiseQuotient(scale).squaredNorm();
}

double ErrorControl::Norm(const Eigen::VectorXd& error_q, const Eigen::VectorXd& q0, const Eigen::VectorXd& q1) const {
  return std::sqrt(SquaredSum(error_q, atol_q_, q0, q1) / static_cast<double>(error_q.size()));
}

double ErrorControl::Norm(const Eigen::VectorXd& error_q, const Eigen::VectorXd& error_v, const Eigen::VectorXd& q0,
                          const Eigen::VectorXd& q1, const Eigen::VectorXd& v0, const Eigen::VectorXd& v1) const {
  const double sum = SquaredSum(error_q, atol_q_, q0, q1) + SquaredSum(error_v, atol_v_, v0, v1);
  return std::sqrt(sum / static_cast<double>(2 * error_q.size()));
}

double ErrorControl::Factor(double norm) const {
  return std::min(5.0, std::max(0.2, 0.9 * std::pow(std::max(norm, 1e-10), exponent_)));
}

}  // namespace ancf
