#include "cli/analysis_runs.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <iostream>
#include <new>
#include <stdexcept>

#include "cli/interrupt.h"
#include "cli/progress.h"

namespace ancf::cli {
namespace {

using ancf::Analysis;

void PrintTracked(const ancf::Model& model, const ancf::StaticResults& results) {
  for (const ancf::NodeHistory& h : results.tracked) {
    std::cout << "  " << model.beams()[h.node.beam].name << " node " << h.node.node << ": displacement ("
              << h.displacement.back().x() << ", " << h.displacement.back().y() << "), rotation " << h.rotation.back()
              << " rad\n";
  }
}

// What long solves report to: progress, and the stop a signal asks for.
class Monitor {
 public:
  explicit Monitor(bool quiet) : progress_(quiet) {}
  Progress& progress() { return progress_; }
  // @throws StopRun when a signal asked the run to stop.
  void Check() {
    if (const int signal = InterruptSignal()) {
      stopped_by_ = signal;
      throw ancf::StopRun{std::string("interrupted by ") + SignalName(signal)};
    }
  }
  bool stopped() const { return stopped_by_ != 0; }
  // The outcome of a solve that reached its end (`usable`) or stopped.
  Outcome Ended(bool usable) const {
    if (stopped_by_ == 0) return {usable ? 0 : 1, ancf::RunFolder::End::kFinished, ""};
    return {128 + stopped_by_, ancf::RunFolder::End::kInterrupted,
            std::string("stopped by ") + SignalName(stopped_by_) + "; the results computed until then are written"};
  }

