#include "scene/scene_reader.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <set>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/input_error.h"
#include "common/planar.h"

namespace ancf {
namespace {

using Json = nlohmann::json;

// Field and value names; an index into a value list is the matching enum value.
using Names = std::initializer_list<const char*>;

constexpr int kMaxElements = 10000000;
constexpr Names kTopFields = {"beams",  "bodies",   "joints",  "supports", "loads",
                               "drives", "analysis", "initial", "output"};
constexpr Names kBodyFields = {"name", "position", "angle", "mass", "inertia"};
constexpr Names kPointFields = {"beam", "node", "body", "point", "ground"};
constexpr Names kDriveFields = {"body", "coordinate", "function"};
constexpr Names kBodyCoordinates = {"x", "y", "angle"};
constexpr Names kFunctionFields = {"type",      "value",     "rate",  "speed", "time",
                                   "amplitude", "frequency", "phase", "points"};
constexpr Names kFunctionTypes = {"constant", "ramp", "spin_up", "harmonic", "table"};
constexpr Names kDampingFields = {"strain_rate", "mass_proportional"};
constexpr Names kIntegrators = {"generalized_alpha", "midpoint", "rk4", "dopri5"};
constexpr Names kRelativeFields = {"beam", "node", "body"};
constexpr Names kBeamFields = {
    "name", "start", "direction",   "end",        "length",           "elements",           "EA",
    "EI",   "rhoA",  "formulation", "quadrature", "reference_strain", "reference_curvature"};
constexpr Names kJointFields = {"type", "nodes", "points", "axis"};
constexpr Names kJointTypes = {"revolute", "rigid", "prismatic"};
constexpr Names kNodeRefFields = {"beam", "node"};
constexpr Names kSupportFields = {"type", "beam", "node", "coordinates"};
constexpr Names kSupportTypes = {"clamp", "pin", "fixed"};
constexpr Names kCoordinates = {"x", "y", "slope_x", "slope_y"};
constexpr Names kLoadFields = {"type", "beam", "node", "value", "time_function"};
constexpr Names kLoadTypes = {"force", "moment", "follower", "distributed", "gravity"};
constexpr Names kAnalysisFields = {"type",           "solver",       "control",
                                   "load_steps",     "load_factors", "min_step",
                                   "max_iterations", "tolerance",    "controlled",
                                   "ceres",          "modes"};
constexpr Names kCeresFields = {"form", "linear_solver", "trust_region"};
constexpr Names kCeresForms = {"energy", "equilibrium"};
constexpr Names kCeresLinearSolvers = {"sparse_normal_cholesky", "dense_qr",
                                       "dense_normal_cholesky", "cgnr"};
constexpr Names kCeresTrustRegions = {"levenberg_marquardt", "dogleg"};
constexpr Names kAnalysisTypes = {"static", "modes", "dynamic"};
constexpr Names kDynamicFields = {"type",           "integrator",         "end_time",
                                  "time_step",      "min_time_step",      "rho_infinity",
                                  "max_iterations", "tolerance",          "output_interval",
                                  "max_steps",      "relative_tolerance", "absolute_tolerance",
                                  "damping",        "modified_newton"};
constexpr Names kInitialFields = {"velocity", "angular_velocity", "center"};
constexpr Names kSolvers = {"newton", "ceres"};
constexpr Names kControls = {"load", "displacement"};
constexpr Names kControlledFields = {"beam", "node", "coordinate", "target"};
constexpr Names kOutputFields = {"nodes", "bodies", "relative", "vtk", "shape", "load_path"};

// Shortest form that reads back as `value`: 0.9, not 0.90000000000000002.
std::string Show(double value) {
  char text[32];
  for (int digits = 15;; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, value);
    if (digits == 17 || std::strtod(text, nullptr) == value) return text;
  }
}

template <typename Strings>
std::string Join(const Strings& names) {
  std::string out;
  for (const auto& name : names) out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}

// The offending value as JSON, cut short so that a misplaced object does not flood the
// message (never inside a UTF-8 sequence).
std::string Shown(const Json& value) {
  constexpr size_t kMaxChars = 60;
  std::string text = value.dump();
  if (text.size() <= kMaxChars) return text;
  size_t cut = kMaxChars;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return text.substr(0, cut) + "...";
}

std::string Quoted(const std::string& text) { return Json(text).dump(); }

// A key that is not plain printable text (a NUL, an escape sequence) is shown JSON-escaped
// and quoted, so that an error message is never cut short or able to drive the terminal.
std::string FieldPath(const std::string& parent, const std::string& key) {
  const bool plain = std::all_of(key.begin(), key.end(), [](char c) {
    const unsigned char u = static_cast<unsigned char>(c);
    return u >= 0x20 && u != 0x7f;
  });
  const std::string shown = plain ? key : Json(key).dump();
  return parent.empty() ? shown : parent + "." + shown;
}

std::string ElementPath(const std::string& parent, size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

double AsNumber(const Json& value, const std::string& path) {
  if (!value.is_number()) throw InputError(path, "must be a number, got " + Shown(value));
  return value.get<double>();
}

// Integral values written as 16.0 or 1e2 count: JSON numbers have no integer type.
int AsInteger(const Json& value, const std::string& path) {
  if (!value.is_number()) throw InputError(path, "must be an integer, got " + Shown(value));
  const double x = value.get<double>();
  if (x != std::floor(x)) throw InputError(path, "must be an integer, got " + Shown(value));
  if (x < INT_MIN || x > INT_MAX) throw InputError(path, "out of range, got " + Shown(value));
  return static_cast<int>(x);
}

std::string AsString(const Json& value, const std::string& path) {
  if (!value.is_string()) throw InputError(path, "must be a string, got " + Shown(value));
  return value.get<std::string>();
}

Eigen::Vector2d AsVector(const Json& value, const std::string& path) {
  if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number()) {
    throw InputError(path, "must be an array of 2 numbers, got " + Shown(value));
  }
  return Eigen::Vector2d(value[0].get<double>(), value[1].get<double>());
}

const Json& AsArray(const Json& value, const std::string& path) {
  if (!value.is_array()) throw InputError(path, "must be an array, got " + Shown(value));
  return value;
}

// Index of `value` in `names`; `what` names the kind of value in the error.
int AsChoice(const Json& value, const std::string& path, const std::string& what,
             const Names& names) {
  const std::string text = AsString(value, path);
  const auto found = std::find(names.begin(), names.end(), text);
  if (found == names.end()) {
    throw InputError(path, "unknown " + what + " " + Shown(value) + "; known: " + Join(names));
  }
  return static_cast<int>(found - names.begin());
}

void RequirePositive(double value, const std::string& path) {
  if (!(value > 0)) throw InputError(path, "must be > 0, got " + Show(value));
}

void RequireAtLeast(int value, int minimum, const std::string& path) {
  if (value < minimum) {
    throw InputError(path,
                     "must be >= " + std::to_string(minimum) + ", got " + std::to_string(value));
  }
}

// A JSON object at `path` whose fields must all be `known`; typed accessors name the field
// in every error. Accessors without a fallback are for required fields.
class Fields {
 public:
  Fields(const Json& json, std::string path, const Names& known)
      : json_(json), path_(std::move(path)) {
    if (!json_.is_object()) throw InputError(path_, "must be an object, got " + Shown(json_));
    for (const auto& item : json_.items()) {
      if (std::find(known.begin(), known.end(), item.key()) == known.end()) {
        throw InputError(PathOf(item.key()), "unknown field; known: " + Join(known));
      }
    }
  }

