#include "dynamics/energy_balance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace ancf {

EnergyBalance::EnergyBalance(const DynamicSystem& system, const DynamicOptions& options)
    : system_(system), interval_(options.output_interval), end_time_(options.end_time) {
  // Balance errors are judged against at least a thousandth of the energy the whole mass has
  // moving its size in the run's duration, so round-off in the first, nearly motionless
  // steps is not taken for divergence.
  const double speed = system.model().length_scale() / options.end_time;
  energy_in_play_ = 1e-3 * system.model().mass() * speed * speed;
}

EnergyBalance::StepWork EnergyBalance::Work(const DynamicState& s, const Eigen::VectorXd& x) const {
  // By the trapezoidal rule where they are rates (exact for the loads' work when their
  // factors are constant).
  StepWork w;
  const ConstraintSet& constraints = system_.constraints();
  const double h = s.t - previous_.t;
  const std::vector<double> factors = system_.LoadFactors(0.5 * (s.t + previous_.t));
  w.loads = system_.forces().LoadWork(x_previous_, x, factors.empty() ? nullptr : &factors);
  if (system_.damped()) {
    w.dissipated = 0.5 * h * (system_.DampingPower(previous_.q, previous_.v) + system_.DampingPower(s.q, s.v));
  }
  if (!constraints.empty() && s.lambda.size() > 0) {
    // The constraint forces -G^T lambda do work only through moving constraints: power
    // -v^T G^T lambda = lambda^T g_t.
    w.drives =
        0.5 * h *
        (previous_.lambda.dot(constraints.TimeDerivative(previous_.t)) + s.lambda.dot(constraints.TimeDerivative(s.t)));
  }
  return w;
}

double EnergyBalance::StepRise(const DynamicState& to) {
  trial_.t = to.t;
  trial_.q = to.q;
  trial_.x = system_.model().Expand(to.q, 1.0);
  trial_.work = Work(to, trial_.x);
  trial_.strain = system_.forces().StrainEnergy(to.q, 1.0);
  trial_.mechanical = system_.KineticEnergy(to.v) + trial_.strain;
  if (!std::isfinite(previous_mechanical_)) return 0;  // nothing to compare with (not yet guarded)
  const StepWork& w = trial_.work;
  const double rise = trial_.mechanical - previous_mechanical_ - w.loads + w.dissipated - w.drives;
  // Against the energy of the two states too: energy_in_play_ follows the samples, and a
  // load may have put most of the energy in since the last one.
  return rise /
         std::max({energy_in_play_, previous_mechanical_, trial_.mechanical, std::abs(w.loads), std::abs(w.drives)});
}

void EnergyBalance::Step(DynamicState* state) {
  const DynamicState& s = *state;
  // An accepted trial's expansion, work and energies were computed by StepRise.
  const bool was_trial = s.t == trial_.t && s.q == trial_.q;
  const Eigen::VectorXd x = was_trial ? trial_.x : system_.model().Expand(s.q, 1.0);
  if (x_previous_.size() > 0) {
    const StepWork w = was_trial ? trial_.work : Work(s, x);
    work_ += w.loads;
    dissipated_ += w.dissipated;
    drive_work_ += w.drives;
  }
  // T + U of this state for the next StepRise: the trial's, if this state was one.
  previous_mechanical_ = was_trial ? trial_.mechanical : std::numeric_limits<double>::quiet_NaN();
  x_previous_ = x;
  previous_.t = s.t;
  previous_.q = s.q;
  previous_.v = s.v;
  previous_.lambda = s.lambda;
  state->sampled = last_sample_ < 0 || s.t >= last_sample_ + interval_ * (1 - 1e-9) || s.t >= end_time_;
  if (!state->sampled) return;
  last_sample_ = s.t;
  state->energy = Evaluate(s, x, was_trial ? trial_.strain : system_.forces().StrainEnergy(s.q, 1.0));
  const EnergySample& e = state->energy;
  if (!was_trial) previous_mechanical_ = e.kinetic + e.strain;
  if (!have_first_) {
    first_ = e;
    have_first_ = true;
  }
  for (const double value : {e.kinetic, e.strain, std::abs(e.potential), e.dissipated, std::abs(e.drive_work)}) {
    energy_in_play_ = std::max(energy_in_play_, value);
  }
  largest_kinetic_ = std::max(largest_kinetic_, e.kinetic);
  const double drift = std::abs(e.total - first_.total);
  total_drift_ = std::max(total_drift_, drift);
  momentum_drift_(0) =
      std::max(momentum_drift_(0), std::hypot(e.momentum(0) - first_.momentum(0), e.momentum(1) - first_.momentum(1)));
  momentum_drift_(1) = std::max(momentum_drift_(1), std::abs(e.momentum(2) - first_.momentum(2)));
  const double balance_error = energy_in_play_ > 0 ? drift / energy_in_play_ : 0;
  const bool out_of_balance = balance_error > kDivergence;
  const bool last = s.t >= end_time_;
  if (out_of_balance && (out_of_balance_ || last)) {
    std::ostringstream reason;
    reason << "the energy balance is lost (error " << balance_error << " of the energy in play) at t = " << s.t;
    if (e.total < first_.total) {
      reason << ": the energy was lost, not gained: numerical dissipation (a step far too large for the motion, "
                "with rho_infinity < 1 or numerical_dissipation; error control, \"step_control\": \"error\", "
                "follows the motion)";
    } else {
      reason << ": the run diverged or its step is far too large";
    }
    throw StopRun{reason.str()};
  }
  out_of_balance_ = out_of_balance;
}

EnergySample EnergyBalance::Evaluate(const DynamicState& s, const Eigen::VectorXd& x, double strain) const {
  EnergySample e;
  e.kinetic = system_.KineticEnergy(s.v);
  e.strain = strain;
  e.potential = -work_;
  e.dissipated = dissipated_;
  e.drive_work = drive_work_;
  e.total = e.kinetic + e.strain + e.potential + e.dissipated - e.drive_work;
  e.momentum = system_.Momentum(x, system_.model().ExpandVelocity(s.v));
  if (!system_.constraints().empty()) {
    Eigen::VectorXd g;
    system_.constraints().Evaluate(s.q, s.t, &g, nullptr);
    e.constraint_violation = g.cwiseAbs().maxCoeff();
  }
  return e;
}

void EnergyBalance::Summarize(DynamicSummary* summary) const {
  const double scale = std::max(std::abs(first_.total), largest_kinetic_);
  summary->energy_drift = scale > 0 ? total_drift_ / scale : total_drift_;
  summary->linear_momentum_drift = momentum_drift_(0);
  summary->angular_momentum_drift = momentum_drift_(1);
}

}  // namespace ancf