 private:
  Progress progress_;
  int stopped_by_ = 0;
};

std::string Printf(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Printf(const char* format, ...) {
  char text[256];
  va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof text, format, args);
  va_end(args);
  return text;
}

// The load path, reporting each converged step and, within a long step, its iterations.
ancf::StaticSummary SolveStatic(const ancf::Model& model, const ancf::StaticOptions& options, Monitor* monitor) {
  Progress& progress = monitor->progress();
  int step = 0;
  double reached = 0;
  // The bar shows lambda's way to its target; an arc-length path may go back, so it shows the
  // farthest lambda reached (the step count and lambda are in the text).
  const bool arc = options.control == ancf::StaticOptions::Control::kArcLength;
  const double target = arc ? options.arc_length.target_load_factor : 1.0;
  const ancf::StaticSummary summary = ancf::SolveStatic(
      model, options,
      [&](const ancf::PathPoint& point) {
        reached = std::max(reached, std::min(1.0, point.load_factor / target));
        progress.Show(
            Printf("static: step %d at load factor %.6g: %d iterations, residual %.3g%s", ++step, point.load_factor,
                   point.iterations, point.residual_norm, point.negative_pivots > 0 ? ", unstable" : ""),
            reached, true);
        monitor->Check();
      },
      [&](const ancf::IterationReport& report) {
        if (progress.Due(reached, false)) {
          progress.Show(Printf("static: load factor %.6g, iteration %d, residual %.3g", report.load_factor,
                               report.iteration, report.residual_norm),
                        reached, false);
        }
        monitor->Check();
      });
  progress.Done();
  return summary;
}

// Steps: solve the load path, write, report.
Outcome RunStatic(const ancf::Scene& scene, const std::string& scene_file, const std::string& directory,
                  Monitor* monitor) {
  const ancf::Model& model = scene.model;
  const ancf::StaticSummary summary = SolveStatic(model, scene.analysis.statics, monitor);
  const ancf::StaticResults results = ancf::ComputeResults(model, scene.output.nodes, summary);
  ancf::WriteStaticResults(model, scene.output, summary, results, directory);
  std::cout << scene_file << ": " << model.elements().size() << " elements, " << model.num_dofs() << " dofs\n"
            << summary.BriefReport() << "\n";
  std::cout.precision(10);
  PrintTracked(model, results);
  if (model.driven()) std::cout << "  reaction at the driven coordinate: " << summary.path.back().reaction << "\n";
  std::cout << "  results in " << directory << "/\n";
  return monitor->Ended(summary.usable());
}

// Each phase of an eigen-solve as a milestone, its Lanczos steps now and then; the stop a
// signal asks for.
ancf::EigenObserver EigenObserver(const char* what, int dofs, Monitor* monitor) {
  return [=](const ancf::EigenProgress& p) {
    monitor->progress().Show(Printf("%s: %s of %d dofs, %d factorizations, %ld Lanczos steps", what, p.phase.c_str(),
                                    dofs, p.factorizations, p.operations),
                             -1, p.phase != "lanczos");
    monitor->Check();
  };
}

void PrintModes(const ancf::Modes& modes, int count) {
  std::cout.precision(10);
  for (int k = 0; k < count; ++k) {
    std::cout << "  mode " << k + 1 << ": omega " << modes.omega(k) << " rad/time, " << modes.omega(k) / (2 * M_PI)
              << " cycles/time";
    if (modes.kinds[k] == ancf::ModeKind::kUnstable) {
      std::cout << "  UNSTABLE (omega^2 = " << modes.omega_squared(k) << "): the state is not stable";
    } else if (modes.kinds[k] == ancf::ModeKind::kRigidBody) {
      std::cout << "  zero energy: a rigid-body motion";
    } else if (modes.kinds[k] == ancf::ModeKind::kMechanism) {
      std::cout << "  zero energy: a mechanism";
    }
    std::cout << "\n";
  }
}

// Steps: reach the state (the load path if the model has loads), compute the modes about it
// (about the last converged state when the path stopped early: exit 1), write, report.
Outcome RunModes(const ancf::Scene& scene, const std::string& scene_file, const std::string& directory,
                 Monitor* monitor) {
  const ancf::Model& model = scene.model;
  ancf::StaticSummary summary;
  if (model.loads().empty()) {
    summary.status = ancf::SolveStatus::kConverged;
    summary.solver = "none (unloaded reference)";
    summary.path.push_back({0.0, 0, 0.0, model.ReferenceDofs()});
  } else {
    summary = SolveStatic(model, scene.analysis.statics, monitor);
    ancf::WriteStaticResults(model, scene.output, summary, ancf::ComputeResults(model, scene.output.nodes, summary),
                             directory);
    std::cout << summary.BriefReport() << "\n";
    // A path that stopped early still ends at an equilibrium: the modes are about it (and the
    // report says so); a stop asked for by a signal ends the run here.
    if (monitor->stopped()) return monitor->Ended(false);
  }
  try {
    monitor->Check();
  } catch (const ancf::StopRun&) {
    return monitor->Ended(false);
  }
  ancf::EigenOptions options;
  options.count = scene.analysis.modes;
  options.method = scene.analysis.eigen_method;
  options.observer = EigenObserver("modes", model.num_dofs(), monitor);
  ancf::Modes modes;
  try {
    modes = ancf::ComputeModes(model, summary.q(), summary.load_factor, options);
  } catch (const ancf::StopRun&) {
    monitor->progress().Done();
    return monitor->Ended(false);
  }
  monitor->progress().Show("modes: writing", 1, true);
  monitor->progress().Done();
  const int count = static_cast<int>(modes.omega.size());
  ancf::WriteModes(model, summary, modes, count, modes.warning, directory);
  if (scene.output.vtk) ancf::WriteModeSeries(model, summary, modes, count, directory);
  std::cout << scene_file << ": " << model.num_dofs() << " dofs (" << modes.method << " eigen-solve), modes "
            << ancf::ModesStateDescription(model, summary) << "; " << modes.unstable << " unstable modes\n";
  PrintModes(modes, count);
  if (!modes.warning.empty()) std::cout << "  warning: " << modes.warning << "\n";
  std::cout << "  results in " << directory << "/\n";
  return monitor->Ended(summary.usable());
}

// The model with every load, and a driven coordinate's travel, scaled by `factor`: its path
// from 0 to 1 is the original's from 0 to `factor`.
ancf::Model ScaledLoads(const ancf::Model& model, double factor) {
  ancf::ModelSpec spec = model.spec();
  for (ancf::LoadSpec& load : spec.loads) {
    load.value *= factor;
    load.moment *= factor;
  }
  if (spec.driven) {
    const double reference = model.reference()(model.RawIndex(spec.driven->node, spec.driven->coordinate));
    spec.driven->target = reference + factor * (spec.driven->target - reference);
  }
  return ancf::Model::Build(spec);
}

// The base state of a buckling analysis: the reference, or the load path to the preload (the
// scaled model's path, its load factors mapped back).
ancf::StaticSummary BaseState(const ancf::Scene& scene, const std::string& directory, Monitor* monitor) {
  const ancf::Model& model = scene.model;
  const double preload = scene.analysis.preload;
  ancf::StaticSummary summary;
  if (preload == 0) {
    summary.status = ancf::SolveStatus::kConverged;
    summary.solver = "none (unloaded reference)";
    summary.path.push_back({0.0, 0, 0.0, model.ReferenceDofs()});
    return summary;
  }
  const ancf::Model scaled = ScaledLoads(model, preload);
  summary = SolveStatic(scaled, scene.analysis.statics, monitor);
  for (ancf::PathPoint& point : summary.path) point.load_factor *= preload;
  summary.load_factor *= preload;
  ancf::WriteStaticResults(model, scene.output, summary, ancf::ComputeResults(model, scene.output.nodes, summary),
                           directory);
  std::cout << summary.BriefReport() << "\n";
  return summary;
}

// Steps: reach the base state (the path to the preload), compute the buckling factors about
// it, write, report.
Outcome RunBuckling(const ancf::Scene& scene, const std::string& scene_file, const std::string& directory,
                    Monitor* monitor) {
  const ancf::Model& model = scene.model;
  const ancf::StaticSummary summary = BaseState(scene, directory, monitor);
  if (monitor->stopped()) return monitor->Ended(false);  // else about the last converged state
  ancf::BucklingOptions options;
  options.count = scene.analysis.modes;
  options.method = scene.analysis.eigen_method;
  options.observer = EigenObserver("buckling", model.num_dofs(), monitor);
  ancf::Buckling buckling;
  try {
    monitor->Check();
    buckling = ancf::ComputeBuckling(model, summary.q(), summary.load_factor, options);
  } catch (const ancf::StopRun&) {
    monitor->progress().Done();
    return monitor->Ended(false);
  }
  monitor->progress().Show("buckling: writing", 1, true);
  monitor->progress().Done();
  ancf::WriteBuckling(model, summary, buckling, scene.output.vtk, directory);
  std::cout << scene_file << ": " << model.num_dofs() << " dofs (" << buckling.method
            << " eigen-solve), linear buckling " << ancf::ModesStateDescription(model, summary) << "\n";
  std::cout.precision(10);
  for (Eigen::Index k = 0; k < buckling.factors.size(); ++k) {
    std::cout << "  mode " << k + 1 << ": buckling load factor " << buckling.load_factors(k) << " (mu "
              << buckling.factors(k) << ")\n";
  }
  if (!buckling.warning.empty()) std::cout << "  warning: " << buckling.warning << "\n";
  std::cout << "  results in " << directory << "/\n";
  return monitor->Ended(summary.usable());
}

// Steps: integrate (recording each sample, reporting progress), write, report.
Outcome RunDynamic(const ancf::Scene& scene, const std::string& scene_file, const std::string& directory,
                   Monitor* monitor) {
  const ancf::Model& model = scene.model;
  const ancf::DynamicOptions& options = scene.analysis.dynamic;
  ancf::DynamicRecorder recorder(model, scene.output, directory);
  Progress& progress = monitor->progress();
  const auto start = std::chrono::steady_clock::now();
  int tenths = 0, steps = 0;
  ancf::DynamicSummary summary;
  try {
    summary = ancf::Integrate(model, options, scene.analysis.initial, [&](const ancf::DynamicState& state) {
      recorder.Observe(state);
      const double fraction = state.t / options.end_time;
      const bool milestone = fraction >= (tenths + 1) / 10.0 * (1 - 1e-12);
      if (milestone) tenths = static_cast<int>(std::floor(fraction * 10 * (1 + 1e-12)));
      ++steps;
      if (progress.Due(fraction, milestone)) {  // the line is formatted only when it is shown
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        progress.Show(
            Printf("dynamic: t = %.6g of %.6g, %d steps, %.1f s, about %.1f s left", state.t, options.end_time,
                   steps - 1, elapsed, fraction > 0 ? elapsed * (1 - fraction) / fraction : 0.0),
            fraction, milestone);
      }
      monitor->Check();
    });
  } catch (const std::bad_alloc&) {
    summary.message = "out of memory during the run";
  }
  progress.Done();
  recorder.Write(summary, options);
  std::cout << scene_file << ": " << model.elements().size() << " elements, " << model.bodies().size() << " bodies, "
            << model.num_dofs() << " dofs, " << ancf::MultiplierNames(model).size() << " multipliers\n  "
            << ancf::IntegratorName(options.integrator) << ": " << ancf::StatusName(summary.status)
            << (summary.message.empty() ? "" : " (" + summary.message + ")") << "\n  t = " << summary.time_reached
            << ", " << summary.steps << " steps (" << summary.rejected_steps << " rejected"
            << (summary.energy_rejected_steps > 0
                    ? ", " + std::to_string(summary.energy_rejected_steps) + " for an energy jump"
                    : std::string())
            << "; " << (summary.error_controlled ? "error-controlled" : "fixed") << " step " << summary.smallest_step
            << " to " << summary.largest_step << "), " << summary.iterations << " Newton iterations ("
            << summary.factorizations << " factorizations), " << summary.wall_time_seconds * 1e3
            << " ms\n  energy balance drift " << summary.energy_drift << " of the largest kinetic energy\n";
  if (!summary.warning.empty()) std::cout << "  warning: " << summary.warning << "\n";
  std::cout << "  results in " << directory << "/\n";
  if (!recorder.output_error().empty()) return {3, ancf::RunFolder::End::kOutputError, recorder.output_error()};
  return monitor->Ended(summary.usable());
}

}  // namespace

Outcome RunAnalysis(const ancf::Scene& scene, const std::string& scene_file, const std::string& directory, bool quiet) {
  Monitor monitor(quiet);
  try {
    switch (scene.analysis.type) {
      case Analysis::Type::kStatic: return RunStatic(scene, scene_file, directory, &monitor);
      case Analysis::Type::kModes: return RunModes(scene, scene_file, directory, &monitor);
      case Analysis::Type::kBuckling: return RunBuckling(scene, scene_file, directory, &monitor);
      case Analysis::Type::kDynamic: return RunDynamic(scene, scene_file, directory, &monitor);
    }
  } catch (const ancf::InputError& error) {  // found only once the run started (e.g. its start)
    std::fprintf(stderr, "error: %s\n", error.what());
    return {2, ancf::RunFolder::End::kBadInput, error.what()};
  } catch (const std::bad_alloc&) {
    std::fputs("error: out of memory (the scene is too large for this machine)\n", stderr);
    return {2, ancf::RunFolder::End::kBadInput, "out of memory (the scene is too large for this machine)"};
  } catch (const std::runtime_error& error) {  // a result file that cannot be written
    std::fprintf(stderr, "error: %s\n", error.what());
    return {3, ancf::RunFolder::End::kOutputError, error.what()};
  }
  return {};
}

}  // namespace ancf::cli
