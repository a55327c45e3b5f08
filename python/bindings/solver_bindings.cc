// The solvers: options as attribute classes, and solves that release the GIL and return
// their summary fields with NumPy arrays (the Python wrappers in ancf/__init__.py make result
// objects of them). Static and dynamic solves check for Ctrl-C (after each converged load
// step, after each accepted time step; ten times a second at most) and stop, keeping what
// they computed.

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <ancf/io/dynamic_output.h>
#include <ancf/io/scene.h>
#include <ancf/solvers/buckling.h>
#include <ancf/solvers/modes.h>
#include <ancf/solvers/static_solver.h>
#include <ancf/solvers/time_integration.h>

#include "bindings.h"

namespace py = pybind11;

namespace ancf::python {
namespace {

constexpr const char* kSolvers[] = {"newton", "ceres"};
constexpr const char* kControls[] = {"load", "arc_length"};  // StaticOptions::Control order

void BindOptions(py::module_& m) {
  py::class_<StaticOptions>(m, "StaticOptions", "Load path and equilibrium iteration (docs/static-solver.md).")
      .def(py::init<>())
      .def(py::init<const StaticOptions&>(), py::arg("other"), "A copy.")
      .def_property(
          "solver", [](const StaticOptions& o) { return kSolvers[static_cast<int>(o.solver)]; },
          [](StaticOptions& o, const std::string& name) {
            o.solver = static_cast<StaticOptions::Solver>(Choice(name, kSolvers, "static_options.solver"));
          })
      .def_readwrite("load_factors", &StaticOptions::load_factors)
      .def_readwrite("load_steps", &StaticOptions::load_steps)
      .def_readwrite("min_step", &StaticOptions::min_step)
      .def_readwrite("max_iterations", &StaticOptions::max_iterations)
      .def_readwrite("tolerance", &StaticOptions::tolerance)
      .def_property(
          "control", [](const StaticOptions& o) { return kControls[static_cast<int>(o.control)]; },
          [](StaticOptions& o, const std::string& name) {
            o.control = static_cast<StaticOptions::Control>(Choice(name, kControls, "static_options.control"));
          },
          "\"load\" (load_steps or load_factors) or \"arc_length\" (docs/static-solver.md, \"Arc length\")")
      .def_readwrite("arc_length", &StaticOptions::arc_length)
      .def("validate", [](const StaticOptions& o) { o.Validate(); });
  py::class_<ArcLengthOptions>(m, "ArcLengthOptions", "Where an arc-length path stops (docs/scene-format.md).")
      .def(py::init<>())
      .def_readwrite("target_load_factor", &ArcLengthOptions::target_load_factor)
      .def_readwrite("max_steps", &ArcLengthOptions::max_steps)
      .def_readwrite("max_path_length", &ArcLengthOptions::max_path_length)
      .def_readwrite("max_step", &ArcLengthOptions::max_step);
  py::class_<DampingOptions>(m, "DampingOptions")
      .def(py::init<>())
      .def_readwrite("strain_rate", &DampingOptions::strain_rate)
      .def_readwrite("mass_proportional", &DampingOptions::mass_proportional);
  py::class_<DynamicOptions>(m, "DynamicOptions", "Time integration (docs/dynamics.md).")
      .def(py::init<>())
      .def(py::init<const DynamicOptions&>(), py::arg("other"), "A copy.")
      .def_property(
          "integrator", [](const DynamicOptions& o) { return std::string(IntegratorName(o.integrator)); },
          [](DynamicOptions& o, const std::string& name) {
            o.integrator =
                static_cast<DynamicOptions::Integrator>(Choice(name, kIntegratorNames, "dynamic_options.integrator"));
          })
      .def_property(
          "step_control", [](const DynamicOptions& o) { return std::string(StepControlName(o.step_control)); },
          [](DynamicOptions& o, const std::string& name) {
            o.step_control = static_cast<DynamicOptions::StepControl>(
                Choice(name, kStepControlNames, "dynamic_options.step_control"));
          })
      .def_readwrite("end_time", &DynamicOptions::end_time)
      .def_readwrite("time_step", &DynamicOptions::time_step)
      .def_readwrite("min_time_step", &DynamicOptions::min_time_step)
      .def_readwrite("max_time_step", &DynamicOptions::max_time_step)
      .def_readwrite("rho_infinity", &DynamicOptions::rho_infinity)
      .def_readwrite("numerical_dissipation", &DynamicOptions::numerical_dissipation)
      .def_readwrite("max_iterations", &DynamicOptions::max_iterations)
      .def_readwrite("tolerance", &DynamicOptions::tolerance)
      .def_readwrite("relative_tolerance", &DynamicOptions::relative_tolerance)
      .def_readwrite("absolute_tolerance", &DynamicOptions::absolute_tolerance)
      .def_readwrite("max_steps", &DynamicOptions::max_steps)
      .def_readwrite("modified_newton", &DynamicOptions::modified_newton)
      .def_readwrite("output_interval", &DynamicOptions::output_interval)
      .def_readwrite("damping", &DynamicOptions::damping)
      .def("validate", [](const DynamicOptions& o) { o.Validate(); });
  py::class_<InitialMotion>(m, "InitialMotion", "A rigid initial velocity field: velocity + angular velocity.")
      .def(py::init<>())
      .def_readwrite("velocity", &InitialMotion::velocity)
      .def_readwrite("angular_velocity", &InitialMotion::angular_velocity)
      .def_readwrite("center", &InitialMotion::center);
}

// The path as NumPy: load factors, dofs and raw coordinates per point, reactions.
py::dict StaticResult(const Model& model, const StaticSummary& s) {
  const Eigen::Index points = static_cast<Eigen::Index>(s.path.size());
  Eigen::VectorXd factors(points), reactions(points);
  Eigen::MatrixXd q(points, model.num_dofs()), x(points, model.num_raw());
  Eigen::VectorXi iterations(points), negative_pivots(points);
  Eigen::VectorXd path_length(points);
  for (Eigen::Index k = 0; k < points; ++k) {
    const PathPoint& p = s.path[k];
    factors(k) = p.load_factor;
    reactions(k) = p.reaction;
    iterations(k) = p.iterations;
    negative_pivots(k) = p.negative_pivots;
    path_length(k) = p.path_length;
    q.row(k) = p.q.transpose();
    x.row(k) = model.Expand(p.q, p.load_factor).transpose();
  }
  py::dict d;
  d["status"] = StatusName(s.status);
  d["usable"] = s.usable();
  d["message"] = s.message;
  d["warning"] = s.warning;
  d["solver"] = s.solver;
  d["load_factor"] = s.load_factor;
  d["steps"] = s.steps;
  d["rejected_steps"] = s.rejected_steps;
  d["iterations"] = s.iterations;
  d["residual_norm"] = s.residual_norm;
  d["force_scale"] = s.force_scale;
  d["wall_time"] = s.wall_time_seconds;
  d["load_factors"] = factors;
  d["step_iterations"] = iterations;
  d["q"] = q;
  d["x"] = x;
  d["negative_pivots"] = negative_pivots;
  d["path_length"] = path_length;
  py::list critical;
  for (const CriticalPoint& c : s.critical_points) {
    py::dict point;
    point["kind"] = kCriticalPointNames[static_cast<int>(c.kind)];
    point["load_factor"] = c.load_factor;
    point["after_step"] = c.after;
    point["negative_pivots_before"] = c.negative_pivots_before;
    point["negative_pivots_after"] = c.negative_pivots_after;
    point["load_alignment"] = c.load_alignment;
    point["q"] = c.q;
    point["mode"] = c.mode;
    critical.append(point);
  }
  d["critical_points"] = critical;
  if (model.driven()) d["reactions"] = reactions;
  return d;
}

// Throws StopRun when Ctrl-C was pressed since the last check (at most ten checks a second):
// what long solves call from their observer, without the GIL.
class InterruptCheck {
 public:
  void operator()() {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      PyErr_Clear();
      interrupted = true;
      throw StopRun{"interrupted (Ctrl-C)"};
    }
  }
  bool interrupted = false;

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

py::dict SolveStaticPy(const Model& model, const StaticOptions& options) {
  StaticSummary summary;
  InterruptCheck check;
  {
    py::gil_scoped_release release;
    summary = SolveStatic(
        model, options, [&](const PathPoint&) { check(); }, [&](const IterationReport&) { check(); });
  }
  py::dict d = StaticResult(model, summary);
  d["interrupted"] = check.interrupted;
  return d;
}

// Shapes in raw coordinates, one column per mode: what plots and users read.
Eigen::MatrixXd RawShapes(const Model& model, const Eigen::MatrixXd& shapes) {
  Eigen::MatrixXd raw(model.num_raw(), shapes.cols());
  for (Eigen::Index k = 0; k < shapes.cols(); ++k) raw.col(k) = model.ExpandVelocity(shapes.col(k));  // T phi
  return raw;
}

py::dict ModesPy(const Model& model, const Eigen::VectorXd& q, double load_factor, int count,
                 const std::string& method) {
  EigenOptions options;
  options.count = count;
  options.method = static_cast<EigenMethod>(Choice(method, kEigenMethodNames, "method"));
  Modes modes;
  {
    py::gil_scoped_release release;
    modes = ComputeModes(model, q, load_factor, options);
  }
  py::dict d;
  d["omega"] = modes.omega;
  d["omega_squared"] = modes.omega_squared;
  py::list kinds;
  for (ModeKind kind : modes.kinds) kinds.append(kModeKindNames[static_cast<int>(kind)]);
  d["kinds"] = kinds;
  d["shapes"] = modes.shapes;
  d["raw_shapes"] = RawShapes(model, modes.shapes);
  d["unstable"] = modes.unstable;
  d["method"] = modes.method;
  d["warning"] = modes.warning;
  return d;
}

py::dict BucklingPy(const Model& model, const Eigen::VectorXd& q, double load_factor, int count,
                    const std::string& method) {
  BucklingOptions options;
  options.count = count;
  options.method = static_cast<EigenMethod>(Choice(method, kEigenMethodNames, "method"));
  Buckling b;
  {
    py::gil_scoped_release release;
    b = ComputeBuckling(model, q, load_factor, options);
  }
  py::dict d;
  d["base_load_factor"] = b.base_load_factor;
  d["factors"] = b.factors;
  d["load_factors"] = b.load_factors;
  d["shapes"] = b.shapes;
  d["raw_shapes"] = RawShapes(model, b.shapes);
  d["reversed"] = b.reversed;
  d["step"] = b.step;
  d["method"] = b.method;
  d["warning"] = b.warning;
  return d;
}

// A dynamic run recorded in memory (the CLI's columns), interruptible by Ctrl-C.
py::dict SimulatePy(const Model& model, const DynamicOptions& options, const InitialMotion& initial,
                    const std::vector<NodeRef>& nodes, const std::optional<OutputSpec>& spec) {
  OutputSpec output = spec.value_or(OutputSpec());
  if (!spec) output.nodes = nodes;
  DynamicRecorder recorder(model, output);
  DynamicSummary summary;
  Eigen::VectorXd q_last;
  InterruptCheck check;
  {
    py::gil_scoped_release release;
    summary = Integrate(model, options, initial, [&](const DynamicState& state) {
      recorder.Observe(state);
      q_last = state.q;
      check();
    });
  }
  const std::vector<std::vector<double>>& rows = recorder.rows();
  Eigen::MatrixXd table(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(recorder.columns().size()));
  for (size_t r = 0; r < rows.size(); ++r) {
    for (size_t c = 0; c < rows[r].size(); ++c) table(r, c) = rows[r][c];
  }
  py::dict d;
  d["status"] = StatusName(summary.status);
  d["usable"] = summary.usable();
  d["message"] = summary.message;
  d["warning"] = summary.warning;
  d["interrupted"] = check.interrupted;
  d["integrator"] = IntegratorName(options.integrator);
  d["steps"] = summary.steps;
  d["rejected_steps"] = summary.rejected_steps;
  d["energy_rejected_steps"] = summary.energy_rejected_steps;
  d["step_control"] = summary.error_controlled ? "error" : "fixed";
  d["smallest_step"] = summary.smallest_step;
  d["largest_step"] = summary.largest_step;
  d["iterations"] = summary.iterations;
  d["factorizations"] = summary.factorizations;
  d["force_evaluations"] = summary.force_evaluations;
  d["omega_max"] = summary.omega_max;
  d["time_reached"] = summary.time_reached;
  d["wall_time"] = summary.wall_time_seconds;
  d["energy_drift"] = summary.energy_drift;
  d["linear_momentum_drift"] = summary.linear_momentum_drift;
  d["angular_momentum_drift"] = summary.angular_momentum_drift;
  d["columns"] = recorder.columns();
  d["table"] = table;
  d["q"] = q_last;
  return d;
}

}  // namespace

void BindSolvers(py::module_& m) {
  BindOptions(m);
  m.def("solve_static", &SolveStaticPy, py::arg("model"), py::arg("options") = StaticOptions(),
        "The static load path (releases the GIL).");
  m.def("compute_modes", &ModesPy, py::arg("model"), py::arg("q"), py::arg("load_factor") = 0.0, py::arg("count") = 0,
        py::arg("method") = "auto",
        "Vibration modes about the state (q, load factor): the `count` lowest (0: all); method auto, dense or "
        "sparse (docs/eigen-analyses.md).");
  m.def("compute_buckling", &BucklingPy, py::arg("model"), py::arg("q"), py::arg("load_factor") = 0.0,
        py::arg("count") = 4, py::arg("method") = "auto",
        "Linear buckling factors about the state (q, load factor) (docs/eigen-analyses.md).");
  m.def("simulate", &SimulatePy, py::arg("model"), py::arg("options") = DynamicOptions(),
        py::arg("initial") = InitialMotion(), py::arg("nodes") = std::vector<NodeRef>(), py::arg("output") = py::none(),
        "Time integration (releases the GIL; Ctrl-C stops it and keeps what was computed). `output` (a scene's "
        "OutputSpec: nodes, bodies, nodes in a body's frame) replaces `nodes`.");
}

}  // namespace ancf::python