  const std::string& path() const { return path_; }
  std::string PathOf(const std::string& key) const { return FieldPath(path_, key); }
  bool Has(const std::string& key) const { return json_.contains(key); }

  const Json& Required(const std::string& key) const {
    const auto found = json_.find(key);
    if (found == json_.end()) throw InputError(PathOf(key), "required field missing");
    return *found;
  }

  // A field that this object, by its other fields, must not have.
  void Forbid(const std::string& key, const std::string& reason) const {
    if (Has(key)) throw InputError(PathOf(key), reason);
  }

  double Number(const std::string& key) const { return AsNumber(Required(key), PathOf(key)); }
  double Number(const std::string& key, double fallback) const {
    return Has(key) ? Number(key) : fallback;
  }
  double Positive(const std::string& key, double fallback) const {
    const double value = Number(key, fallback);
    RequirePositive(value, PathOf(key));
    return value;
  }
  int Integer(const std::string& key, int minimum) const {
    const int value = AsInteger(Required(key), PathOf(key));
    RequireAtLeast(value, minimum, PathOf(key));
    return value;
  }
  int Integer(const std::string& key, int minimum, int fallback) const {
    return Has(key) ? Integer(key, minimum) : fallback;
  }
  std::string String(const std::string& key) const { return AsString(Required(key), PathOf(key)); }
  std::string String(const std::string& key, const std::string& fallback) const {
    return Has(key) ? String(key) : fallback;
  }
  bool Bool(const std::string& key, bool fallback) const {
    if (!Has(key)) return fallback;
    const Json& value = Required(key);
    if (!value.is_boolean()) {
      throw InputError(PathOf(key), "must be true or false, got " + Shown(value));
    }
    return value.get<bool>();
  }
  Eigen::Vector2d Vector(const std::string& key) const {
    return AsVector(Required(key), PathOf(key));
  }
  int Choice(const std::string& key, const Names& names) const {
    return AsChoice(Required(key), PathOf(key), key, names);
  }
  int Choice(const std::string& key, const Names& names, int fallback) const {
    return Has(key) ? Choice(key, names) : fallback;
  }
  // Calls visit(element, element's path) for each element of the optional array `key`.
  template <typename Visit>
  void ForEach(const std::string& key, Visit visit) const {
    if (!Has(key)) return;
    const Json& list = AsArray(Required(key), PathOf(key));
    for (size_t k = 0; k < list.size(); ++k) visit(list[k], ElementPath(PathOf(key), k));
  }

 private:
  const Json& json_;
  std::string path_;
};

// nlohmann::json keeps the last of repeated keys without a word; a repeated field is nearly
// always a mistake (its first value silently ignored), so parse events are followed to know
// each key's path and repeats are rejected.
class RepeatedKeyCheck {
 public:
  void Event(Json::parse_event_t event, const Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
        Open(true);
        break;
      case Json::parse_event_t::array_start:
        Open(false);
        break;
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end:
        open_.pop_back();
        break;
      case Json::parse_event_t::key: {
        Container& object = open_.back();
        object.key = parsed.get<std::string>();
        if (!object.keys.insert(object.key).second) {
          throw InputError(FieldPath(object.path, object.key), "field given twice");
        }
        break;
      }
      case Json::parse_event_t::value:
        NextPath();  // counts the array element
        break;
    }
  }

