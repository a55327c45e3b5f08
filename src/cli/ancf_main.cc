// ancf: command-line front end of the planar ANCF toolkit, a client of the library like
// any other program: read the scene, build the model, hand each part of the scene to the
// solver or writer that takes it.
//
//   ancf run SCENE.json [-o DIR]      the scene's analysis (static, modes, buckling or dynamic)
//   ancf static|modes|buckling|dynamic SCENE.json [-o DIR]
//                                     the same, insisting on that analysis type
//   ancf demo                         mass matrix and element energy / force / stiffness of
//                                     a deformed element for every formulation
//   ancf --version, ancf --help, ancf <command> --help
//
// Exit status (docs/results-folder.md): 0 converged; 1 the solve stopped early (its results,
// complete for the part computed, are written); 2 bad input, "error: <path>: <problem>"
// (nothing was run, unless summary.json says "bad_input"); 3 a result file could not be
// written (summary.json names it and the system's reason); 130 / 143 stopped by SIGINT /
// SIGTERM, the results so far written and marked "interrupted".

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <new>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

#include <Eigen/Core>

#include <ancf/ancf.h>

#include "cli/analysis_runs.h"
#include "cli/interrupt.h"

namespace {

using ancf::Analysis;

constexpr const char* kUsage =
    "usage: ancf <command> [options]\n"
    "\n"
    "commands:\n"
    "  run SCENE.json [-o DIR]      the scene's analysis, by its \"analysis\".\"type\":\n"
    "                               static (summary.json, shape.csv, load_path.csv), modes\n"
    "                               (modes.csv, mode_shapes.csv, modes.json), buckling\n"
    "                               (buckling.csv, buckling_shapes.csv, buckling.json) or dynamic\n"
    "                               (time_series.csv, summary.json, vtk/); results in DIR\n"
    "                               (default: SCENE.out next to the scene)\n"
    "  static SCENE.json [-o DIR]   the same, for a scene whose analysis is \"static\"\n"
    "  modes SCENE.json [-o DIR]    ... \"modes\"\n"
    "  buckling SCENE.json [-o DIR] ... \"buckling\"\n"
    "  dynamic SCENE.json [-o DIR]  ... \"dynamic\"\n"
    "  plot DIR                     PNGs of a run's output folder, written into it (the\n"
    "                               Python package: ancf.plot)\n"
    "  demo                         mass matrix and energy / force / stiffness of a deformed\n"
    "                               element, for every formulation\n"
    "  --version                    the version\n"
    "  --help                       this text (ancf <command> --help: that command's)\n"
    "\n"
    "options of the scene commands: -o DIR, --quiet (no progress on stderr)\n"
    "\n"
    "exit status: 0 converged, 1 stopped early (results written), 2 bad input,\n"
    "3 results not written in full, 130/143 interrupted by SIGINT/SIGTERM (results written)\n"
    "results folder: docs/results-folder.md\n"
    "scene format: docs/scene-format.md\n";

constexpr const char* kSceneCommandUsage =
    "usage: ancf %s SCENE.json [-o DIR | --output DIR] [--quiet]\n"
    "\n"
    "%s\n"
    "Options may come in any order. Results go to DIR (default: SCENE.out next to the scene),\n"
    "which the run owns: it is locked, replaced whole, and its summary.json says how the run\n"
    "ended. Progress goes to stderr (--quiet: none). Exit status: 0 converged, 1 stopped early\n"
    "(results written), 2 bad input, 3 results not written in full, 130/143 interrupted.\n";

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
  std::cout << "Element: l = " << p.length << ", EA = " << p.EA << ", EI = " << p.EI << ", rhoA = " << p.rhoA
            << "\n\nMass matrix M (Eq. 8):\n"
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
    std::cout << "\n"
              << formulation << " (" << rule << "): " << element.kernels().title << "\n  strain energy U = " << U
              << "\n  internal force dU/de:\n"
              << force.transpose().format(fmt) << "\n  tangent stiffness d2U/de2:\n"
              << stiffness.format(fmt) << "\n";
  }
  return 0;
}

// "ancf <command> SCENE.json [-o DIR]", options in any order.
struct Arguments {
  std::string scene_file;
  std::string directory;  // default: SCENE.out next to the scene
  bool help = false;
  bool quiet = false;
};

Arguments ParseArguments(const std::vector<std::string>& args) {
  Arguments parsed;
  for (size_t k = 0; k < args.size(); ++k) {
    const std::string& arg = args[k];
    if (arg == "-h" || arg == "--help") {
      parsed.help = true;
    } else if (arg == "-q" || arg == "--quiet") {
      parsed.quiet = true;
    } else if (arg == "-o" || arg == "--output") {
      if (k + 1 == args.size()) throw ancf::InputError("command line", arg + " needs a directory");
      parsed.directory = args[++k];
    } else if (!arg.empty() && arg[0] == '-') {
      throw ancf::InputError("command line", "unknown option \"" + arg + "\"");
    } else if (parsed.scene_file.empty()) {
      parsed.scene_file = arg;
    } else {
      throw ancf::InputError("command line", "unexpected argument \"" + arg + "\" (one scene file per run)");
    }
  }
  if (parsed.help) return parsed;
  if (parsed.scene_file.empty()) throw ancf::InputError("command line", "a scene file is required");
  if (parsed.directory.empty()) {
    const size_t dot = parsed.scene_file.rfind(".json");
    parsed.directory = (dot == std::string::npos ? parsed.scene_file : parsed.scene_file.substr(0, dot)) + ".out";
  }
  return parsed;
}

