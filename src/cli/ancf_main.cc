// ancf: command-line front end of the planar ANCF toolkit.
//
//   ancf static SCENE.json [-o DIR]   static equilibrium along the scene's load path; writes
//                                     DIR/summary.json, shape.csv, load_path.csv
//   ancf modes SCENE.json [-o DIR]    vibration modes about the reference, or about the
//                                     equilibrium under the scene's loads; DIR/modes.csv,
//                                     mode_shapes.csv, modes.json
//   ancf dynamic SCENE.json [-o DIR]  time integration (the scene's integrator); DIR/time_series.csv,
//                                     summary.json, vtk/ and series.pvd when asked
//   ancf demo                         mass matrix and element energy / force / stiffness of
//                                     a deformed element for every formulation
//   ancf --help                       this text
//
// Exit status: 0 converged, 1 the solve stopped early (its results are still written),
// 2 bad input: "error: <path>: <problem>".

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <new>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "common/input_error.h"
#include "element/beam_element.h"
#include "dynamics/dynamic_system.h"
#include "model/model.h"
#include "output/dynamic_output.h"
#include "output/static_output.h"
#include "scene/scene_reader.h"
#include "solvers/modes.h"
#include "solvers/static_solver.h"
#include "solvers/time_integration.h"

namespace {

constexpr const char* kUsage =
    "usage: ancf <command>\n"
    "\n"
    "commands:\n"
    "  static SCENE.json [-o DIR]  static equilibrium of the scene (docs/scene-format.md);\n"
    "                              results in DIR (default: SCENE.out next to the scene):\n"
    "                              summary.json, shape.csv, load_path.csv\n"
    "  modes SCENE.json [-o DIR]   vibration frequencies and shapes (analysis type \"modes\"),\n"
    "                              about the equilibrium under the scene's loads if it has\n"
    "                              any: modes.csv, mode_shapes.csv, modes.json\n"
    "  dynamic SCENE.json [-o DIR] time integration from rest or the scene's initial motion\n"
    "                              (analysis type \"dynamic\"): time_series.csv, summary.json\n"
    "  demo                        mass matrix and energy / force / stiffness of a deformed\n"
    "                              element, for every formulation\n"
    "  --help                      this text\n"
    "\n"
    "exit status: 0 converged, 1 stopped early (results written), 2 bad input\n";

// A fixed, strongly deformed element: rigid placement at 0.3 rad, stretched ~3 %,
// end slopes turned by about +-0.25 rad.
ancf::Vector8 DeformedState(double l) {
  ancf::Vector8 e = ancf::RigidPlacement(0.1, -0.2, 0.3, l);
  ancf::Vector8 delta;
  delta << 0.0, 0.0, -0.05, 0.22, 0.015, 0.004, 0.07, -0.25;
  return e + delta;
}

int Demo() {
  ancf::ElementParameters p;
  p.length = 0.5;
  p.EA = 1.0e4;
  p.EI = 10.0;
  p.rhoA = 2.0;
  const Eigen::IOFormat fmt(6, 0, "  ", "\n", "    ", "");
  const ancf::BeamElement reference = ancf::BeamElement::Create(p);
  std::cout << "Element: l = " << p.length << ", EA = " << p.EA << ", EI = " << p.EI
            << ", rhoA = " << p.rhoA << "\n\nMass matrix M (Eq. 8):\n"
            << reference.MassMatrix().format(fmt) << "\n";
  const ancf::Vector8 e = DeformedState(p.length);
  std::cout << "\nDeformed state e:\n" << e.transpose().format(fmt) << "\n";
  for (const auto& [formulation, rule] : ancf::AvailableFormulations()) {
    p.formulation = formulation;
    p.quadrature = rule;
    const ancf::BeamElement element = ancf::BeamElement::Create(p);
    ancf::Vector8 force;
    ancf::Matrix8 stiffness;
    const double U = element.EnergyForceStiffness(e, &force, &stiffness);
    std::cout << "\n" << formulation << " (" << rule << "): " << element.kernels().title
              << "\n  strain energy U = " << U << "\n  internal force dU/de:\n"
              << force.transpose().format(fmt) << "\n  tangent stiffness d2U/de2:\n"
              << stiffness.format(fmt) << "\n";
  }
  return 0;
}

// The scene file and output folder of "ancf <command> SCENE.json [-o DIR]".
struct Arguments {
  std::string scene_file;
  std::string directory;  // default: SCENE.out next to the scene
};

Arguments ParseArguments(int argc, char** argv) {
  if (argc < 3) throw ancf::InputError("command line", std::string(argv[1]) + " needs a scene file");
  Arguments args{argv[2], ""};
  for (int k = 3; k < argc; ++k) {
    const std::string arg = argv[k];
    if ((arg == "-o" || arg == "--output") && k + 1 < argc) {
      args.directory = argv[++k];
    } else {
      throw ancf::InputError("command line", "unknown argument \"" + arg + "\"");
    }
  }
  if (args.directory.empty()) {
    const size_t dot = args.scene_file.rfind(".json");
    args.directory = (dot == std::string::npos ? args.scene_file : args.scene_file.substr(0, dot)) + ".out";
  }
  return args;
}

// Each command runs one analysis type; a scene of another type is an input error.
void RequireAnalysis(const ancf::Scene& scene, ancf::StaticOptions::Type type, const char* command) {
  constexpr const char* kNames[] = {"static", "modes", "dynamic"};
  if (scene.analysis.type == type) return;
  throw ancf::InputError("analysis.type", std::string("ancf ") + command + " needs \"" +
                                              kNames[static_cast<int>(type)] + "\", got \"" +
                                              kNames[static_cast<int>(scene.analysis.type)] + "\"");
}

// Steps: read the scene, build the model, check the output folder, solve, write, report.
int Static(int argc, char** argv) {
  const auto [scene_file, directory] = ParseArguments(argc, argv);
  const ancf::Scene scene = ancf::ReadSceneFile(scene_file);
  RequireAnalysis(scene, ancf::StaticOptions::Type::kStatic, "static");
  const ancf::Model model = ancf::Model::Build(scene);
  ancf::PrepareOutputDirectory(directory);
  const ancf::StaticSummary summary = ancf::SolveStatic(model, scene.analysis);
  const ancf::StaticResults results = ancf::ComputeResults(model, summary);
  ancf::WriteStaticResults(model, summary, results, directory);

  std::cout << scene_file << ": " << model.elements().size() << " elements, " << model.num_dofs()
            << " dofs\n" << summary.BriefReport() << "\n";
  std::cout.precision(10);
  for (const ancf::NodeHistory& h : results.tracked) {
    std::cout << "  " << scene.beams[h.node.beam].name << " node " << h.node.node
              << ": displacement (" << h.displacement.back().x() << ", " << h.displacement.back().y()
              << "), rotation " << h.rotation.back() << " rad\n";
  }
  if (!results.reactions.empty()) {
    std::cout << "  reaction at the driven coordinate: " << results.reactions.back() << "\n";
  }
  std::cout << "  results in " << directory << "/\n";
  return summary.usable() ? 0 : 1;
}

// Steps: read the scene, build the model, check the output folder, reach the state (the
// load path if the scene has loads), compute the modes, write, report.
int Modes(int argc, char** argv) {
  const auto [scene_file, directory] = ParseArguments(argc, argv);
  const ancf::Scene scene = ancf::ReadSceneFile(scene_file);
  RequireAnalysis(scene, ancf::StaticOptions::Type::kModes, "modes");
  const ancf::Model model = ancf::Model::Build(scene);
  ancf::PrepareOutputDirectory(directory);
  ancf::StaticSummary summary;
  if (scene.loads.empty()) {
    summary.status = ancf::StaticSummary::Status::kConverged;
    summary.solver = "none (unloaded reference)";
    summary.path.push_back({0.0, 0, 0.0, model.ReferenceDofs()});
  } else {
    summary = ancf::SolveStatic(model, scene.analysis);
    ancf::WriteStaticResults(model, summary, ancf::ComputeResults(model, summary), directory);
    std::cout << summary.BriefReport() << "\n";
    if (!summary.usable()) return 1;
  }
  const ancf::Modes modes = ancf::ComputeModes(model, summary.q(), summary.load_factor);
  ancf::WriteModes(model, summary, modes.omega, modes.shapes, scene.analysis.modes, directory);
  std::cout << scene_file << ": " << model.num_dofs() << " dofs, modes about load factor "
            << summary.load_factor << "\n";
  std::cout.precision(10);
  for (int k = 0; k < std::min<int>(scene.analysis.modes, modes.omega.size()); ++k) {
    std::cout << "  mode " << k + 1 << ": omega " << modes.omega(k) << " rad/time, "
              << modes.omega(k) / (2 * M_PI) << " cycles/time\n";
  }
  std::cout << "  results in " << directory << "/\n";
  return 0;
}

// Steps: read the scene, build the model, check the output folder, integrate (reporting
// progress every tenth of the run), write, report.
int Dynamic(int argc, char** argv) {
  const auto [scene_file, directory] = ParseArguments(argc, argv);
  const ancf::Scene scene = ancf::ReadSceneFile(scene_file);
  RequireAnalysis(scene, ancf::StaticOptions::Type::kDynamic, "dynamic");
  const ancf::Model model = ancf::Model::Build(scene);
  ancf::PrepareOutputDirectory(directory);
  const auto setup_start = std::chrono::steady_clock::now();
  const ancf::DynamicSystem system(model);
  // The system's pattern and mass matrix are part of the solve, as for statics.
  const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - setup_start).count();
  ancf::DynamicRecorder recorder(system, directory);
  const double end = scene.dynamic.end_time;
  int reported = 0;
  ancf::DynamicSummary summary;
  try {
    summary = ancf::Integrate(system, scene.dynamic, model.ReferenceDofs(), ancf::InitialVelocities(model),
                              [&](const ancf::DynamicState& state) {
                                recorder.Observe(state);
                                while (reported < 10 && state.t >= end * (reported + 1) / 10 * (1 - 1e-12)) {
                                  std::fprintf(stderr, "\r  t = %g of %g (%d %%)", state.t, end, 10 * ++reported);
                                }
                              });
  } catch (const std::bad_alloc&) {
    summary.message = "out of memory during the run";
  }
  summary.wall_time_seconds += setup;
  std::fputs("\n", stderr);
  recorder.Write(summary);
  constexpr const char* kIntegrators[] = {"generalized-alpha", "midpoint", "rk4", "dopri5"};
  std::cout << scene_file << ": " << model.elements().size() << " elements, " << scene.bodies.size() << " bodies, "
            << model.num_dofs() << " dofs, " << system.constraints().num_rows() << " multipliers\n  "
            << kIntegrators[static_cast<int>(scene.dynamic.integrator)] << ": " << ancf::StatusName(summary.status)
            << (summary.message.empty() ? "" : " (" + summary.message + ")") << "\n  t = " << summary.time_reached
            << ", " << summary.steps << " steps (" << summary.rejected_steps << " rejected), " << summary.iterations
            << " Newton iterations (" << summary.factorizations << " factorizations), " << summary.wall_time_seconds * 1e3 << " ms\n  energy balance drift "
            << recorder.EnergyDrift() << " of the largest kinetic energy\n";
  if (!summary.warning.empty()) std::cout << "  warning: " << summary.warning << "\n";
  std::cout << "  results in " << directory << "/\n";
  return summary.usable() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  try {
    const std::string command = argv[1];
    if (command == "demo") return Demo();
    if (command == "static") return Static(argc, argv);
    if (command == "modes") return Modes(argc, argv);
    if (command == "dynamic") return Dynamic(argc, argv);
    std::fprintf(stderr, "error: unknown command \"%s\"\n\n%s", argv[1], kUsage);
    return 2;
  } catch (const ancf::InputError& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "error: out of memory (the scene is too large for this machine)\n");
    return 2;
  } catch (const std::exception& error) {  // e.g. a result file that cannot be written
    std::fprintf(stderr, "error: %s\n", error.what());
    return 1;
  }
}
