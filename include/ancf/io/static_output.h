#pragma once

// Result files of a static solve (docs/static-solver.md, "Outputs"):
//   summary.json    status, figures, tracked nodes (position, displacement, rotation),
//                   and the reaction at a driven coordinate
//   shape.csv       every node's coordinates in the last converged state
//   load_path.csv   one row per converged step: load factor, iterations, residual, and the
//                   tracked nodes' displacements and rotations (and the reaction)
//   load_path.pvd   (output.vtk) a VTK series, one frame vtk/load_path_NNNNNN.vtp per
//                   converged point of the path, its timestep the load factor
// Names in CSV files are quoted as RFC 4180 has it when they hold a comma, quote or line break.
// Every file is written to a temporary name and renamed into place, so a reader never sees
// half a file, and a failed solve still leaves complete files for what it computed;
// summary.json comes last, so a summary on disk means its files are there too.

#include <string>

#include <ancf/io/result_files.h>
#include <ancf/io/scene.h>
#include <ancf/model/model.h>
#include <ancf/solvers/buckling.h>
#include <ancf/solvers/modes.h>
#include <ancf/solvers/static_solver.h>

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
};

// Displacement and continuous rotation of each of `nodes` at each path point.
StaticResults ComputeResults(const Model& model, const std::vector<NodeRef>& nodes, const StaticSummary& summary);

// The files `output` asks for (summary.json always); the reaction at a driven coordinate
// comes from the path (PathPoint::reaction).
void WriteStaticResults(const Model& model, const OutputSpec& output, const StaticSummary& summary,
                        const StaticResults& results, const std::string& directory);

// modes.csv (mode, omega [rad/time], frequency [1/time], omega^2, kind: vibration,
// rigid_body, mechanism or unstable, whose omega is negative) and mode_shapes.csv (per mode and node,
// the M-normalized shape in raw coordinates), and modes.json (status of the path to the
// state, its load factor, `about` (ModesStateDescription), the method, the number of unstable
// modes of the state, the frequencies, kinds, and `warning` if not empty). The `count`
// lowest modes.
void WriteModes(const Model& model, const StaticSummary& summary, const Modes& modes, int count,
                const std::string& warning, const std::string& directory);

// Which state modes are about: "about the reference state (unloaded)", "about the
// equilibrium at load factor L reached by the static path (status converged)", or, when the
// path stopped early, "about the last converged state of the static path, at load factor L
// (the path's status: S)".
std::string ModesStateDescription(const Model& model, const StaticSummary& summary);

// Frames per period of a mode's animation.
inline constexpr int kModeFrames = 16;

// Per mode k (of the `count` lowest), a VTK series mode_KK.pvd of kModeFrames frames
// vtk/mode_KK_NNNNNN.vtp: the state the modes are about plus a sin(2 pi phase) phi, phase =
// j / kModeFrames the timestep, a scaled so the largest nodal displacement of a phi is a
// tenth of the structure's size (Model::length_scale).
void WriteModeSeries(const Model& model, const StaticSummary& summary, const Modes& modes, int count,
                     const std::string& directory);

// Linear buckling about the state the summary ends at (docs/eigen-analyses.md):
// buckling.csv (mode, load_factor = lambda_p + mu, factor mu, kind "buckling"),
// buckling_shapes.csv (per mode and node, the K_A-normalized shape in raw coordinates),
// buckling.json (the base state as ModesStateDescription says it, its load factor, method,
// the factors, load factors, the reversed-load count, the difference step, `warning`), and
// with `vtk` the series buckling_KK.pvd as WriteModeSeries writes mode_KK.pvd.
void WriteBuckling(const Model& model, const StaticSummary& summary, const Buckling& buckling, bool vtk,
                   const std::string& directory);

}  // namespace ancf
