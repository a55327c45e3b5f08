#include "ancf/io/scene_reader.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include <ancf/input_error.h>
#include <ancf/model/model_builder.h>

#include "common/format.h"
#include "common/require.h"
#include "io/json_fields.h"

namespace ancf {
namespace {

using namespace json;  // NOLINT: the schema is written in the JSON helpers' vocabulary

constexpr const char* kTopFields[] = {"beams",  "bodies",   "joints",  "supports", "loads",
                                      "drives", "analysis", "initial", "output"};
constexpr const char* kBodyFields[] = {"name", "position", "angle", "mass", "inertia"};
constexpr const char* kPointFields[] = {"beam", "node", "body", "point", "ground"};
constexpr const char* kDriveFields[] = {"body", "coordinate", "function"};
constexpr const char* kBodyCoordinates[] = {"x", "y", "angle"};
constexpr const char* kFunctionFields[] = {"type",      "value",     "rate",  "speed", "time",
                                           "amplitude", "frequency", "phase", "points"};
constexpr const char* kFunctionTypes[] = {"constant", "ramp", "spin_up", "harmonic", "table"};
constexpr const char* kDampingFields[] = {"strain_rate", "mass_proportional"};
constexpr const char* kRelativeFields[] = {"beam", "node", "body"};
constexpr const char* kBeamFields[] = {"name",
                                       "start",
                                       "direction",
                                       "end",
                                       "length",
                                       "elements",
                                       "radius",
                                       "angle",
                                       "points",
                                       "tangents",
                                       "EA",
                                       "EI",
                                       "rhoA",
                                       "formulation",
                                       "quadrature",
                                       "reference_strain",
                                       "reference_curvature"};
constexpr const char* kJointFields[] = {"type", "nodes", "points", "axis"};
constexpr const char* kJointTypes[] = {"revolute", "rigid", "prismatic"};
constexpr const char* kNodeRefFields[] = {"beam", "node"};
constexpr const char* kSupportFields[] = {"type", "beam", "node", "coordinates"};
constexpr const char* kSupportTypes[] = {"clamp", "pin", "fixed"};
constexpr const char* kCoordinates[] = {"x", "y", "slope_x", "slope_y"};
constexpr const char* kLoadFields[] = {"type", "beam", "node", "value", "time_function"};
constexpr const char* kLoadTypes[] = {"force", "moment", "follower", "distributed", "gravity"};
constexpr const char* kAnalysisFields[] = {"type",     "solver",         "control",      "load_steps", "load_factors",
                                           "min_step", "max_iterations", "tolerance",    "controlled", "ceres",
                                           "modes",    "preload",        "eigen_method", "arc_length"};
constexpr const char* kArcLengthFields[] = {"target_load_factor", "max_steps", "max_path_length", "max_step"};
constexpr const char* kCeresFields[] = {"form", "linear_solver", "trust_region"};
constexpr const char* kCeresForms[] = {"energy", "equilibrium"};
constexpr const char* kCeresLinearSolvers[] = {"sparse_normal_cholesky", "dense_qr", "dense_normal_cholesky", "cgnr"};
constexpr const char* kCeresTrustRegions[] = {"levenberg_marquardt", "dogleg"};
constexpr const char* kDynamicFields[] = {"type",
                                          "integrator",
                                          "end_time",
                                          "time_step",
                                          "min_time_step",
                                          "rho_infinity",
                                          "max_iterations",
                                          "tolerance",
                                          "output_interval",
                                          "max_steps",
                                          "relative_tolerance",
                                          "absolute_tolerance",
                                          "damping",
                                          "modified_newton",
                                          "step_control",
                                          "max_time_step",
                                          "numerical_dissipation"};
constexpr const char* kInitialFields[] = {"velocity", "angular_velocity", "center"};
constexpr const char* kSolvers[] = {"newton", "ceres"};
constexpr const char* kControls[] = {"load", "displacement", "arc_length"};
constexpr const char* kControlledFields[] = {"beam", "node", "coordinate", "target"};
constexpr const char* kOutputFields[] = {"nodes", "bodies", "relative", "vtk", "shape", "load_path"};

constexpr const auto& kIntegrators = kIntegratorNames;
constexpr const auto& kAnalysisTypes = kAnalysisNames;

// The required array of [x, y] pairs `key`.
std::vector<Eigen::Vector2d> Vectors(const Fields& f, const std::string& key) {
  const std::string list_path = f.PathOf(key);
  const Json& list = AsArray(f.Required(key), list_path);
  std::vector<Eigen::Vector2d> out;
  for (size_t k = 0; k < list.size(); ++k) out.push_back(AsVector(list[k], ElementPath(list_path, k)));
  return out;
}

// A curve: "points" and "tangents", nothing that would place or mesh it otherwise.
void ReadCurve(const Fields& f, BeamSpec* beam) {
  for (const char* key : {"start", "direction", "end", "length", "elements", "radius", "angle"}) {
    f.Forbid(key, "does not apply to a curve (its points and tangents place it, one element per interval)");
  }
  beam->shape = BeamSpec::Shape::kCurve;
  beam->points = Vectors(f, "points");
  beam->tangents = Vectors(f, "tangents");
}

// An arc: "start", "direction" (the tangent there), "radius", "angle" (radians).
void ReadArc(const Fields& f, BeamSpec* beam) {
  f.Forbid("end", "does not apply to an arc (start, direction, radius and angle place it)");
  f.Forbid("length", "does not apply to an arc (its length is radius |angle|)");
  beam->shape = BeamSpec::Shape::kArc;
  beam->start = f.Vector("start");
  beam->direction = f.Vector("direction");
  beam->radius = f.Number("radius");
  beam->angle = f.Number("angle");
  beam->elements = f.Integer("elements", 1);
}

void ReadSection(const Fields& f, BeamSection* section) {
  section->EA = f.Number("EA");
  section->EI = f.Number("EI");
  section->rhoA = f.Number("rhoA", 0);
  section->formulation = f.String("formulation", section->formulation);
  section->quadrature = f.String("quadrature", "");
  section->reference_strain = f.Number("reference_strain", 0);
  section->reference_curvature = f.Number("reference_curvature", 0);
}

// A straight beam: "start", then "direction" and "length" or "end" (and a "length" that agrees).
void ReadStraight(const Fields& f, BeamSpec* beam) {
  beam->start = f.Vector("start");
  if (f.Has("direction") == f.Has("end")) {
    throw InputError(f.path(), f.Has("end") ? "give direction or end, not both" : "direction or end required");
  }
  if (f.Has("direction")) {
    beam->direction = f.Vector("direction");
    if (beam->direction.stableNorm() == 0) {
      throw InputError(f.PathOf("direction"), "must not be zero, got " + Shown(f.Required("direction")));
    }
    beam->length = f.Number("length");
  } else {
    const Eigen::Vector2d chord = f.Vector("end") - beam->start;
    beam->length = chord.stableNorm();
    if (beam->length == 0) throw InputError(f.PathOf("end"), "must differ from start, got " + Shown(f.Required("end")));
    if (!std::isfinite(beam->length)) {
      throw InputError(f.PathOf("end"), "|end - start| overflows, got " + Shown(f.Required("end")));
    }
    beam->direction = chord / beam->length;
    if (f.Has("length")) {
      const double length = f.Number("length");
      RequirePositive(length, f.PathOf("length"));
      if (std::fabs(length - beam->length) > 1e-12 * beam->length) {
        throw InputError(f.PathOf("length"), Show(length) + " disagrees with |end - start| = " + Show(beam->length));
      }
    }
  }
  beam->elements = f.Integer("elements", 1);
}

BeamSpec ReadBeam(const Json& json, const std::string& path) {
  const Fields f(json, path, kBeamFields);
  BeamSpec beam;
  beam.path = path;
  beam.name = f.String("name");
  if (f.Has("points") || f.Has("tangents")) {
    ReadCurve(f, &beam);
  } else if (f.Has("radius") || f.Has("angle")) {
    ReadArc(f, &beam);
  } else {
    ReadStraight(f, &beam);
  }
  ReadSection(f, &beam.section);
  return beam;
}

// "beam" and "node" of `f`; "node" is 0 .. elements, "start" or "end".
NodeRef ReadNodeRef(const Fields& f, const ModelBuilder& builder) {
  const int beam = builder.FindBeam(f.String("beam"), f.PathOf("beam"));
  const Json& node = f.Required("node");
  if (node == "start") return builder.Node(beam, 0, f.path());
  if (node == "end") return builder.End(beam, f.path());
  if (!node.is_number() || node.get<double>() != std::floor(node.get<double>())) {
    throw InputError(f.PathOf("node"), "must be an integer, \"start\" or \"end\", got " + Shown(node));
  }
  return builder.Node(beam, AsInteger(node, f.PathOf("node")), f.path());
}

TimeFunction ReadFunction(const Json& json, const std::string& path) {
  const Fields f(json, path, kFunctionFields);
  TimeFunction fn;
  const int type = f.Choice("type", kFunctionTypes);
  fn.type = static_cast<TimeFunction::Type>(type);
  // The fields each type takes, in kFunctionTypes order.
  const std::vector<std::vector<std::string>> uses = {
      {"value"}, {"rate"}, {"speed", "time"}, {"amplitude", "frequency", "phase"}, {"points"}};
  for (const char* key : kFunctionFields) {
    const auto& mine = uses[type];
    if (std::string(key) != "type" && f.Has(key) && std::find(mine.begin(), mine.end(), key) == mine.end()) {
      throw InputError(f.PathOf(key),
                       "a " + Quote(kFunctionTypes[type]) + " function takes " + Join(mine) + ", not " + key);
    }
  }
  switch (fn.type) {
    case TimeFunction::Type::kConstant: fn.value = f.Number("value"); break;
    case TimeFunction::Type::kRamp: fn.rate = f.Number("rate"); break;
    case TimeFunction::Type::kSpinUp:
      fn.speed = f.Number("speed");
      fn.time = f.Number("time");
      break;
    case TimeFunction::Type::kHarmonic:
      fn.amplitude = f.Number("amplitude");
      fn.frequency = f.Number("frequency");
      fn.phase = f.Number("phase", 0);
      break;
    case TimeFunction::Type::kTable: fn.points = Vectors(f, "points"); break;
    case TimeFunction::Type::kCustom:  // a C++ or Python callable: no scene file name
      break;
  }
  return fn;
}

BodySpec ReadBody(const Json& json, const std::string& path) {
  const Fields f(json, path, kBodyFields);
  BodySpec body;
  body.path = path;
  body.name = f.String("name");
  body.position = f.Vector("position");
  body.angle = f.Number("angle", 0);
  body.mass = f.Number("mass");
  body.inertia = f.Number("inertia");
  return body;
}

PointRef ReadPoint(const Json& json, const std::string& path, const ModelBuilder& builder) {
  const Fields f(json, path, kPointFields);
  PointRef point;
  point.path = path;
  if (f.Has("beam")) {
    for (const char* other : {"body", "point", "ground"}) f.Forbid(other, "a beam node takes only beam and node");
    point.kind = PointRef::Kind::kNode;
    point.node = ReadNodeRef(f, builder);
  } else if (f.Has("body")) {
    f.Forbid("node", "a body point takes body and point, not node");
    f.Forbid("ground", "a body point takes body and point, not ground");
    point.kind = PointRef::Kind::kBody;
    point.body = builder.FindBody(f.String("body"), f.PathOf("body"));
    if (f.Has("point")) point.point = f.Vector("point");
  } else if (f.Has("ground")) {
    f.Forbid("node", "a ground point takes only ground");
    f.Forbid("point", "a ground point takes only ground: its global position");
    point.kind = PointRef::Kind::kGround;
    point.point = f.Vector("ground");
  } else {
    throw InputError(path, "must give a beam and node, a body (and point), or ground");
  }
  return point;
}

// A joint with "points" (multipliers) or with "nodes" (eliminated).
void AddJoint(const Json& json, const std::string& path, ModelBuilder* builder) {
  const Fields f(json, path, kJointFields);
  const int type = f.Choice("type", kJointTypes);
  if (f.Has("points")) {
    f.Forbid("nodes", "give nodes or points, not both");
    PointJointSpec joint;
    joint.path = path;
    joint.type = static_cast<PointJointSpec::Type>(type);
    const std::string points_path = f.PathOf("points");
    const Json& points = AsArray(f.Required("points"), points_path);
    if (points.size() != 2) {
      throw InputError(points_path, "must list exactly 2 points, got " + std::to_string(points.size()));
    }
    joint.a = ReadPoint(points[0], ElementPath(points_path, 0), *builder);
    joint.b = ReadPoint(points[1], ElementPath(points_path, 1), *builder);
    if (joint.type == PointJointSpec::Type::kPrismatic) {
      joint.axis = f.Vector("axis");
    } else {
      f.Forbid("axis", "only a prismatic joint takes an axis");
    }
    builder->AddJoint(std::move(joint));
    return;
  }
  if (type == static_cast<int>(PointJointSpec::Type::kPrismatic)) {
    throw InputError(f.PathOf("type"),
                     "a prismatic joint takes \"points\" (a point and the body or ground it slides on)");
  }
  f.Forbid("axis", "only a prismatic joint takes an axis");
  JointSpec joint;
  joint.path = path;
  joint.type = static_cast<JointSpec::Type>(type);
  const std::string nodes_path = f.PathOf("nodes");
  const Json& nodes = AsArray(f.Required("nodes"), nodes_path);
  if (nodes.size() != 2) throw InputError(nodes_path, "must list exactly 2 nodes, got " + std::to_string(nodes.size()));
  joint.a = ReadNodeRef(Fields(nodes[0], ElementPath(nodes_path, 0), kNodeRefFields), *builder);
  joint.b = ReadNodeRef(Fields(nodes[1], ElementPath(nodes_path, 1), kNodeRefFields), *builder);
  builder->AddJoint(std::move(joint));
}

DriveSpec ReadDrive(const Json& json, const std::string& path, const ModelBuilder& builder) {
  const Fields f(json, path, kDriveFields);
  DriveSpec drive;
  drive.path = path;
  drive.body = builder.FindBody(f.String("body"), f.PathOf("body"));
  drive.coordinate = f.Choice("coordinate", kBodyCoordinates, 2);
  drive.function = ReadFunction(f.Required("function"), f.PathOf("function"));
  return drive;
}

SupportSpec ReadSupport(const Json& json, const std::string& path, const ModelBuilder& builder) {
  const Fields f(json, path, kSupportFields);
  SupportSpec support;
  support.path = path;
  support.type = static_cast<SupportSpec::Type>(f.Choice("type", kSupportTypes));
  support.node = ReadNodeRef(f, builder);
  const std::string list_path = f.PathOf("coordinates");
  f.ForEach("coordinates", [&](const Json& item, const std::string& item_path) {
    support.coordinates.push_back(AsChoice(item, item_path, "coordinate", kCoordinates));
  });
  if (support.type == SupportSpec::Type::kFixed && !f.Has("coordinates")) {
    throw InputError(list_path, "required field missing");
  }
  return support;
}

LoadSpec ReadLoad(const Json& json, const std::string& path, const ModelBuilder& builder) {
  const Fields f(json, path, kLoadFields);
  LoadSpec load;
  load.path = path;
  if (f.Has("time_function")) load.function = ReadFunction(f.Required("time_function"), f.PathOf("time_function"));
  load.type = static_cast<LoadSpec::Type>(f.Choice("type", kLoadTypes));
  switch (load.type) {
    case LoadSpec::Type::kForce:
    case LoadSpec::Type::kFollower:
      load.node = ReadNodeRef(f, builder);
      load.value = f.Vector("value");
      break;
    case LoadSpec::Type::kMoment:
      load.node = ReadNodeRef(f, builder);
      load.moment = f.Number("value");
      break;
    case LoadSpec::Type::kDistributed:
      f.Forbid("node", "a distributed load acts on the whole beam and takes no node");
      load.beam = builder.FindBeam(f.String("beam"), f.PathOf("beam"));
      load.value = f.Vector("value");
      break;
    case LoadSpec::Type::kGravity:
      f.Forbid("beam", "gravity acts on every beam and takes no beam");
      f.Forbid("node", "gravity acts on every beam and takes no node");
      load.value = f.Vector("value");
      break;
  }
  return load;
}

std::vector<double> ReadLoadFactors(const Fields& f) {
  const std::string path = f.PathOf("load_factors");
  const Json& list = AsArray(f.Required("load_factors"), path);
  if (list.empty()) throw InputError(path, "must list at least one load factor");
  std::vector<double> factors;
  for (size_t k = 0; k < list.size(); ++k) factors.push_back(AsNumber(list[k], ElementPath(path, k)));
  return factors;
}

// The dynamic analysis' fields: which go with which integrator is the file's rule; the
// ranges are DynamicOptions::Validate's.
DynamicOptions ReadDynamic(const Fields& f) {
  DynamicOptions dynamic;
  dynamic.end_time = f.Number("end_time", dynamic.end_time);
  dynamic.time_step = f.Number("time_step", dynamic.time_step);
  dynamic.min_time_step = f.Number("min_time_step", dynamic.min_time_step);
  dynamic.rho_infinity = f.Number("rho_infinity", dynamic.rho_infinity);
  dynamic.max_iterations = f.Integer("max_iterations", 1, dynamic.max_iterations);
  dynamic.tolerance = f.Number("tolerance", dynamic.tolerance);
  dynamic.modified_newton = f.Bool("modified_newton", dynamic.modified_newton);
  dynamic.output_interval = f.Number("output_interval", dynamic.output_interval);
  dynamic.integrator = static_cast<DynamicOptions::Integrator>(f.Choice("integrator", kIntegrators, 0));
  const bool adaptive = dynamic.integrator == DynamicOptions::Integrator::kDopri5;
  const bool explicit_scheme = dynamic.integrator == DynamicOptions::Integrator::kRk4 || adaptive;
  if (explicit_scheme) f.Forbid("step_control", "the explicit schemes' step control is fixed: rk4 fixed, dopri5 error");
  dynamic.step_control = static_cast<DynamicOptions::StepControl>(f.Choice("step_control", kStepControlNames, 0));
  if (!dynamic.error_controlled()) {
    const char* why = dynamic.integrator == DynamicOptions::Integrator::kRk4
                          ? "rk4 takes a fixed step and no error tolerances"
                          : "a fixed step (\"step_control\": \"fixed\") takes no error tolerances";
    f.Forbid("relative_tolerance", why);
    f.Forbid("absolute_tolerance", why);
    f.Forbid("max_time_step", why);
  }
  if (dynamic.integrator != DynamicOptions::Integrator::kEnergyMomentum) {
    f.Forbid("numerical_dissipation", "only \"energy_momentum\" takes numerical_dissipation");
  }
  dynamic.max_time_step = f.Number("max_time_step", dynamic.max_time_step);
  dynamic.numerical_dissipation = f.Number("numerical_dissipation", dynamic.numerical_dissipation);
  dynamic.relative_tolerance = f.Number("relative_tolerance", dynamic.relative_tolerance);
  dynamic.absolute_tolerance = f.Number("absolute_tolerance", dynamic.absolute_tolerance);
  dynamic.max_steps = f.Integer("max_steps", 1, static_cast<int>(dynamic.max_steps));
  if (explicit_scheme) {
    f.Forbid("rho_infinity", "only \"generalized_alpha\" takes rho_infinity");
    f.Forbid("max_iterations", "an explicit integrator does no Newton iterations");
    f.Forbid("tolerance", "an explicit integrator does no Newton iterations");
    f.Forbid("modified_newton", "an explicit integrator does no Newton iterations");
  } else if (dynamic.integrator != DynamicOptions::Integrator::kGeneralizedAlpha) {
    f.Forbid("rho_infinity", "only \"generalized_alpha\" takes rho_infinity");
  }
  if (f.Has("damping")) {
    const Fields d(f.Required("damping"), f.PathOf("damping"), kDampingFields);
    dynamic.damping.strain_rate = d.Number("strain_rate", 0);
    dynamic.damping.mass_proportional = d.Number("mass_proportional", 0);
  }
  dynamic.Validate(f.path());
  return dynamic;
}

InitialMotion ReadInitial(const Json& json) {
  const Fields f(json, "initial", kInitialFields);
  InitialMotion initial;
  if (f.Has("velocity")) initial.velocity = f.Vector("velocity");
  initial.angular_velocity = f.Number("angular_velocity", 0.0);
  if (f.Has("center")) initial.center = f.Vector("center");
  return initial;
}

StaticOptions ReadStatic(const Fields& f, ModelBuilder* builder) {
  StaticOptions options;
  options.solver = static_cast<StaticOptions::Solver>(f.Choice("solver", kSolvers, 0));
  if (f.Has("load_factors")) {
    f.Forbid("load_steps", "give load_steps or load_factors, not both");
    options.load_factors = ReadLoadFactors(f);
  } else {
    options.load_steps = f.Integer("load_steps", 1, options.load_steps);
  }
  options.min_step = f.Number("min_step", options.min_step);
  options.max_iterations = f.Integer("max_iterations", 1, options.max_iterations);
  options.tolerance = f.Number("tolerance", options.tolerance);
  if (options.solver != StaticOptions::Solver::kCeres) {
    f.Forbid("ceres", "only the \"ceres\" solver takes ceres options");
  } else if (f.Has("ceres")) {
    const Fields ceres(f.Required("ceres"), f.PathOf("ceres"), kCeresFields);
    options.ceres.form = static_cast<CeresOptions::Form>(ceres.Choice("form", kCeresForms, 0));
    options.ceres.linear_solver =
        static_cast<CeresOptions::LinearSolver>(ceres.Choice("linear_solver", kCeresLinearSolvers, 0));
    options.ceres.trust_region =
        static_cast<CeresOptions::TrustRegion>(ceres.Choice("trust_region", kCeresTrustRegions, 0));
  }
  const int control = f.Choice("control", kControls, 0);
  if (control == 2) {
    options.control = StaticOptions::Control::kArcLength;
    if (f.Has("arc_length")) {
      const Fields arc(f.Required("arc_length"), f.PathOf("arc_length"), kArcLengthFields);
      options.arc_length.target_load_factor = arc.Number("target_load_factor", options.arc_length.target_load_factor);
      options.arc_length.max_steps = arc.Integer("max_steps", 0, options.arc_length.max_steps);
      options.arc_length.max_path_length = arc.Number("max_path_length", options.arc_length.max_path_length);
      options.arc_length.max_step = arc.Number("max_step", options.arc_length.max_step);
    }
  } else {
    f.Forbid("arc_length", "only \"arc_length\" control takes arc_length options");
  }
  options.Validate(f.path());
  if (control != 1) {
    f.Forbid("controlled", "only \"displacement\" control takes a controlled node");
    return options;
  }
  if (!f.Has("controlled")) throw InputError(f.PathOf("controlled"), "required when control is \"displacement\"");
  const Fields controlled(f.Required("controlled"), f.PathOf("controlled"), kControlledFields);
  DrivenCoordinate driven;
  driven.node = ReadNodeRef(controlled, *builder);
  driven.coordinate = controlled.Choice("coordinate", kCoordinates);
  driven.target = controlled.Number("target");
  driven.path = controlled.path();
  builder->DriveCoordinate(std::move(driven));
  return options;
}

Analysis ReadAnalysis(const Json& json, ModelBuilder* builder) {
  Analysis analysis;
  const bool dynamic = json.is_object() && json.contains("type") && json["type"] == "dynamic";
  const Fields f(json, "analysis", dynamic ? Names(kDynamicFields) : Names(kAnalysisFields));
  analysis.type = static_cast<Analysis::Type>(f.Choice("type", kAnalysisTypes));
  if (dynamic) {
    analysis.dynamic = ReadDynamic(f);
    return analysis;
  }
  const bool buckling = analysis.type == Analysis::Type::kBuckling;
  if (analysis.type == Analysis::Type::kModes || buckling) {
    analysis.modes = f.Integer("modes", 1, buckling ? 4 : analysis.modes);
    analysis.eigen_method = static_cast<EigenMethod>(f.Choice("eigen_method", kEigenMethodNames, 0));
  } else {
    f.Forbid("modes", "only a \"modes\" or \"buckling\" analysis takes a mode count");
    f.Forbid("eigen_method", "only a \"modes\" or \"buckling\" analysis takes an eigen method");
  }
  if (buckling) {
    analysis.preload = f.Number("preload", 0);
    RequireMagnitudeOrZero(analysis.preload, f.PathOf("preload"));
  } else {
    f.Forbid("preload", "only a \"buckling\" analysis takes a preload");
  }
  analysis.statics = ReadStatic(f, builder);
  return analysis;
}

OutputSpec ReadOutput(const Json& json, const ModelBuilder& builder, bool dynamic) {
  const Fields f(json, "output", kOutputFields);
  OutputSpec output;
  f.ForEach("nodes", [&](const Json& node, const std::string& path) {
    output.nodes.push_back(ReadNodeRef(Fields(node, path, kNodeRefFields), builder));
  });
  if (!dynamic) {
    for (const char* key : {"bodies", "relative"}) f.Forbid(key, "only a \"dynamic\" analysis writes this output");
  }
  f.ForEach("bodies", [&](const Json& body, const std::string& path) {
    output.bodies.push_back(builder.FindBody(AsString(body, path), path));
  });
  f.ForEach("relative", [&](const Json& item, const std::string& path) {
    const Fields r(item, path, kRelativeFields);
    RelativeOutput relative;
    relative.path = path;
    relative.node = ReadNodeRef(r, builder);
    relative.body = builder.FindBody(r.String("body"), r.PathOf("body"));
    output.relative.push_back(relative);
  });
  output.vtk = f.Bool("vtk", output.vtk);
  output.shape = f.Bool("shape", output.shape);
  output.load_path = f.Bool("load_path", output.load_path);
  return output;
}

// What only a dynamic analysis takes: checked here so a static scene names the file's field.
void RequireDynamic(const Fields& f) {
  f.Forbid("initial", "only a \"dynamic\" analysis takes initial velocities");
  f.Forbid("bodies", "rigid bodies need a \"dynamic\" analysis");
  f.ForEach("joints", [&](const Json& joint, const std::string& path) {
    if (joint.is_object() && joint.contains("points")) {
      throw InputError(path, "joints with points (multipliers) need a \"dynamic\" analysis");
    }
  });
  f.ForEach("loads", [&](const Json& load, const std::string& path) {
    if (load.is_object() && load.contains("time_function")) {
      throw InputError(path + ".time_function", "only a \"dynamic\" analysis takes time functions");
    }
  });
}

}  // namespace

Scene ReadSceneFile(const std::string& filename) {
  std::ifstream in(filename, std::ios::binary);
  if (!in) throw InputError(filename, std::string("cannot open: ") + std::strerror(errno));
  std::string text;
  char buffer[4096];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) text.append(buffer, in.gcount());
  // A directory opens but does not read.
  if (in.bad() || !in.eof()) throw InputError(filename, "cannot be read");
  return ParseScene(text, filename);
}

