#pragma once

// A scene file's contents (docs/scene-format.md) once read: the model it builds, the analysis
// to run on it with that analysis' options, and what to write. Nothing below this layer sees
// a Scene: the CLI (and any program reading scene files) hands each part to the solver or
// writer that takes it.

#include <string>
#include <vector>

#include <ancf/model/model.h>
#include <ancf/solvers/modes.h>
#include <ancf/solvers/static_solver.h>
#include <ancf/solvers/time_integration.h>

namespace ancf {

// The analysis a scene asks for, with the options of that analysis (the others keep their
// defaults). static: the load path. modes: the load path when the model has loads, then the
// `modes` lowest vibration modes about the state reached. buckling: the load path to the
// preload (none when 0), then the `modes` lowest linear buckling factors about that state
// (docs/eigen-analyses.md). dynamic: time integration.
struct Analysis {
  enum class Type { kStatic, kModes, kDynamic, kBuckling };
  Type type = Type::kStatic;
  StaticOptions statics;  // static, modes, buckling (the path to the preload)
  int modes = 10;         // modes: how many frequencies to report; buckling: factors (default 4)
  double preload = 0;     // buckling: the load factor of the base state
  EigenMethod eigen_method = EigenMethod::kAuto;  // modes, buckling
  DynamicOptions dynamic;                         // dynamic
  InitialMotion initial;                          // dynamic
};

// "static", "modes", "dynamic", "buckling": the names scene files use, in Analysis::Type order.
inline constexpr const char* kAnalysisNames[] = {"static", "modes", "dynamic", "buckling"};

// A beam node seen from a body's frame (dynamic output: e.g. a tip deflection in a rotating
// hub's frame): the node's position relative to the body's centre of mass, rotated into the
// body's frame, minus its reference value there.
struct RelativeOutput {
  NodeRef node;
  int body = 0;
  std::string path;
};

// What to write. `nodes` are tracked in the summary and along the load path (or in time).
struct OutputSpec {
  std::vector<NodeRef> nodes;
  std::vector<int> bodies;               // dynamic: tracked bodies' x, y, angle
  std::vector<RelativeOutput> relative;  // dynamic
  // VTK series for ParaView (vtk/*.vtp): dynamic series.pvd (one frame per sample), static
  // load_path.pvd (one per converged point), modes mode_KK.pvd (an animated period per mode).
  bool vtk = false;
  bool shape = true;      // shape.csv: every node's coordinates
  bool load_path = true;  // load_path.csv: one row per converged step
};

struct Scene {
  Model model;
  Analysis analysis;
  OutputSpec output;
};

}  // namespace ancf