std::string CommandLine(const std::string& command, const std::vector<std::string>& args) {
  std::string line = "ancf " + command;
  for (const std::string& arg : args) line += " " + arg;
  return line;
}

// "run" takes any analysis; "static", "modes", "buckling" and "dynamic" insist on theirs.
int RunScene(const std::string& command, const std::vector<std::string>& args) {
  const auto names = std::begin(ancf::kAnalysisNames);
  const auto found = std::find(names, std::end(ancf::kAnalysisNames), command);
  const Arguments parsed = ParseArguments(args);
  if (parsed.help) {
    const std::string what = command == "run" ? "Runs the scene's analysis, whatever its type."
                                              : "Runs a scene whose analysis type is \"" + command + "\".";
    std::printf(kSceneCommandUsage, command.c_str(), what.c_str());
    return 0;
  }
  ancf::cli::InstallInterruptHandlers();
  const ancf::Scene scene = ancf::ReadSceneFile(parsed.scene_file);
  const Analysis::Type type = scene.analysis.type;
  if (found != std::end(ancf::kAnalysisNames) && static_cast<int>(type) != found - names) {
    throw ancf::InputError("analysis.type", "ancf " + command + " needs \"" + command + "\", got \"" +
                                                ancf::kAnalysisNames[static_cast<int>(type)] +
                                                "\" (ancf run takes any)");
  }
  // What statics refuses is refused before the folder is touched.
  if (type == Analysis::Type::kStatic || type == Analysis::Type::kBuckling ||
      (type == Analysis::Type::kModes && !scene.model.loads().empty())) {
    scene.model.RequireStatic();
  }
  // Interrupted while reading: the folder stays as it was.
  if (const int signal = ancf::cli::InterruptSignal()) return 128 + signal;
  ancf::RunFolder folder(parsed.directory, CommandLine(command, args));
  const ancf::cli::Outcome outcome = ancf::cli::RunAnalysis(scene, parsed.scene_file, parsed.directory, parsed.quiet);
  folder.Finish(outcome.end, outcome.detail, outcome.exit_code);
  return outcome.exit_code;
}

// "ancf plot DIR": runs `python3 -m ancf.plot DIR` with the package found beside this tool
// (installed) or in the build tree. Returns only when it cannot be started.
int Plot(const std::vector<std::string>& args) {
#ifdef ANCF_PYTHON_EXECUTABLE
  char self[4096];
  const ssize_t length = ::readlink("/proc/self/exe", self, sizeof self - 1);
  std::string path = ANCF_PYTHON_BUILD_DIR;
  if (length > 0) {
    const std::string exe(self, static_cast<size_t>(length));
    path = exe.substr(0, exe.rfind('/')) + "/../" + ANCF_PYTHON_INSTALL_DIR + ":" + path;
  }
  if (const char* existing = std::getenv("PYTHONPATH")) path += std::string(":") + existing;
  ::setenv("PYTHONPATH", path.c_str(), 1);
  std::vector<const char*> argv = {ANCF_PYTHON_EXECUTABLE, "-m", "ancf.plot"};
  for (const std::string& arg : args) argv.push_back(arg.c_str());
  argv.push_back(nullptr);
  ::execv(ANCF_PYTHON_EXECUTABLE, const_cast<char* const*>(argv.data()));
  std::fprintf(stderr, "error: cannot start %s: %s\n", ANCF_PYTHON_EXECUTABLE, std::strerror(errno));
#else
  (void)args;
  std::fputs("error: this ancf was built without the Python package (ANCF_BUILD_PYTHON)\n", stderr);
#endif
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + std::min(argc, 1), argv + argc);
  if (args.empty()) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const std::string& command = args[0];
  if (command == "--help" || command == "-h") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (command == "--version") {
    std::printf("ancf %s\n", ANCF_VERSION_STRING);
    return 0;
  }
  try {
    if (command == "demo") return Demo();
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    if (command == "plot") return Plot(rest);
    if (command == "run" || command == "static" || command == "modes" || command == "buckling" ||
        command == "dynamic") {
      return RunScene(command, rest);
    }
    std::fprintf(stderr, "error: unknown command \"%s\"\n\n%s", command.c_str(), kUsage);
    return 2;
  } catch (const ancf::InputError& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "error: out of memory (the scene is too large for this machine)\n");
    return 2;
  } catch (const std::exception& error) {  // e.g. the final summary cannot be written
    std::fprintf(stderr, "error: %s\n", error.what());
    return 3;
  }
}