// Steps: the beams and bodies (everything else refers to them by name), then joints, drives,
// supports and loads in the file's order, then the analysis (which may drive a coordinate),
// the output, and the model.
Scene ParseScene(const std::string& json_text, const std::string& source) {
  const Json root = Parse(json_text, source);
  if (!root.is_object()) throw InputError(source, "must be an object, got " + Shown(root));
  const Fields f(root, "", kTopFields);
  ModelBuilder builder;
  const Json& beams = AsArray(f.Required("beams"), "beams");
  if (beams.empty()) throw InputError("beams", "at least one beam required");
  for (size_t b = 0; b < beams.size(); ++b) builder.AddBeam(ReadBeam(beams[b], ElementPath("beams", b)));
  f.ForEach("bodies", [&](const Json& body, const std::string& path) { builder.AddBody(ReadBody(body, path)); });
  f.ForEach("joints", [&](const Json& joint, const std::string& path) { AddJoint(joint, path, &builder); });
  f.ForEach("drives",
            [&](const Json& drive, const std::string& path) { builder.AddDrive(ReadDrive(drive, path, builder)); });
  f.ForEach("supports", [&](const Json& support, const std::string& path) {
    builder.AddSupport(ReadSupport(support, path, builder));
  });
  f.ForEach("loads",
            [&](const Json& load, const std::string& path) { builder.AddLoad(ReadLoad(load, path, builder)); });
  Scene scene;
  scene.analysis = ReadAnalysis(f.Required("analysis"), &builder);
  const bool dynamic = scene.analysis.type == Analysis::Type::kDynamic;
  if (dynamic) {
    if (f.Has("initial")) scene.analysis.initial = ReadInitial(f.Required("initial"));
  } else {
    RequireDynamic(f);
  }
  scene.output = ReadOutput(f.Has("output") ? f.Required("output") : Json::object(), builder, dynamic);
  scene.model = builder.Build();
  if (!dynamic) scene.analysis.statics.ValidateFor(scene.model, "analysis");
  return scene;
}

}  // namespace ancf
