#pragma once

// Result files of a dynamic run (docs/dynamics.md):
//   time_series.csv  t, kinetic, strain, potential and total energy, and the tracked nodes'
//                    displacements, one row per output time
//   summary.json     status, steps, rejected steps, Newton iterations, time reached, wall
//                    time, and the energy drift
// Written atomically at the end of the run, also when it stops early.

#include <string>
#include <vector>

#include "assembly/static_system.h"
#include "model/model.h"
#include "solvers/generalized_alpha.h"

namespace ancf {

// Collects the rows of time_series.csv as the integrator reports states.
class DynamicRecorder {
 public:
  explicit DynamicRecorder(const Model& model);
  // Call at every step: accumulates the loads' work (so moments may wind any number of
  // turns), and records a row if `output_interval` has passed since the last (always the
  // first and the last).
  void Observe(const DynamicState& state);
  // max |E(t) - E(0)| over the rows, relative to the largest kinetic energy (or |E(0)|).
  double EnergyDrift() const;
  void Write(const DynamicSummary& summary, const std::string& directory) const;

 private:
  const Model& model_;
  StaticSystem system_;
  SparseMatrix M_;
  double interval_;
  double last_time_ = -1;
  Eigen::VectorXd x_previous_;  // raw state at the previous step
  double work_ = 0;             // of the loads since t = 0, summed step by step
  std::vector<std::vector<double>> rows_;
};

}  // namespace ancf
