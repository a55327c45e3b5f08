// Models: the C++ ModelBuilder with Pythonic names and keyword arguments (the same checks and
// messages), the built Model, time functions (including Python callables), and scene files.

#include <array>
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <ancf/io/scene_reader.h>
#include <ancf/model/model_builder.h>

#include "bindings.h"

namespace py = pybind11;

namespace ancf::python {
namespace {

constexpr const char* kSupportTypes[] = {"clamp", "pin", "fixed"};
constexpr const char* kCoordinates[] = {"x", "y", "slope_x", "slope_y"};
constexpr const char* kLoadTypes[] = {"force", "moment", "follower", "distributed", "gravity"};
constexpr const char* kJointTypes[] = {"revolute", "rigid", "prismatic"};
constexpr const char* kBodyCoordinates[] = {"x", "y", "angle"};

// A Python callable f(t) -> f or (f, f', f'') as a custom time function. The solvers run
// without the GIL; each call takes it (about a microsecond, docs/python.md).
TimeFunction FromCallable(py::function fn) {
  TimeFunction out;
  out.type = TimeFunction::Type::kCustom;
  auto shared = std::make_shared<py::function>(std::move(fn));
  out.custom = [shared](double t) -> Eigen::Vector3d {
    py::gil_scoped_acquire gil;
    const py::object value = (*shared)(t);
    if (py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value)) {
      return {value.cast<double>(), 0, 0};
    }
    const auto triple = value.cast<std::array<double, 3>>();
    return {triple[0], triple[1], triple[2]};
  };
  // Release the callable with the GIL held, whatever thread drops the last copy.
  return out;
}

TimeFunction AsFunction(const py::object& object) {
  if (py::isinstance<TimeFunction>(object)) return object.cast<TimeFunction>();
  if (PyCallable_Check(object.ptr())) return FromCallable(object.cast<py::function>());
  throw InputError("time_function", "must be an ancf time function (ancf.ramp, ...) or a callable f(t)");
}

void BindTimeFunctions(py::module_& m) {
  py::class_<TimeFunction>(m, "TimeFunction", "A scalar function of time with exact f' and f''.")
      .def(
          "__call__", [](const TimeFunction& f, double t) { return f(t); }, py::arg("t"), "(f, f', f'') at t.");
  m.def(
      "constant",
      [](double value) {
        TimeFunction f;
        f.value = value;
        return f;
      },
      py::arg("value"));
  m.def(
      "ramp",
      [](double rate) {
        TimeFunction f;
        f.type = TimeFunction::Type::kRamp;
        f.rate = rate;
        return f;
      },
      py::arg("rate"));
  m.def(
      "spin_up",
      [](double speed, double time) {
        TimeFunction f;
        f.type = TimeFunction::Type::kSpinUp;
        f.speed = speed;
        f.time = time;
        return f;
      },
      py::arg("speed"), py::arg("time"), "Simo & Vu-Quoc's smooth spin-up to `speed` over `time`, then constant.");
  m.def(
      "harmonic",
      [](double amplitude, double frequency, double phase) {
        TimeFunction f;
        f.type = TimeFunction::Type::kHarmonic;
        f.amplitude = amplitude;
        f.frequency = frequency;
        f.phase = phase;
        return f;
      },
      py::arg("amplitude"), py::arg("frequency"), py::arg("phase") = 0.0);
  m.def(
      "table",
      [](const std::vector<Eigen::Vector2d>& points) {
        TimeFunction f;
        f.type = TimeFunction::Type::kTable;
        f.points = points;
        return f;
      },
      py::arg("points"), "Piecewise linear through (t, f) points, constant outside.");
}

void BindReferences(py::module_& m) {
  py::class_<NodeRef>(m, "Node", "A beam node: beam index and node index (0 .. elements).")
      .def_readonly("beam", &NodeRef::beam)
      .def_readonly("node", &NodeRef::node)
      .def("__repr__", [](const NodeRef& n) {
        return "Node(beam=" + std::to_string(n.beam) + ", node=" + std::to_string(n.node) + ")";
      });
  py::class_<PointRef>(m, "Point", "A point of a joint with multipliers: a beam node, a body point or the ground.");
  m.def(
      "node_point",
      [](const NodeRef& node) {
        PointRef p;
        p.kind = PointRef::Kind::kNode;
        p.node = node;
        return p;
      },
      py::arg("node"));
  m.def(
      "body_point",
      [](int body, const Eigen::Vector2d& point) {
        PointRef p;
        p.kind = PointRef::Kind::kBody;
        p.body = body;
        p.point = point;
        return p;
      },
      py::arg("body"), py::arg("point") = Eigen::Vector2d(0, 0), "A point of a body, in the body's frame.");
  m.def(
      "ground_point",
      [](const Eigen::Vector2d& point) {
        PointRef p;
        p.point = point;
        return p;
      },
      py::arg("point"), "A fixed point of the ground (global).");
}

// Which fields go together, as the scene reader checks them: points (and tangents) make a
// curve, radius and angle an arc, anything else a straight beam; the builder checks values.
BeamSpec BeamShape(const std::string& path, std::optional<Eigen::Vector2d> start,
                   std::optional<Eigen::Vector2d> direction, std::optional<Eigen::Vector2d> end,
                   std::optional<double> length, std::optional<double> radius, std::optional<double> angle,
                   std::optional<std::vector<Eigen::Vector2d>> points,
                   std::optional<std::vector<Eigen::Vector2d>> tangents) {
  BeamSpec beam;
  beam.start = start.value_or(Eigen::Vector2d::Zero());
  auto refuse = [&](bool given, const char* field, const char* shape) {
    if (given) throw InputError(path + "." + field, std::string("does not apply to ") + shape);
  };
  if (points || tangents) {
    if (!points || !tangents) throw InputError(path, "a curve needs both points and tangents");
    for (const auto& [given, field] : {std::pair{start.has_value(), "start"},
                                       {direction.has_value(), "direction"},
                                       {end.has_value(), "end"},
                                       {length.has_value(), "length"},
                                       {radius.has_value(), "radius"},
                                       {angle.has_value(), "angle"}}) {
      refuse(given, field, "a curve (its points and tangents give it)");
    }
    beam.shape = BeamSpec::Shape::kCurve;
    beam.points = *points;
    beam.tangents = *tangents;
    return beam;
  }
  if (radius || angle) {
    if (!radius || !angle || !direction) throw InputError(path, "an arc needs direction, radius and angle");
    refuse(end.has_value(), "end", "an arc");
    refuse(length.has_value(), "length", "an arc (radius |angle| is its length)");
    beam.shape = BeamSpec::Shape::kArc;
    beam.direction = *direction;
    beam.radius = *radius;
    beam.angle = *angle;
    return beam;
  }
  if (direction.has_value() == end.has_value()) throw InputError(path, "give direction or end, not both");
  if (end) {
    beam.direction = *end - beam.start;
    beam.length = beam.direction.stableNorm();
    if (length && std::abs(*length - beam.length) > 1e-12 * beam.length) {
      throw InputError(path + ".length", "disagrees with |end - start|");
    }
  } else {
    if (!length) throw InputError(path + ".length", "required with a direction");
    beam.direction = *direction;
    beam.length = *length;
  }
  return beam;
}

int AddBeam(ModelBuilder& b, const std::string& name, std::optional<Eigen::Vector2d> start,
            std::optional<Eigen::Vector2d> direction, std::optional<Eigen::Vector2d> end, std::optional<double> length,
            std::optional<double> radius, std::optional<double> angle,
            std::optional<std::vector<Eigen::Vector2d>> points, std::optional<std::vector<Eigen::Vector2d>> tangents,
            int elements, double EA, double EI, double rhoA, const std::string& formulation,
            const std::string& quadrature, double reference_strain, double reference_curvature) {
  const std::string path = "beams[" + std::to_string(b.spec().beams.size()) + "]";
  BeamSpec beam = BeamShape(path, start, direction, end, length, radius, angle, points, tangents);
  beam.name = name;
  beam.elements = elements;
  beam.section.EA = EA;
  beam.section.EI = EI;
  beam.section.rhoA = rhoA;
  beam.section.formulation = formulation;
  beam.section.quadrature = quadrature;
  beam.section.reference_strain = reference_strain;
  beam.section.reference_curvature = reference_curvature;
  return b.AddBeam(beam);
}

void AddLoad(ModelBuilder& b, const std::string& type, std::optional<NodeRef> node, std::optional<int> beam,
             const py::object& value, const py::object& time_function) {
  LoadSpec load;
  const std::string path = "loads[" + std::to_string(b.spec().loads.size()) + "]";
  load.type = static_cast<LoadSpec::Type>(Choice(type, kLoadTypes, path + ".type"));
  if (node) load.node = *node;
  if (beam) load.beam = *beam;
  if (load.type == LoadSpec::Type::kMoment) {
    load.moment = value.cast<double>();
  } else {
    load.value = value.cast<Eigen::Vector2d>();
  }
  if (!time_function.is_none()) load.function = AsFunction(time_function);
  b.AddLoad(load);
}

void AddJoint(ModelBuilder& b, const std::string& type, std::optional<std::array<NodeRef, 2>> nodes,
              std::optional<std::array<PointRef, 2>> points, std::optional<Eigen::Vector2d> axis) {
  const std::string path = "joints[" + std::to_string(b.spec().joints.size() + b.spec().point_joints.size()) + "]";
  const int kind = Choice(type, kJointTypes, path + ".type");
  if (nodes.has_value() == points.has_value()) throw InputError(path, "give nodes or points, not both");
  if (nodes) {
    if (kind == 2) throw InputError(path + ".type", "a prismatic joint takes points");
    JointSpec joint;
    joint.type = static_cast<JointSpec::Type>(kind);
    joint.a = (*nodes)[0];
    joint.b = (*nodes)[1];
    b.AddJoint(joint);
    return;
  }
  PointJointSpec joint;
  joint.type = static_cast<PointJointSpec::Type>(kind);
  joint.a = (*points)[0];
  joint.b = (*points)[1];
  if (axis) joint.axis = *axis;
  b.AddJoint(joint);
}

void BindBuilder(py::module_& m) {
  py::class_<ModelBuilder>(m, "ModelBuilder", R"(Builds a Model item by item (the C++ ModelBuilder).

Each add_* checks its item at once and raises InputError naming it ("beams[2].EI: must be >= 0,
got -1"), as a scene file's reader does. add_beam and add_body return the item's index; start,
end and node return node references for supports, loads and joints.)")
      .def(py::init<>())
      .def("add_beam", &AddBeam, py::arg("name"), py::arg("start") = py::none(), py::arg("direction") = py::none(),
           py::arg("end") = py::none(), py::arg("length") = py::none(), py::arg("radius") = py::none(),
           py::arg("angle") = py::none(), py::arg("points") = py::none(), py::arg("tangents") = py::none(),
           py::arg("elements") = 1, py::arg("EA"), py::arg("EI"), py::arg("rhoA") = 0.0,
           py::arg("formulation") = "chord_frame", py::arg("quadrature") = "", py::arg("reference_strain") = 0.0,
           py::arg("reference_curvature") = 0.0)
      .def(
          "add_body",
          [](ModelBuilder& b, const std::string& name, const Eigen::Vector2d& position, double angle, double mass,
             double inertia) {
            BodySpec body;
            body.name = name;
            body.position = position;
            body.angle = angle;
            body.mass = mass;
            body.inertia = inertia;
            return b.AddBody(body);
          },
          py::arg("name"), py::arg("position"), py::arg("angle") = 0.0, py::arg("mass"), py::arg("inertia"))
      .def(
          "add_support",
          [](ModelBuilder& b, const std::string& type, const NodeRef& node,
             const std::vector<std::string>& coordinates) {
            SupportSpec support;
            const std::string path = "supports[" + std::to_string(b.spec().supports.size()) + "]";
            support.type = static_cast<SupportSpec::Type>(Choice(type, kSupportTypes, path + ".type"));
            support.node = node;
            for (const std::string& c : coordinates) {
              support.coordinates.push_back(Choice(c, kCoordinates, path + ".coordinates"));
            }
            b.AddSupport(support);
          },
          py::arg("type"), py::arg("node"), py::arg("coordinates") = std::vector<std::string>())
      .def("add_load", &AddLoad, py::arg("type"), py::arg("node") = py::none(), py::arg("beam") = py::none(),
           py::arg("value"), py::arg("time_function") = py::none(),
           "force/follower: node, value (fx, fy); moment: node, value M; distributed: beam, value; "
           "gravity: value. time_function: an ancf time function or a callable f(t) (dynamics).")
      .def("add_joint", &AddJoint, py::arg("type"), py::arg("nodes") = py::none(), py::arg("points") = py::none(),
           py::arg("axis") = py::none())
      .def(
          "add_drive",
          [](ModelBuilder& b, int body, const std::string& coordinate, const py::object& function) {
            DriveSpec drive;
            const std::string path = "drives[" + std::to_string(b.spec().drives.size()) + "]";
            drive.body = body;
            drive.coordinate = Choice(coordinate, kBodyCoordinates, path + ".coordinate");
            drive.function = AsFunction(function);
            b.AddDrive(drive);
          },
          py::arg("body"), py::arg("coordinate") = "angle", py::arg("function"))
      .def(
          "drive_coordinate",
          [](ModelBuilder& b, const NodeRef& node, const std::string& coordinate, double target) {
            DrivenCoordinate driven;
            driven.node = node;
            driven.coordinate = Choice(coordinate, kCoordinates, "driven.coordinate");
            driven.target = target;
            b.DriveCoordinate(driven);
          },
          py::arg("node"), py::arg("coordinate"), py::arg("target"), "Displacement control of one coordinate.")
      .def(
          "start", [](const ModelBuilder& b, int beam) { return b.Start(beam); }, py::arg("beam"))
      .def(
          "end", [](const ModelBuilder& b, int beam) { return b.End(beam); }, py::arg("beam"))
      .def(
          "node", [](const ModelBuilder& b, int beam, int node) { return b.Node(beam, node); }, py::arg("beam"),
          py::arg("node"))
      .def("build", &ModelBuilder::Build, "The Model (InputError when the constraints conflict).");
}

void BindModelClass(py::module_& m) {
  py::class_<Model>(m, "Model", "A built model: beams meshed into elements, constraints eliminated.")
      .def_property_readonly("num_dofs", &Model::num_dofs)
      .def_property_readonly("num_elements", [](const Model& model) { return model.elements().size(); })
      .def_property_readonly("beam_names",
                             [](const Model& model) {
                               std::vector<std::string> names;
                               for (const BeamSpec& beam : model.beams()) names.push_back(beam.name);
                               return names;
                             })
      .def_property_readonly("body_names",
                             [](const Model& model) {
                               std::vector<std::string> names;
                               for (const BodySpec& body : model.bodies()) names.push_back(body.name);
                               return names;
                             })
      .def("beam_elements", [](const Model& model, int beam) { return model.beams().at(beam).elements; })
      .def_property_readonly("has_loads", [](const Model& model) { return !model.loads().empty(); })
      .def_property_readonly("reference", &Model::reference, "Reference raw coordinates (4 per node, 3 per body).")
      .def("reference_dofs", &Model::ReferenceDofs)
      .def("expand", &Model::Expand, py::arg("q"), py::arg("load_factor") = 1.0, "Raw coordinates x(q, load factor).")
      .def(
          "raw_index", [](const Model& model, int beam, int node) { return model.RawIndex(beam, node, 0); },
          py::arg("beam"), py::arg("node"), "Index of the node's x in the raw coordinates.")
      .def("body_raw_index", [](const Model& model, int body) { return model.BodyRawIndex(body, 0); });
}

// The parts of a scene file: the model, and the analysis and output it asks for.
void BindScene(py::module_& m) {
  py::class_<OutputSpec>(m, "OutputSpec")
      .def_readonly("nodes", &OutputSpec::nodes)
      .def_readonly("shape", &OutputSpec::shape)
      .def_readonly("load_path", &OutputSpec::load_path);
  py::class_<Analysis>(m, "Analysis")
      .def_property_readonly("type", [](const Analysis& a) { return kAnalysisNames[static_cast<int>(a.type)]; })
      .def_readwrite("statics", &Analysis::statics)
      .def_readwrite("modes", &Analysis::modes)
      .def_readwrite("preload", &Analysis::preload)
      .def_property_readonly("eigen_method",
                             [](const Analysis& a) { return kEigenMethodNames[static_cast<int>(a.eigen_method)]; })
      .def_readwrite("dynamic", &Analysis::dynamic)
      .def_readwrite("initial", &Analysis::initial);
  py::class_<Scene>(m, "Scene", "A scene file's model, analysis and output request.")
      .def_readonly("model", &Scene::model, py::return_value_policy::reference_internal)
      .def_readonly("analysis", &Scene::analysis)
      .def_readonly("output", &Scene::output);
  m.def("parse_scene", &ParseScene, py::arg("text"), py::arg("source") = "scene",
        "A scene from JSON text (docs/scene-format.md).");
  m.def("read_scene", &ReadSceneFile, py::arg("filename"), "A scene from a JSON file.");
}

}  // namespace

void BindModel(py::module_& m) {
  BindTimeFunctions(m);
  BindReferences(m);
  BindBuilder(m);
  BindModelClass(m);
  BindScene(m);
}

}  // namespace ancf::python