 private:
  struct Container {
    std::string path;
    bool is_object = false;
    std::string key;             // objects: the key being read
    std::set<std::string> keys;  // objects: keys seen so far
    size_t next_index = 0;       // arrays
  };

  void Open(bool is_object) {
    Container container;
    container.path = NextPath();
    container.is_object = is_object;
    open_.push_back(std::move(container));
  }

  // Path of the value that starts now.
  std::string NextPath() {
    if (open_.empty()) return "";
    Container& parent = open_.back();
    if (parent.is_object) return FieldPath(parent.path, parent.key);
    return ElementPath(parent.path, parent.next_index++);
  }

  std::vector<Container> open_;
};

Json Parse(const std::string& text, const std::string& source) {
  // Scenes nest a few levels; a limit keeps hostile input from costing O(depth^2) in the
  // paths the repeated-key check builds.
  constexpr int kMaxDepth = 64;
  RepeatedKeyCheck check;
  try {
    return Json::parse(text, [&check, &source](int depth, Json::parse_event_t event, Json& parsed) {
      if (depth > kMaxDepth) {
        throw InputError(source, "nested deeper than " + std::to_string(kMaxDepth) + " levels: not a scene");
      }
      check.Event(event, parsed);
      return true;
    });
  } catch (const Json::exception& error) {
    // Drop nlohmann's "[json.exception.parse_error.101] " tag; keep line, column and reason.
    const std::string what = error.what();
    const size_t tag_end = what.find("] ");
    throw InputError(source, tag_end == std::string::npos ? what : what.substr(tag_end + 2));
  }
}

Eigen::Vector2d NodePosition(const BeamSpec& beam, int node) {
  return beam.start + beam.direction * (beam.length * node / beam.elements);
}

std::string ShowPoint(const Eigen::Vector2d& p) {
  return "(" + Show(p.x()) + ", " + Show(p.y()) + ")";
}

BeamSpec ReadBeam(const Json& json, const std::string& path) {
  const Fields f(json, path, kBeamFields);
  BeamSpec beam;
  beam.path = path;
  beam.name = f.String("name");
  if (beam.name.empty()) throw InputError(f.PathOf("name"), "must not be empty");
  beam.start = f.Vector("start");
  if (f.Has("direction") == f.Has("end")) {
    throw InputError(
        path, f.Has("end") ? "give direction or end, not both" : "direction or end required");
  }
  if (f.Has("direction")) {
    const Eigen::Vector2d direction = f.Vector("direction");
    const double norm = direction.stableNorm();
    if (norm == 0) {
      throw InputError(f.PathOf("direction"),
                       "must not be zero, got " + Shown(f.Required("direction")));
    }
    beam.direction = direction / norm;
    beam.length = f.Number("length");
    RequirePositive(beam.length, f.PathOf("length"));
  } else {
    const Eigen::Vector2d chord = f.Vector("end") - beam.start;
    beam.length = chord.stableNorm();
    if (beam.length == 0) {
      throw InputError(f.PathOf("end"), "must differ from start, got " + Shown(f.Required("end")));
    }
    if (!std::isfinite(beam.length)) {
      throw InputError(f.PathOf("end"), "|end - start| overflows, got " + Shown(f.Required("end")));
    }
    beam.direction = chord / beam.length;
    if (f.Has("length")) {
      const double length = f.Number("length");
      RequirePositive(length, f.PathOf("length"));
      if (std::fabs(length - beam.length) > 1e-12 * beam.length) {
        throw InputError(f.PathOf("length"),
                         Show(length) + " disagrees with |end - start| = " + Show(beam.length));
      }
    }
  }
  beam.elements = f.Integer("elements", 1);
  // A bound far above any real mesh (10 000 elements solve in 0.3 s) that keeps a typo from
  // asking for gigabytes.
  if (beam.elements > kMaxElements) {
    throw InputError(f.PathOf("elements"), "at most " + std::to_string(kMaxElements) + ", got " +
                                               std::to_string(beam.elements));
  }
  ElementParameters& section = beam.section;
  section.length = beam.length / beam.elements;
  if (!(section.length >= std::numeric_limits<double>::min())) {
    char length[32];  // a denormal has few digits: 3 show what the file says
    std::snprintf(length, sizeof length, "%.3g", beam.length);
    throw InputError(path + ".length", std::string("the element length ") + length + " / " +
                                           std::to_string(beam.elements) + " is below the smallest normal double");
  }
  section.EA = f.Number("EA");
  section.EI = f.Number("EI");
  section.rhoA = f.Number("rhoA", 0);
  section.formulation = f.String("formulation", section.formulation);
  section.quadrature = f.String("quadrature", "");
  section.reference_strain = f.Number("reference_strain", 0);
  section.reference_curvature = f.Number("reference_curvature", 0);
  // Same rules and messages as every other user of the element; the result is not kept.
  BeamElement::Create(section, path);
  return beam;
}

int FindBeam(const Fields& f, const std::vector<BeamSpec>& beams) {
  const std::string name = f.String("beam");
  std::vector<std::string> names;
  for (size_t b = 0; b < beams.size(); ++b) {
    if (beams[b].name == name) return static_cast<int>(b);
    names.push_back(beams[b].name);
  }
  throw InputError(f.PathOf("beam"), "no beam named " + Quoted(name) + "; beams: " + Join(names));
}

