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
#include "solvers/option_ranges.h"

namespace ancf {

namespace {

// The runs refused before they start: one that max_steps would stop (the step is regrown to
// time_step at most; dopri5 chooses its own), and one whose samples, each a row of
// time_series kept in memory, exceed kMaxSamples.
void CheckRunLength(const DynamicOptions& o, const std::string& path) {
  const bool adaptive = o.error_controlled();
  const double steps = std::ceil(o.end_time / o.time_step);
  if (!adaptive && steps > static_cast<double>(o.max_steps)) {
    throw InputError(path + ".time_step", "end_time / time_step = " + Show(steps) + " steps, more than max_steps " +
                                              std::to_string(o.max_steps));
  }
  if (adaptive && o.output_interval == 0) return;  // as many samples as steps: max_steps bounds them
  const bool every_step = o.output_interval == 0;
  const double samples = std::ceil(o.end_time / (every_step ? o.time_step : o.output_interval));
  if (samples > static_cast<double>(kMaxSamples)) {
    throw InputError(path + (every_step ? ".time_step" : ".output_interval"),
                     "end_time / " + std::string(every_step ? "time_step" : "output_interval") + " = " + Show(samples) +
                         " samples, at most " + std::to_string(kMaxSamples) +
                         " (each keeps a row of time_series in memory): sample less often with output_interval");
  }
}

}  // namespace

bool DynamicOptions::error_controlled() const {
  if (integrator == Integrator::kDopri5) return true;
  if (integrator == Integrator::kRk4) return false;
  return step_control != StepControl::kFixed;
}

void DynamicOptions::Validate(const std::string& path) const {
  if (integrator == Integrator::kRk4 && step_control == StepControl::kError) {
    throw InputError(path + ".step_control", "rk4 has no error estimate: use \"dopri5\", or a fixed step");
  }
  if (integrator == Integrator::kDopri5 && step_control == StepControl::kFixed) {
    throw InputError(path + ".step_control", "dopri5 always controls its error: a fixed step wants \"rk4\"");
  }
  if (max_time_step != 0 && !(max_time_step >= time_step)) {
    throw InputError(path + ".max_time_step",
                     "must be 0 (no limit) or at least time_step " + Show(time_step) + ", got " + Show(max_time_step));
  }
  if (!(numerical_dissipation >= 0 && numerical_dissipation <= 10)) {
    throw InputError(path + ".numerical_dissipation", "must be in [0, 10], got " + Show(numerical_dissipation));
  }
  RequireMagnitude(end_time, path + ".end_time");
  RequireMagnitude(time_step, path + ".time_step");
  RequireMagnitude(min_time_step, path + ".min_time_step");
  if (min_time_step > time_step) {
    throw InputError(path + ".min_time_step",
                     "must not exceed time_step " + Show(time_step) + ", got " + Show(min_time_step));
  }
  // A smaller step would not advance t near end_time: eps end_time is t's rounding there.
  if (min_time_step < 1e-15 * end_time) {
    throw InputError(path + ".min_time_step", "must be >= 1e-15 end_time = " + Show(1e-15 * end_time) +
                                                  " (t's rounding near end_time), got " + Show(min_time_step));
  }
  if (!(rho_infinity >= 0 && rho_infinity <= 1)) {
    throw InputError(path + ".rho_infinity", "must be in [0, 1], got " + Show(rho_infinity));
  }
  RequireIterations(max_iterations, path + ".max_iterations");
  RequireNewtonTolerance(tolerance, path + ".tolerance");
  RequireMagnitudeOrZero(output_interval, path + ".output_interval");
  // dopri5's error per step: below ~500 eps round-off dominates it; above 1 % the error
  // control no longer follows the motion.
  RequirePositiveIn(relative_tolerance, 1e-13, 1e-2, path + ".relative_tolerance");
  RequirePositiveIn(absolute_tolerance, 1e-16, 1e-2, path + ".absolute_tolerance");
  RequireCount(max_steps, 1, 1000000000, path + ".max_steps", "the step counters are int");
  RequireMagnitudeOrZero(damping.strain_rate, path + ".damping.strain_rate");
  RequireMagnitudeOrZero(damping.mass_proportional, path + ".damping.mass_proportional");
  CheckRunLength(*this, path);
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
  const bool implicit = options.integrator != DynamicOptions::Integrator::kRk4 &&
                        options.integrator != DynamicOptions::Integrator::kDopri5;
  const EnergyRise rise = [&](const DynamicState& to) { return balance.StepRise(to); };
  DynamicSummary summary = implicit ? IntegrateImplicit(system, options, q0, v0, step, rise)
                                    : IntegrateExplicit(system, options, q0, v0, step);
  balance.Summarize(&summary);
  AppendWarning(&summary.warning, strain_warning);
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
  AppendWarning(&summary.warning, model.MembraneLockingWarning());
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
