#pragma once

// The energy and momentum bookkeeping of a run, and its divergence guard. The work of the
// loads, the damping's dissipation and the drives' work are summed step by step (so moments
// may wind any number of turns, and time functions vary); the energies, momentum and
// constraint violation are evaluated only at samples (DynamicOptions::output_interval), since
// the strain energy costs an element pass.

#include <ancf/solvers/time_integration.h>

#include "dynamics/dynamic_system.h"

namespace ancf {

class EnergyBalance {
 public:
  EnergyBalance(const DynamicSystem& system, const DynamicOptions& options);

  // At every accepted step, in order (the first call with the initial state): accumulates
  // the work over the step and, when a sample is due, sets state->sampled and state->energy.
  // @throws StopRun when the balance error exceeds kDivergence at two samples in a row, or at
  // the last one: a single sample above it can be the overshoot of a first huge step
  // (generalized-alpha's velocity overshoot in modes far past omega h = 1, which the next
  // step removes when rho_inf < 1), while a run that diverges stays above it.
  void Step(DynamicState* state);
  // The rise of T + U over a trial step from the last state Step saw to `to`, beyond what the
  // work of the loads and drives and the damping's dissipation over it explain, relative to
  // the energy in play (or the two states' T + U, or the step's work, if larger): what the implicit schemes' energy
  // guard checks before accepting a step (one strain-energy pass). 0 when the last state's T + U is not known (it is
  // after a sample or an accepted trial).
  double StepRise(const DynamicState& to);
  // The drifts over the samples seen, into the summary's fields.
  void Summarize(DynamicSummary* summary) const;

  // The balance error relative to the energy in play (the largest of kinetic, strain,
  // |potential|, dissipated and |drive work| seen so far, and at least 1e-3 m (L / T)^2 for
  // the total mass m, size L and duration T) above which the run has lost its balance: it
  // diverged, or its step is far too large.
  static constexpr double kDivergence = 0.5;

 private:
  struct StepWork {
    double loads = 0, dissipated = 0, drives = 0;
  };
  // Over the step from previous_ (x_previous_) to s (x).
  StepWork Work(const DynamicState& s, const Eigen::VectorXd& x) const;
  // The sample at `state` (x its expansion, `strain` its strain energy).
  EnergySample Evaluate(const DynamicState& state, const Eigen::VectorXd& x, double strain) const;

  const DynamicSystem& system_;
  double interval_, end_time_;
  double last_sample_ = -1;
  bool out_of_balance_ = false;  // at the previous sample
  DynamicState previous_;
  Eigen::VectorXd x_previous_;
  double work_ = 0, dissipated_ = 0, drive_work_ = 0;
  double previous_mechanical_ = 0;  // T + U of previous_ (NaN: unknown)
  // The last StepRise's state, what Step reuses when that state is accepted.
  struct Trial {
    double t = -1;
    Eigen::VectorXd q, x;
    StepWork work;
    double strain = 0, mechanical = 0;
  } trial_;
  double energy_in_play_ = 0;
  bool have_first_ = false;
  EnergySample first_;
  double largest_kinetic_ = 0, total_drift_ = 0;
  Eigen::Vector2d momentum_drift_ = Eigen::Vector2d::Zero();
};

}  // namespace ancf