// "beam" and "node" of `f`; "node" is 0 .. elements, "start" or "end".
NodeRef ReadNodeRef(const Fields& f, const std::vector<BeamSpec>& beams) {
  NodeRef ref;
  ref.path = f.path();
  ref.beam = FindBeam(f, beams);
  const BeamSpec& beam = beams[ref.beam];
  const Json& node = f.Required("node");
  if (node == "start") return ref;
  if (node == "end") {
    ref.node = beam.elements;
    return ref;
  }
  if (!node.is_number() || node.get<double>() != std::floor(node.get<double>())) {
    throw InputError(f.PathOf("node"),
                     "must be an integer, \"start\" or \"end\", got " + Shown(node));
  }
  const double index = node.get<double>();
  if (index < 0 || index > beam.elements) {
    throw InputError(f.PathOf("node"), "beam " + Quoted(beam.name) + " has nodes 0.." +
                                           std::to_string(beam.elements) + ", got " + Shown(node));
  }
  ref.node = static_cast<int>(index);
  return ref;
}

std::string Describe(const NodeRef& ref, const std::vector<BeamSpec>& beams) {
  return "beam " + Quoted(beams[ref.beam].name) + " node " + std::to_string(ref.node);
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
      throw InputError(f.PathOf(key), "a " + Quoted(kFunctionTypes.begin()[type]) + " function takes " +
                                          Join(mine) + ", not " + key);
    }
  }
  switch (fn.type) {
    case TimeFunction::Type::kConstant:
      fn.value = f.Number("value");
      break;
    case TimeFunction::Type::kRamp:
      fn.rate = f.Number("rate");
      break;
    case TimeFunction::Type::kSpinUp:
      fn.speed = f.Number("speed");
      fn.time = f.Number("time");
      RequirePositive(fn.time, f.PathOf("time"));
      break;
    case TimeFunction::Type::kHarmonic:
      fn.amplitude = f.Number("amplitude");
      fn.frequency = f.Number("frequency");
      fn.phase = f.Number("phase", 0);
      break;
    case TimeFunction::Type::kTable: {
      const std::string list_path = f.PathOf("points");
      const Json& list = AsArray(f.Required("points"), list_path);
      if (list.size() < 2) throw InputError(list_path, "must list at least 2 [t, f] points");
      for (size_t k = 0; k < list.size(); ++k) {
        const Eigen::Vector2d point = AsVector(list[k], ElementPath(list_path, k));
        if (!fn.points.empty() && !(point.x() > fn.points.back().x())) {
          throw InputError(ElementPath(list_path, k), "t must exceed the previous point's " +
                                                          Show(fn.points.back().x()) + ", got " + Show(point.x()));
        }
        fn.points.push_back(point);
      }
      break;
    }
  }
  return fn;
}

BodySpec ReadBody(const Json& json, const std::string& path) {
  const Fields f(json, path, kBodyFields);
  BodySpec body;
  body.path = path;
  body.name = f.String("name");
  if (body.name.empty()) throw InputError(f.PathOf("name"), "must not be empty");
  body.position = f.Vector("position");
  body.angle = f.Number("angle", 0);
  body.mass = f.Number("mass");
  RequirePositive(body.mass, f.PathOf("mass"));
  body.inertia = f.Number("inertia");
  RequirePositive(body.inertia, f.PathOf("inertia"));
  return body;
}

int FindBody(const Json& value, const std::string& path, const std::vector<BodySpec>& bodies) {
  const std::string name = AsString(value, path);
  std::vector<std::string> names;
  for (size_t b = 0; b < bodies.size(); ++b) {
    if (bodies[b].name == name) return static_cast<int>(b);
    names.push_back(bodies[b].name);
  }
  throw InputError(path, "no body named " + Quoted(name) +
                             (names.empty() ? std::string("; the scene has no bodies") : "; bodies: " + Join(names)));
}

