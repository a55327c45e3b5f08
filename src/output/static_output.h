#pragma once

// Result files of a static solve (docs/static-solver.md, "Outputs"):
//   summary.json    status, figures, tracked nodes (position, displacement, rotation),
//                   and the reaction at a driven coordinate
//   shape.csv       every node's coordinates in the last converged state
//   load_path.csv   one row per converged step: load factor, iterations, residual, and the
//                   tracked nodes' displacements and rotations (and the reaction)
// Every file is written to a temporary name and renamed into place, so a reader never sees
// half a file, and a failed solve still leaves complete files for what it computed.

#include <string>

#include "model/model.h"
#include "solvers/static_solver.h"

namespace ancf {

// A tracked node's state along the path.
struct NodeHistory {
  NodeRef node;
  std::vector<Eigen::Vector2d> displacement;  // per path point
  std::vector<double> rotation;               // tangent-angle change, unwrapped [rad]
};

// What the result files and the report show, computed once from a summary.
struct StaticResults {
  std::vector<NodeHistory> tracked;  // every output node, along the path
  std::vector<double> reactions;     // at the driven coordinate per path point; empty under load control
};

// Displacement and continuous rotation of each output node at each path point, and the
// reaction under displacement control.
StaticResults ComputeResults(const Model& model, const StaticSummary& summary);

// Throws InputError("output", ...) when `directory` cannot be created or written: checked
// before solving, so a long run never ends with nowhere to put its results.
void PrepareOutputDirectory(const std::string& directory);

void WriteStaticResults(const Model& model, const StaticSummary& summary,
                        const StaticResults& results, const std::string& directory);

// modes.csv (mode, omega [rad/time], frequency [1/time]) and mode_shapes.csv (per mode and
// node, the M-normalized shape in raw coordinates), and modes.json (status of the path to
// the state, its load factor, the frequencies). `count` lowest modes.
void WriteModes(const Model& model, const StaticSummary& summary, const Eigen::VectorXd& omega,
                const Eigen::MatrixXd& shapes, int count, const std::string& directory);

// Writes `text` to `path` atomically (temporary file + rename). Throws std::runtime_error.
void WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace ancf
