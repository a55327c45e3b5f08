#pragma once

// Result files of a dynamic run (docs/dynamics.md):
//   time_series.csv  one row per sample (DynamicOptions::output_interval): t; kinetic, strain,
//                    potential (of the loads), dissipated (damping) and drive work, and their
//                    balance "total" (constant up to the integrator's error); linear and
//                    angular momentum; with multiplier constraints, the largest violation |g|
//                    and every multiplier; the tracked nodes' displacements, bodies'
//                    coordinates and nodes seen from a body's frame. Rows are written whole
//                    and flushed as the run goes, so a run that stops or is killed leaves a
//                    valid file up to its last row; a row that cannot be written (full disk)
//                    stops the run (StopRun) with the file cut back to its last whole row.
//   summary.json     status, message, warning, integrator, step control (and its tolerances),
//                    steps, rejected steps (those for an energy jump), the smallest and largest
//                    step, Newton
//                    iterations, force evaluations, time reached, wall time, dofs, elements,
//                    the tracked nodes' and bodies' final values, energy drift, and the
//                    momentum drifts where the model conserves momentum (else
//                    "momentum_drift" says why they are omitted); atomic.
//   vtk/             (output.vtk) one .vtp file per sample (io/vtk_files.h: beams sampled
//                    along their cubics, bodies as vertices, with point data), and series.pvd
//                    listing them.
// Names in the CSV header are quoted as RFC 4180 has it when they hold a comma, quote or
// line break.
// The recorder only writes: the energies come computed in each sampled DynamicState.

#include <memory>
#include <string>
#include <vector>

#include <ancf/io/result_files.h>
#include <ancf/io/scene.h>
#include <ancf/model/model.h>
#include <ancf/solvers/time_integration.h>

namespace ancf {

class VtkSeries;

class DynamicRecorder {
 public:
  // `directory` empty: rows are kept in memory only (tests). @throws std::runtime_error when
  // the files cannot be created.
  DynamicRecorder(const Model& model, const OutputSpec& output, const std::string& directory = "");
  ~DynamicRecorder();
  // Call with every state Integrate reports: a sampled state becomes a row. @throws StopRun
  // when a row or frame cannot be written (output_error() then says why).
  void Observe(const DynamicState& state);
  // Why the files could not be written ("cannot write …: No space left on device"), or "".
  const std::string& output_error() const { return output_error_; }
  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<std::vector<double>>& rows() const { return rows_; }
  // The column named `name`, or -1.
  int Column(const std::string& name) const;
  // summary.json (and the VTK series' index).
  void Write(const DynamicSummary& summary, const DynamicOptions& options) const;

 private:
  void WriteSample(const DynamicState& state, const Eigen::VectorXd& x, const std::vector<double>& row);

  const Model& model_;
  OutputSpec output_;
  std::string directory_;
  int num_multipliers_ = 0;
  RowFile csv_;
  std::string output_error_;
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> rows_;
  Eigen::VectorXd last_x_;  // the last sampled state, raw
  std::unique_ptr<VtkSeries> vtk_;
};

}  // namespace ancf