PointRef ReadPoint(const Json& json, const std::string& path, const std::vector<BeamSpec>& beams,
                   const std::vector<BodySpec>& bodies) {
  const Fields f(json, path, kPointFields);
  PointRef point;
  point.path = path;
  if (f.Has("beam")) {
    for (const char* other : {"body", "point", "ground"}) f.Forbid(other, "a beam node takes only beam and node");
    point.kind = PointRef::Kind::kNode;
    point.node = ReadNodeRef(f, beams);
  } else if (f.Has("body")) {
    f.Forbid("node", "a body point takes body and point, not node");
    f.Forbid("ground", "a body point takes body and point, not ground");
    point.kind = PointRef::Kind::kBody;
    point.body = FindBody(f.Required("body"), f.PathOf("body"), bodies);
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

// The point's global position in the reference configuration.
Eigen::Vector2d ReferencePosition(const PointRef& p, const std::vector<BeamSpec>& beams,
                                  const std::vector<BodySpec>& bodies) {
  switch (p.kind) {
    case PointRef::Kind::kNode:
      return NodePosition(beams[p.node.beam], p.node.node);
    case PointRef::Kind::kBody:
      return bodies[p.body].position + Rotate(bodies[p.body].angle, p.point);
    case PointRef::Kind::kGround:
      break;
  }
  return p.point;
}

std::string DescribePoint(const PointRef& p, const std::vector<BeamSpec>& beams,
                          const std::vector<BodySpec>& bodies) {
  switch (p.kind) {
    case PointRef::Kind::kNode:
      return Describe(p.node, beams);
    case PointRef::Kind::kBody:
      return "body " + Quoted(bodies[p.body].name) + " point " + ShowPoint(p.point);
    case PointRef::Kind::kGround:
      break;
  }
  return "ground point " + ShowPoint(p.point);
}

PointJointSpec ReadPointJoint(const Json& json, const std::string& path, const std::vector<BeamSpec>& beams,
                              const std::vector<BodySpec>& bodies, double tolerance) {
  const Fields f(json, path, kJointFields);
  f.Forbid("nodes", "give nodes or points, not both");
  PointJointSpec joint;
  joint.path = path;
  joint.type = static_cast<PointJointSpec::Type>(f.Choice("type", kJointTypes));
  const std::string points_path = f.PathOf("points");
  const Json& points = AsArray(f.Required("points"), points_path);
  if (points.size() != 2) {
    throw InputError(points_path, "must list exactly 2 points, got " + std::to_string(points.size()));
  }
  joint.a = ReadPoint(points[0], ElementPath(points_path, 0), beams, bodies);
  joint.b = ReadPoint(points[1], ElementPath(points_path, 1), beams, bodies);
  using Kind = PointRef::Kind;
  const Kind a = joint.a.kind, b = joint.b.kind;
  if (a == Kind::kNode && b == Kind::kNode) {
    throw InputError(points_path, "joins two beam nodes: list them as \"nodes\" (eliminated exactly, no multipliers)");
  }
  if (a == Kind::kGround && b == Kind::kGround) throw InputError(points_path, "joins the ground to itself");
  if (a == Kind::kBody && b == Kind::kBody && joint.a.body == joint.b.body) {
    throw InputError(points_path, "joins body " + Quoted(bodies[joint.a.body].name) + " to itself");
  }
  if (joint.type == PointJointSpec::Type::kRigid && (a != Kind::kNode || b == Kind::kNode)) {
    throw InputError(points_path, "a rigid joint with points welds a beam node (first) to a body or the ground (second)");
  }
  if (joint.type == PointJointSpec::Type::kPrismatic) {
    if (b == Kind::kNode) throw InputError(ElementPath(points_path, 1), "the line of a prismatic joint belongs to a body or the ground, not a beam node");
    if (a == Kind::kGround) throw InputError(ElementPath(points_path, 0), "the ground cannot slide: list the sliding point first");
    const std::string axis_path = f.PathOf("axis");
    joint.axis = f.Vector("axis");
    if (!(joint.axis.norm() > 0) || !std::isfinite(joint.axis.norm())) {
      throw InputError(axis_path, "must be a nonzero direction, got " + ShowPoint(joint.axis));
    }
    joint.axis.normalize();
  } else {
    f.Forbid("axis", "only a prismatic joint takes an axis");
  }
  const Eigen::Vector2d pa = ReferencePosition(joint.a, beams, bodies);
  const Eigen::Vector2d pb = ReferencePosition(joint.b, beams, bodies);
  const double off = joint.type == PointJointSpec::Type::kPrismatic
                         ? std::abs(joint.axis.x() * (pa - pb).y() - joint.axis.y() * (pa - pb).x())
                         : (pa - pb).norm();
  if (off > tolerance) {
    throw InputError(points_path, DescribePoint(joint.a, beams, bodies) + " is at " + ShowPoint(pa) + " but " +
                                      DescribePoint(joint.b, beams, bodies) + " is at " + ShowPoint(pb) +
                                      (joint.type == PointJointSpec::Type::kPrismatic
                                           ? "; the sliding point must start on the joint's line"
                                           : "; joined points must coincide"));
  }
  return joint;
}

DriveSpec ReadDrive(const Json& json, const std::string& path, const std::vector<BodySpec>& bodies) {
  const Fields f(json, path, kDriveFields);
  DriveSpec drive;
  drive.path = path;
  drive.body = FindBody(f.Required("body"), f.PathOf("body"), bodies);
  drive.coordinate = f.Choice("coordinate", kBodyCoordinates, 2);
  drive.function = ReadFunction(f.Required("function"), f.PathOf("function"));
  const double start = drive.function(0)(0);
  if (start != 0) {
    throw InputError(f.PathOf("function"), "must be 0 at t = 0 (the body starts at its reference), got " + Show(start));
  }
  return drive;
}

JointSpec ReadJoint(const Json& json, const std::string& path, const std::vector<BeamSpec>& beams,
                    double tolerance) {
  const Fields f(json, path, kJointFields);
  JointSpec joint;
  joint.path = path;
  const int type = f.Choice("type", kJointTypes);
  if (type == static_cast<int>(PointJointSpec::Type::kPrismatic)) {
    throw InputError(f.PathOf("type"), "a prismatic joint takes \"points\" (a point and the body or ground it slides on)");
  }
  f.Forbid("axis", "only a prismatic joint takes an axis");
  joint.type = static_cast<JointSpec::Type>(type);
  const std::string nodes_path = f.PathOf("nodes");
  const Json& nodes = AsArray(f.Required("nodes"), nodes_path);
  if (nodes.size() != 2) {
    throw InputError(nodes_path, "must list exactly 2 nodes, got " + std::to_string(nodes.size()));
  }
  joint.a = ReadNodeRef(Fields(nodes[0], ElementPath(nodes_path, 0), kNodeRefFields), beams);
  joint.b = ReadNodeRef(Fields(nodes[1], ElementPath(nodes_path, 1), kNodeRefFields), beams);
  if (joint.a.beam == joint.b.beam && joint.a.node == joint.b.node) {
    throw InputError(nodes_path, "joins " + Describe(joint.a, beams) + " to itself");
  }
  const Eigen::Vector2d pa = NodePosition(beams[joint.a.beam], joint.a.node);
  const Eigen::Vector2d pb = NodePosition(beams[joint.b.beam], joint.b.node);
  if ((pa - pb).norm() > tolerance) {
    throw InputError(nodes_path, Describe(joint.a, beams) + " is at " + ShowPoint(pa) + " but " +
                                     Describe(joint.b, beams) + " is at " + ShowPoint(pb) +
                                     "; joined nodes must coincide");
  }
  return joint;
}

SupportSpec ReadSupport(const Json& json, const std::string& path,
                        const std::vector<BeamSpec>& beams) {
  const Fields f(json, path, kSupportFields);
  SupportSpec support;
  support.path = path;
  support.type = static_cast<SupportSpec::Type>(f.Choice("type", kSupportTypes));
  support.node = ReadNodeRef(f, beams);
  if (support.type != SupportSpec::Type::kFixed) {
    f.Forbid("coordinates", "only a \"fixed\" support takes coordinates");
    return support;
  }
  const std::string list_path = f.PathOf("coordinates");
  const Json& list = AsArray(f.Required("coordinates"), list_path);
  if (list.empty()) throw InputError(list_path, "must list at least one coordinate");
  for (size_t k = 0; k < list.size(); ++k) {
    const std::string item_path = ElementPath(list_path, k);
    const int coordinate = AsChoice(list[k], item_path, "coordinate", kCoordinates);
    if (std::count(support.coordinates.begin(), support.coordinates.end(), coordinate) > 0) {
      throw InputError(item_path, "coordinate " + Shown(list[k]) + " listed twice");
    }
    support.coordinates.push_back(coordinate);
  }
  return support;
}

LoadSpec ReadLoad(const Json& json, const std::string& path, const std::vector<BeamSpec>& beams,
                  const std::vector<BodySpec>& bodies) {
  const Fields f(json, path, kLoadFields);
  LoadSpec load;
  load.path = path;
  if (f.Has("time_function")) load.function = ReadFunction(f.Required("time_function"), f.PathOf("time_function"));
  load.type = static_cast<LoadSpec::Type>(f.Choice("type", kLoadTypes));
  switch (load.type) {
    case LoadSpec::Type::kForce:
    case LoadSpec::Type::kFollower:
      load.node = ReadNodeRef(f, beams);
      load.value = f.Vector("value");
      break;
    case LoadSpec::Type::kMoment:
      load.node = ReadNodeRef(f, beams);
      load.moment = f.Number("value");
      break;
    case LoadSpec::Type::kDistributed:
      f.Forbid("node", "a distributed load acts on the whole beam and takes no node");
      load.beam = FindBeam(f, beams);
      load.value = f.Vector("value");
      break;
    case LoadSpec::Type::kGravity: {
      f.Forbid("beam", "gravity acts on every beam and takes no beam");
      f.Forbid("node", "gravity acts on every beam and takes no node");
      load.value = f.Vector("value");
      const bool has_mass = !bodies.empty() || std::any_of(beams.begin(), beams.end(),
                                                           [](const BeamSpec& b) { return b.section.rhoA > 0; });
      if (!has_mass) throw InputError(path, "gravity acts on rhoA and bodies, but every beam has rhoA = 0 and there are no bodies");
      break;
    }
  }
  return load;
}

std::vector<double> ReadLoadFactors(const Fields& f) {
  const std::string path = f.PathOf("load_factors");
  const Json& list = AsArray(f.Required("load_factors"), path);
  if (list.empty()) throw InputError(path, "must list at least one load factor");
  std::vector<double> factors;
  for (size_t k = 0; k < list.size(); ++k) {
    const std::string item_path = ElementPath(path, k);
    const double factor = AsNumber(list[k], item_path);
    if (!(factor > 0 && factor <= 1)) {
      throw InputError(item_path, "must be in (0, 1], got " + Show(factor));
    }
    if (!factors.empty() && !(factor > factors.back())) {
      throw InputError(item_path, "must exceed the previous factor " + Show(factors.back()) +
                                      ", got " + Show(factor));
    }
    factors.push_back(factor);
  }
  if (factors.back() != 1) {
    throw InputError(ElementPath(path, factors.size() - 1),
                     "the last load factor must be 1, got " + Show(factors.back()));
  }
  return factors;
}

DynamicOptions ReadDynamic(const Json& json) {
  const Fields f(json, "analysis", kDynamicFields);
  DynamicOptions dynamic;
  dynamic.end_time = f.Positive("end_time", dynamic.end_time);
  dynamic.time_step = f.Positive("time_step", dynamic.time_step);
  dynamic.min_time_step = f.Positive("min_time_step", dynamic.min_time_step);
  if (dynamic.min_time_step > dynamic.time_step) {
    throw InputError(f.PathOf("min_time_step"), "must not exceed time_step " + Show(dynamic.time_step) +
                                                    ", got " + Show(dynamic.min_time_step));
  }
  dynamic.rho_infinity = f.Number("rho_infinity", dynamic.rho_infinity);
  if (!(dynamic.rho_infinity >= 0 && dynamic.rho_infinity <= 1)) {
    throw InputError(f.PathOf("rho_infinity"), "must be in [0, 1], got " + Show(dynamic.rho_infinity));
  }
  dynamic.max_iterations = f.Integer("max_iterations", 1, dynamic.max_iterations);
  dynamic.tolerance = f.Positive("tolerance", dynamic.tolerance);
  dynamic.modified_newton = f.Bool("modified_newton", dynamic.modified_newton);
  dynamic.output_interval = f.Number("output_interval", dynamic.output_interval);
  if (!(dynamic.output_interval >= 0) || !std::isfinite(dynamic.output_interval)) {
    throw InputError(f.PathOf("output_interval"), "must be >= 0 and finite, got " + Show(dynamic.output_interval));
  }
  dynamic.integrator = static_cast<DynamicOptions::Integrator>(f.Choice("integrator", kIntegrators, 0));
  const bool adaptive = dynamic.integrator == DynamicOptions::Integrator::kDopri5;
  if (!adaptive) {
    f.Forbid("relative_tolerance", "only the adaptive \"dopri5\" integrator takes error tolerances");
    f.Forbid("absolute_tolerance", "only the adaptive \"dopri5\" integrator takes error tolerances");
  }
  dynamic.relative_tolerance = f.Positive("relative_tolerance", dynamic.relative_tolerance);
  dynamic.absolute_tolerance = f.Positive("absolute_tolerance", dynamic.absolute_tolerance);
  dynamic.max_steps = f.Integer("max_steps", 1, static_cast<int>(dynamic.max_steps));
  if (dynamic.integrator == DynamicOptions::Integrator::kRk4 || adaptive) {
    f.Forbid("rho_infinity", "only \"generalized_alpha\" takes rho_infinity");
    f.Forbid("max_iterations", "an explicit integrator does no Newton iterations");
    f.Forbid("tolerance", "an explicit integrator does no Newton iterations");
    f.Forbid("modified_newton", "an explicit integrator does no Newton iterations");
  } else if (dynamic.integrator == DynamicOptions::Integrator::kMidpoint) {
    f.Forbid("rho_infinity", "only \"generalized_alpha\" takes rho_infinity");
  }
  if (f.Has("damping")) {
    const Fields d(f.Required("damping"), f.PathOf("damping"), kDampingFields);
    dynamic.damping.strain_rate = d.Number("strain_rate", 0);
    dynamic.damping.mass_proportional = d.Number("mass_proportional", 0);
    for (const char* key : {"strain_rate", "mass_proportional"}) {
      const double value = d.Number(key, 0);
      if (!(value >= 0)) throw InputError(d.PathOf(key), "must be >= 0, got " + Show(value));
    }
  }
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

StaticOptions ReadAnalysis(const Json& json, const std::vector<BeamSpec>& beams) {
  if (json.is_object() && json.contains("type") && json["type"] == "dynamic") {
    StaticOptions analysis;
    analysis.type = StaticOptions::Type::kDynamic;
    analysis.path = "analysis";
    return analysis;  // the fields are read by ReadDynamic
  }
  const Fields f(json, "analysis", kAnalysisFields);
  StaticOptions analysis;
  analysis.path = f.path();
  analysis.type = static_cast<StaticOptions::Type>(f.Choice("type", kAnalysisTypes));
  if (analysis.type == StaticOptions::Type::kModes) {
    analysis.modes = f.Integer("modes", 1, analysis.modes);
  } else {
    f.Forbid("modes", "only a \"modes\" analysis takes a mode count");
  }
  analysis.solver = static_cast<StaticOptions::Solver>(f.Choice("solver", kSolvers, 0));
  analysis.control = static_cast<StaticOptions::Control>(f.Choice("control", kControls, 0));
  if (f.Has("load_factors")) {
    f.Forbid("load_steps", "give load_steps or load_factors, not both");
    analysis.load_factors = ReadLoadFactors(f);
  } else {
    analysis.load_steps = f.Integer("load_steps", 1, analysis.load_steps);
  }
  analysis.min_step = f.Positive("min_step", analysis.min_step);
  analysis.max_iterations = f.Integer("max_iterations", 1, analysis.max_iterations);
  analysis.tolerance = f.Positive("tolerance", analysis.tolerance);
  if (analysis.solver != StaticOptions::Solver::kCeres) {
    f.Forbid("ceres", "only the \"ceres\" solver takes ceres options");
  } else if (f.Has("ceres")) {
    const Fields ceres(f.Required("ceres"), f.PathOf("ceres"), kCeresFields);
    analysis.ceres.form = static_cast<CeresOptions::Form>(ceres.Choice("form", kCeresForms, 0));
    analysis.ceres.linear_solver = static_cast<CeresOptions::LinearSolver>(
        ceres.Choice("linear_solver", kCeresLinearSolvers, 0));
    analysis.ceres.trust_region =
        static_cast<CeresOptions::TrustRegion>(ceres.Choice("trust_region", kCeresTrustRegions, 0));
    if (analysis.ceres.trust_region == CeresOptions::TrustRegion::kDogleg &&
        analysis.ceres.linear_solver == CeresOptions::LinearSolver::kCgnr) {
      throw InputError(ceres.PathOf("trust_region"),
                       "dogleg needs a factorizing linear solver, not \"cgnr\"");
    }
  }
  if (analysis.control == StaticOptions::Control::kLoad) {
    f.Forbid("controlled", "only \"displacement\" control takes a controlled node");
    return analysis;
  }
  if (!f.Has("controlled")) {
    throw InputError(f.PathOf("controlled"), "required when control is \"displacement\"");
  }
  const Fields controlled(f.Required("controlled"), f.PathOf("controlled"), kControlledFields);
  analysis.controlled_node = ReadNodeRef(controlled, beams);
  analysis.controlled_coordinate = controlled.Choice("coordinate", kCoordinates);
  analysis.target = controlled.Number("target");
  return analysis;
}

OutputSpec ReadOutput(const Json& json, const std::vector<BeamSpec>& beams,
                      const std::vector<BodySpec>& bodies, bool dynamic) {
  const Fields f(json, "output", kOutputFields);
  OutputSpec output;
  output.path = f.path();
  f.ForEach("nodes", [&](const Json& node, const std::string& path) {
    output.nodes.push_back(ReadNodeRef(Fields(node, path, kNodeRefFields), beams));
  });
  if (!dynamic) {
    for (const char* key : {"bodies", "relative", "vtk"}) f.Forbid(key, "only a \"dynamic\" analysis writes this output");
  }
  f.ForEach("bodies", [&](const Json& body, const std::string& path) {
    output.bodies.push_back(FindBody(body, path, bodies));
  });
  f.ForEach("relative", [&](const Json& item, const std::string& path) {
    const Fields r(item, path, kRelativeFields);
    RelativeOutput relative;
    relative.path = path;
    relative.node = ReadNodeRef(r, beams);
    relative.body = FindBody(r.Required("body"), r.PathOf("body"), bodies);
    output.relative.push_back(relative);
  });
  output.vtk = f.Bool("vtk", output.vtk);
  output.shape = f.Bool("shape", output.shape);
  output.load_path = f.Bool("load_path", output.load_path);
  return output;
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

Scene ParseScene(const std::string& json_text, const std::string& source) {
  const Json root = Parse(json_text, source);
  if (!root.is_object()) throw InputError(source, "must be an object, got " + Shown(root));
  const Fields f(root, "", kTopFields);
  Scene scene;

  const Json& beams = AsArray(f.Required("beams"), "beams");
  if (beams.empty()) throw InputError("beams", "at least one beam required");
  double max_length = 0;
  for (size_t b = 0; b < beams.size(); ++b) {
    scene.beams.push_back(ReadBeam(beams[b], ElementPath("beams", b)));
    const BeamSpec& beam = scene.beams.back();
    for (size_t other = 0; other < b; ++other) {
      if (scene.beams[other].name == beam.name) {
        throw InputError(beam.path + ".name",
                         Quoted(beam.name) + " is already the name of " + scene.beams[other].path);
      }
    }
    max_length = std::max(max_length, beam.length);
  }

  f.ForEach("bodies", [&](const Json& body, const std::string& path) {
    scene.bodies.push_back(ReadBody(body, path));
    for (size_t other = 0; other + 1 < scene.bodies.size(); ++other) {
      if (scene.bodies[other].name == scene.bodies.back().name) {
        throw InputError(path + ".name", Quoted(scene.bodies.back().name) + " is already the name of " +
                                             scene.bodies[other].path);
      }
    }
  });
  f.ForEach("joints", [&](const Json& joint, const std::string& path) {
    if (joint.is_object() && joint.contains("points")) {
      scene.point_joints.push_back(ReadPointJoint(joint, path, scene.beams, scene.bodies, 1e-9 * max_length));
    } else {
      scene.joints.push_back(ReadJoint(joint, path, scene.beams, 1e-9 * max_length));
    }
  });
  f.ForEach("drives", [&](const Json& drive, const std::string& path) {
    scene.drives.push_back(ReadDrive(drive, path, scene.bodies));
  });
  f.ForEach("supports", [&](const Json& support, const std::string& path) {
    scene.supports.push_back(ReadSupport(support, path, scene.beams));
  });
  f.ForEach("loads", [&](const Json& load, const std::string& path) {
    scene.loads.push_back(ReadLoad(load, path, scene.beams, scene.bodies));
  });
  scene.analysis = ReadAnalysis(f.Required("analysis"), scene.beams);
  if (scene.analysis.type == StaticOptions::Type::kDynamic) {
    scene.dynamic = ReadDynamic(f.Required("analysis"));
    if (f.Has("initial")) scene.initial = ReadInitial(f.Required("initial"));
  } else {
    f.Forbid("initial", "only a \"dynamic\" analysis takes initial velocities");
    f.Forbid("bodies", "rigid bodies need a \"dynamic\" analysis");
    if (!scene.point_joints.empty()) {
      throw InputError(scene.point_joints.front().path, "joints with points (multipliers) need a \"dynamic\" analysis");
    }
    for (size_t k = 0; k < scene.loads.size(); ++k) {
      if (root["loads"][k].contains("time_function")) {
        throw InputError(scene.loads[k].path + ".time_function", "only a \"dynamic\" analysis takes time functions");
      }
    }
  }
  const bool dynamic = scene.analysis.type == StaticOptions::Type::kDynamic;
  scene.output = ReadOutput(f.Has("output") ? f.Required("output") : Json::object(), scene.beams,
                            scene.bodies, dynamic);
  return scene;
}

}  // namespace ancf
