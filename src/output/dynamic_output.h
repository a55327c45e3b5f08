#pragma once

// Result files of a dynamic run (docs/dynamics.md):
//   time_series.csv  one row per output time: t; kinetic, strain, potential (of the loads),
//                    dissipated (damping) and drive work, and their balance "total" (constant
//                    up to the integrator's error); linear and angular momentum; with
//                    multiplier constraints, the largest violation |g| and every multiplier;
//                    the tracked nodes' displacements, bodies' coordinates and nodes seen
//                    from a body's frame. Rows are written whole and flushed as the run goes,
//                    so a run that stops or is killed leaves a valid file up to its last row.
//   summary.json     status, message, integrator, steps, rejected steps, Newton iterations,
//                    force evaluations, time reached, wall time, energy drift; atomic.
//   vtk/             (output.vtk) one .vtp polyline file per output time, beams sampled
//                    along their cubic shape functions, and series.pvd listing them.

#include <fstream>
#include <string>
#include <vector>

#include "dynamics/dynamic_system.h"
#include "model/model.h"
#include "solvers/time_integration.h"

namespace ancf {

class DynamicRecorder {
 public:
  // `directory` empty: rows are kept in memory only (tests).
  DynamicRecorder(const DynamicSystem& system, const std::string& directory = "");
  // Call at every accepted step: accumulates the loads' work, the dissipation and the
  // drives' work step by step (so moments may wind any number of turns), and records a row
  // when `output_interval` has passed since the last (always the first and the last).
  void Observe(const DynamicState& state);
  // max |total(t) - total(0)| over the rows, relative to the largest kinetic energy (or |total(0)|).
  double EnergyDrift() const;
  // The energy balance error relative to the energy in play (the largest of kinetic, strain,
  // |potential|, dissipated and |drive work| seen so far, and at least 1e-3 m (L / T)^2 for
  // the total mass m, size L and duration T), updated at every row: above
  // kDivergence the run has lost its energy balance (it diverged, or its step is far too
  // large), and Observe throws StopRun.
  static constexpr double kDivergence = 0.5;
  double BalanceError() const { return balance_error_; }
  // The largest change of linear momentum (norm) and of angular momentum over the rows.
  Eigen::Vector2d MomentumDrift() const;
  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<std::vector<double>>& rows() const { return rows_; }
  // The column named `name`, or -1.
  int Column(const std::string& name) const;
  void Write(const DynamicSummary& summary) const;

 private:
  void WriteVtk(const DynamicState& state, const Eigen::VectorXd& x);
  void WriteSeries() const;

  const DynamicSystem& system_;
  const Model& model_;
  std::string directory_;
  std::ofstream csv_;
  double interval_;
  double last_time_ = -1;
  DynamicState previous_;
  Eigen::VectorXd x_previous_;
  double work_ = 0, dissipated_ = 0, drive_work_ = 0;
  double energy_in_play_ = 0, balance_error_ = 0;
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> rows_;
  std::vector<std::pair<double, std::string>> vtk_files_;
};

}  // namespace ancf
