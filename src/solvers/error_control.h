#pragma once

// Step-size control on a local error estimate, shared by the adaptive integrators (dopri5,
// and generalized-alpha and the midpoint rule under "step_control": "error"): the estimate's
// root-mean-square norm per component against
//     absolute_tolerance * scale + relative_tolerance * max(|y_n|, |y_n+1|),
// scale the structure's size for positions (1 for slopes: Model::StepScale) and that size per
// end_time for velocities, and the next step from it, h (0.9 / norm)^(1 / (order + 1)).

#include <Eigen/Core>

#include <ancf/solvers/time_integration.h>

namespace ancf {

class ErrorControl {
 public:
  // `order`: the estimate is O(h^(order + 1)) (dopri5's embedded pair: 4; the implicit
  // schemes' estimate: 2).
  ErrorControl(const DynamicOptions& options, const Eigen::VectorXd& position_scale, int order);

  // The norm of a position error alone, or of a position and a velocity error.
  double Norm(const Eigen::VectorXd& error_q, const Eigen::VectorXd& q0, const Eigen::VectorXd& q1) const;
  double Norm(const Eigen::VectorXd& error_q, const Eigen::VectorXd& error_v, const Eigen::VectorXd& q0,
              const Eigen::VectorXd& q1, const Eigen::VectorXd& v0, const Eigen::VectorXd& v1) const;
  // The next step over this one: 0.9 norm^(-1 / (order + 1)) within [0.2, 5]. A step with
  // norm <= 1 is accepted.
  double Factor(double norm) const;

 private:
  double SquaredSum(const Eigen::VectorXd& error, const Eigen::VectorXd& atol, const Eigen::VectorXd& y0,
                    const Eigen::VectorXd& y1) const;

  Eigen::VectorXd atol_q_, atol_v_;
  double rtol_;
  double exponent_;
};

}  // namespace ancf
