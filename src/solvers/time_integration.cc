#include "ancf/solvers/time_integration.h"

#include <chrono>
#include <cmath>

#include <ancf/input_error.h>

#include "common/format.h"
#include "common/require.h"
#include "dynamics/dynamic_system.h"
#include "dynamics/energy_balance.h"
#include "model/beam_sampling.h"
#include "solvers/integrators.h"

namespace ancf {

void DynamicOptions::Validate(const std::string& path) const {
  RequirePositive(end_time, path + ".end_time");
  RequirePositive(time_step, path + ".time_step");
  RequirePositive(min_time_step, path + ".min_time_step");
  if (min_time_step > time_step) {
    throw InputError(path + ".min_time_step",
                     "must not exceed time_step " + Show(time_step) + ", got " + Show(min_time_step));
  }
  if (!(rho_infinity >= 0 && rho_infinity <= 1)) {
    throw InputError(path + ".rho_infinity", "must be in [0, 1], got " + Show(rho_infinity));
  }
  if (max_iterations < 1) {
    throw InputError(path + ".max_iterations", "must be >= 1, got " + std::to_string(max_iterations));
  }
  RequirePositive(tolerance, path + ".tolerance");
  if (!(output_interval >= 0) || !std::isfinite(output_interval)) {
    throw InputError(path + ".output_interval", "must be >= 0 and finite, got " + Show(output_interval));
  }
  RequirePositive(relative_tolerance, path + ".relative_tolerance");
  RequirePositive(absolute_tolerance, path + ".absolute_tolerance");
  if (max_steps < 1) throw InputError(path + ".max_steps", "must be >= 1, got " + std::to_string(max_steps));
  RequireNonNegative(damping.strain_rate, path + ".damping.strain_rate");
  RequireNonNegative(damping.mass_proportional, path + ".damping.mass_proportional");
}

Eigen::VectorXd InitialVelocities(const Model& model, const InitialMotion& m) {
  const Eigen::VectorXd& x = model.reference();
  auto turn = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(-m.angular_velocity * p.y(), m.angular_velocity * p.x());
  };
  // The rigid field on every raw coordinate: positions move with it, slopes turn with it.
  Eigen::VectorXd x_dot(model.num_raw());
  for (size_t b = 0; b < model.beams().size(); ++b) {
    for (int node = 0; node <= model.beams()[b].elements; ++node) {
      const int v = model.RawIndex(static_cast<int>(b), node, 0);
      x_dot.segment<2>(v) = m.velocity + turn(x.segment<2>(v) - m.center);
      x_dot.segment<2>(v + 2) = turn(x.segment<2>(v + 2));
    }
  }
  for (size_t b = 0; b < model.bodies().size(); ++b) {
    const int v = model.BodyRawIndex(static_cast<int>(b), 0);
    x_dot.segment<2>(v) = m.velocity + turn(x.segment<2>(v) - m.center);
    x_dot(v + 2) = m.angular_velocity;
  }
  Eigen::VectorXd v(model.num_dofs());
  for (int d = 0; d < model.num_dofs(); ++d) v(d) = x_dot(model.DofRaw(d));
  return v;
}

namespace {

// "at t = 0.25: beams[0] ... axial strain 0.3 ...", or empty when the state is within the band.
std::string CheckSampledStrains(const Model& model, const DynamicState& state) {
  const std::optional<StrainExcess> excess = CheckStrains(model, model.Expand(state.q, 1.0));
  return excess ? "at t = " + Show(state.t) + ": " + DescribeStrainExcess(model, *excess) : "";
}

// Item paths that keep the momentum from being conserved, as "what (path)".
void AddObstacle(const std::string& what, const std::string& path, std::vector<std::string>* obstacles) {
  obstacles->push_back(what + " (" + path + ")");
}

}  // namespace

std::string MomentumNotConserved(const Model& model, const DynamicOptions& options, bool angular) {
  std::vector<std::string> obstacles;
  const ModelSpec& spec = model.spec();
  if (!spec.supports.empty()) AddObstacle("supports", spec.supports.front().path, &obstacles);
  for (const PointJointSpec& joint : spec.point_joints) {
    if (joint.a.kind == PointRef::Kind::kGround || joint.b.kind == PointRef::Kind::kGround) {
      AddObstacle("a joint to the ground", joint.path, &obstacles);
      break;
    }
  }
  if (!spec.drives.empty()) AddObstacle("drives", spec.drives.front().path, &obstacles);
  for (const LoadSpec& load : spec.loads) {
    const bool moment = load.type == LoadSpec::Type::kMoment;
    if (moment && !angular) continue;  // a couple leaves the linear momentum alone
    AddObstacle(load.type == LoadSpec::Type::kGravity ? "gravity"
                : moment                              ? "moments"
                                                      : "loads",
                load.path, &obstacles);
    break;
  }
  if (options.damping.mass_proportional > 0) {
    AddObstacle("mass-proportional damping", "analysis.damping.mass_proportional", &obstacles);
  }
  std::string text;
  for (const std::string& obstacle : obstacles) text += (text.empty() ? "" : ", ") + obstacle;
  return text;
}

DynamicSummary IntegrateSystem(const DynamicSystem& system, const DynamicOptions& options, const Eigen::VectorXd& q0,
                               const Eigen::VectorXd& v0, const DynamicObserver& observe) {
  options.Validate();
  EnergyBalance balance(system, options);
  std::string strain_warning;  // the first sampled state outside the strain band
  const StepObserver step = [&](DynamicState* state) {
    balance.Step(state);
    if (state->sampled && strain_warning.empty()) strain_warning = CheckSampledStrains(system.model(), *state);
    if (observe) observe(*state);
  };
  const bool implicit = options.integrator == DynamicOptions::Integrator::kGeneralizedAlpha ||
                        options.integrator == DynamicOptions::Integrator::kMidpoint;
  DynamicSummary summary =
      implicit ? IntegrateImplicit(system, options, q0, v0, step) : IntegrateExplicit(system, options, q0, v0, step);
  balance.Summarize(&summary);
  if (!strain_warning.empty()) summary.warning += (summary.warning.empty() ? "" : "; ") + strain_warning;
  return summary;
}

DynamicSummary Integrate(const Model& model, const DynamicOptions& options, const InitialMotion& initial,
                         const DynamicObserver& observe) {
  const auto start = std::chrono::steady_clock::now();
  const DynamicSystem system(model, options.damping);
  // The system's pattern and mass matrix are part of the run, as a static solve's setup is.
  const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  DynamicSummary summary =
      IntegrateSystem(system, options, model.ReferenceDofs(), InitialVelocities(model, initial), observe);
  summary.wall_time_seconds += setup;
  const std::string locking = model.MembraneLockingWarning();
  if (!locking.empty()) summary.warning += (summary.warning.empty() ? "" : "; ") + locking;
  return summary;
}

std::vector<std::string> MultiplierNames(const Model& model) {
  const ConstraintSet constraints(model);
  std::vector<std::string> names;
  for (int k = 0, first = 0; k < constraints.num_rows(); ++k) {
    if (k > 0 && constraints.RowPath(k) != constraints.RowPath(k - 1)) first = k;
    names.push_back(constraints.RowPath(k) + "_" + std::to_string(k - first));
  }
  return names;
}

}  // namespace ancf
