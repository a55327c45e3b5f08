#pragma once

// The whole public API of the planar ANCF library (link ancf::ancf). Layers, bottom up:
//   element  BeamElement: one beam element's energy, force, stiffness, mass (the kernels)
//   model    ModelBuilder and Model: beams, supports, joints, bodies, loads, constraints
//   solvers  SolveStatic, ComputeModes, ComputeBuckling, Integrate
//   io       scene files (ReadSceneFile) and result files (WriteStaticResults, DynamicRecorder)

#include <ancf/element/beam_element.h>
#include <ancf/input_error.h>
#include <ancf/io/dynamic_output.h>
#include <ancf/io/result_files.h>
#include <ancf/io/run_folder.h>
#include <ancf/io/scene.h>
#include <ancf/io/scene_reader.h>
#include <ancf/io/static_output.h>
#include <ancf/model/model.h>
#include <ancf/model/model_builder.h>
#include <ancf/model/model_spec.h>
#include <ancf/solvers/buckling.h>
#include <ancf/solvers/modes.h>
#include <ancf/solvers/solve_status.h>
#include <ancf/solvers/static_solver.h>
#include <ancf/solvers/time_integration.h>
#include <ancf/version.h>
