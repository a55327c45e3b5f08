#include "ancf/model/model_builder.h"

#include <algorithm>
#include <cmath>

#include <ancf/input_error.h>

#include "common/format.h"
#include "common/planar.h"
#include "common/require.h"
#include "model/beam_mesh.h"

namespace ancf {
namespace {

// Elements in a model, all beams together: far above any real mesh (10 000 elements solve in
// 0.3 s), and within ~8 GB for a static solve at ~4 kB an element (model, tangent and its
// factorization; measured: 200 000 elements, 0.81 GB), a third of a 24 GiB machine, so
// scaling studies reach 1e6 elements. A typo is refused before it allocates.
constexpr long kMaxElements = 2000000;
// Names become CSV column prefixes and message text: no control characters, a sane length.
constexpr size_t kMaxNameLength = 128;

std::string ShowPoint(const Eigen::Vector2d& p) {
  return "(" + Show(p.x()) + ", " + Show(p.y()) + ")";
}

std::string IndexedPath(const char* list, size_t index) {
  return std::string(list) + "[" + std::to_string(index) + "]";
}

void NameOnce(std::string* path, const char* list, size_t index) {
  if (path->empty()) *path = IndexedPath(list, index);
}

template <typename Item>
std::string Names(const std::vector<Item>& items) {
  std::string out;
  for (const Item& item : items) out += (out.empty() ? "" : ", ") + item.name;
  return out;
}

template <typename Item>
void RequireUniqueName(const Item& item, const std::vector<Item>& earlier) {
  const std::string path = item.path + ".name";
  if (item.name.empty()) throw InputError(path, "must not be empty");
  if (item.name.size() > kMaxNameLength) {
    throw InputError(path,
                     "at most " + std::to_string(kMaxNameLength) + " bytes, got " + std::to_string(item.name.size()));
  }
  const auto control = [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; };
  if (std::any_of(item.name.begin(), item.name.end(), control)) {
    throw InputError(path, "must not contain control characters (newline, tab, ...), got " + Quote(item.name));
  }
  for (const Item& other : earlier) {
    if (other.name == item.name) {
      throw InputError(item.path + ".name", Quote(item.name) + " is already the name of " + other.path);
    }
  }
}

// The rules of each time function type: a spin-up needs a positive duration, a table at
// least two points with t ascending.
void CheckFunction(const TimeFunction& fn, const std::string& path) {
  switch (fn.type) {
    case TimeFunction::Type::kConstant: RequireBounded(fn.value, path + ".value"); break;
    case TimeFunction::Type::kRamp: RequireBounded(fn.rate, path + ".rate"); break;
    case TimeFunction::Type::kSpinUp:
      RequireBounded(fn.speed, path + ".speed");
      RequireMagnitude(fn.time, path + ".time");
      break;
    case TimeFunction::Type::kHarmonic:
      RequireBounded(fn.amplitude, path + ".amplitude");
      RequireBounded(fn.frequency, path + ".frequency");
      RequireBounded(fn.phase, path + ".phase");
      break;
    case TimeFunction::Type::kTable:
      if (fn.points.size() < 2) throw InputError(path + ".points", "must list at least 2 [t, f] points");
      for (size_t k = 0; k < fn.points.size(); ++k)
        RequireBounded(fn.points[k], path + ".points[" + std::to_string(k) + "]");
      for (size_t k = 1; k < fn.points.size(); ++k) {
        if (!(fn.points[k].x() > fn.points[k - 1].x())) {
          throw InputError(
              path + ".points[" + std::to_string(k) + "]",
              "t must exceed the previous point's " + Show(fn.points[k - 1].x()) + ", got " + Show(fn.points[k].x()));
        }
      }
      break;
    default: break;
  }
}

// An index into a list of `count` items (a NodeRef::beam, a PointRef::body).
void CheckIndex(int index, size_t count, const char* what, const std::string& path) {
  if (index < 0 || index >= static_cast<int>(count)) {
    throw InputError(path, std::string("no ") + what + " " + std::to_string(index) + " (the model has " +
                               std::to_string(count) + ")");
  }
}

// A beam's direction or a curve's tangent: nonzero and finite, made a unit vector.
void NormalizeDirection(Eigen::Vector2d* v, const std::string& path) {
  const double norm = v->stableNorm();
  if (!(norm > 0) || !std::isfinite(norm)) {
    throw InputError(path, "must be a nonzero finite direction, got " + ShowPoint(*v));
  }
  if (norm != 1) *v /= norm;
}

// A straight beam's or an arc's start point and direction.
void CheckStart(BeamSpec* beam) {
  RequireBounded(beam->start, beam->path + ".start");
  NormalizeDirection(&beam->direction, beam->path + ".direction");
}

// The length of an arc or a curve comes from its shape: a length given as well is refused
// rather than silently replaced.
void RequireNoLength(const BeamSpec& beam, const char* shape) {
  if (beam.length != 0) {
    throw InputError(beam.path + ".length",
                     std::string("is set by the ") + shape + "'s shape; leave it 0, got " + Show(beam.length));
  }
}

void CheckArc(BeamSpec* beam) {
  CheckStart(beam);
  RequireNoLength(*beam, "arc");
  RequireMagnitude(beam->radius, beam->path + ".radius");
  RequireBounded(beam->angle, beam->path + ".angle");
  if (beam->angle == 0) throw InputError(beam->path + ".angle", "must not be 0 (a straight beam has no radius)");
  beam->length = beam->radius * std::abs(beam->angle);
  if (!(beam->length <= kMaxMagnitude)) {
    throw InputError(beam->path + ".radius", "radius |angle| = " + Show(beam->length) + " exceeds " +
                                                 Show(kMaxMagnitude) + ", got radius " + Show(beam->radius));
  }
}

// A curve's points and tangents; it takes one element per interval, starts at its first
// point along its first tangent.
void CheckCurve(BeamSpec* beam) {
  const std::string& path = beam->path;
  const size_t n = beam->points.size();
  if (n < 2) throw InputError(path + ".points", "must list at least 2 points, got " + std::to_string(n));
  if (beam->tangents.size() != n) {
    throw InputError(path + ".tangents", "must give one tangent per point (" + std::to_string(n) + "), got " +
                                             std::to_string(beam->tangents.size()));
  }
  RequireNoLength(*beam, "curve");
  if (beam->elements != 1 && beam->elements != static_cast<int>(n) - 1) {
    throw InputError(path + ".elements", "a curve has one element per interval (" + std::to_string(n - 1) + "), got " +
                                             std::to_string(beam->elements));
  }
  for (size_t k = 0; k < n; ++k) {
    const std::string index = "[" + std::to_string(k) + "]";
    RequireBounded(beam->points[k], path + ".points" + index);
    NormalizeDirection(&beam->tangents[k], path + ".tangents" + index);
    if (k > 0 && beam->points[k] == beam->points[k - 1]) {
      throw InputError(path + ".points" + index, "equals the previous point " + ShowPoint(beam->points[k]));
    }
  }
  // One element bends through less than a half turn: each end's tangent within 90 degrees of
  // its chord (a tangent against the chord is a typo or needs more points).
  for (size_t k = 0; k + 1 < n; ++k) {
    const Eigen::Vector2d chord = beam->points[k + 1] - beam->points[k];
    for (size_t end : {k, k + 1}) {
      if (!(beam->tangents[end].dot(chord) > 0)) {
        throw InputError(path + ".tangents[" + std::to_string(end) + "]",
                         "turns 90 degrees or more from the chord from points[" + std::to_string(k) + "] to points[" +
                             std::to_string(k + 1) + "]; add points between them");
      }
    }
  }
  beam->elements = static_cast<int>(n) - 1;
  beam->start = beam->points[0];
  beam->direction = beam->tangents[0];
}

// At least one element; at most kMaxElements in the model, this beam's with the earlier ones'.
void CheckElementCount(const BeamSpec& beam, const std::vector<BeamSpec>& earlier) {
  const std::string path = beam.path + ".elements";
  RequireCount(beam.elements, 1, kMaxElements, path);
  long total = beam.elements;
  for (const BeamSpec& other : earlier) total += other.elements;
  if (total > kMaxElements) {
    throw InputError(path, "the model would have " + std::to_string(total) + " elements, at most " +
                               std::to_string(kMaxElements) + " (all beams together), got " +
                               std::to_string(beam.elements) + " here");
  }
}

}  // namespace

int ModelBuilder::AddBeam(BeamSpec beam) {
  NameOnce(&beam.path, "beams", spec_.beams.size());
  RequireUniqueName(beam, spec_.beams);
  switch (beam.shape) {
    case BeamSpec::Shape::kStraight:
      CheckStart(&beam);
      RequireMagnitude(beam.length, beam.path + ".length");
      break;
    case BeamSpec::Shape::kArc: CheckArc(&beam); break;
    case BeamSpec::Shape::kCurve: CheckCurve(&beam); break;
  }
  CheckElementCount(beam, spec_.beams);
  BeamMesh mesh = MeshBeam(beam);
  if (beam.shape == BeamSpec::Shape::kCurve) {
    beam.length = 0;
    for (double l : mesh.element_length) beam.length += l;
  }
  for (int k = 0; k < beam.elements; ++k) {
    const ElementParameters element = ElementOf(beam, mesh, k);
    if (!(element.length >= kMinMagnitude)) {
      throw InputError(beam.path + ".length", "the element length " + Show(beam.length) + " / " +
                                                  std::to_string(beam.elements) + " = " + Show(element.length) +
                                                  " is below " + Show(kMinMagnitude));
    }
    // The element's own rules and messages; the elements are built again by Model::Build.
    // A straight beam's elements are all alike: one stands for them.
    BeamElement::Create(element, beam.path);
    if (beam.shape == BeamSpec::Shape::kStraight) break;
  }
  // Once the section's values are in range: the beam's length sets its softest bending mode.
  const double shortest = *std::min_element(mesh.element_length.begin(), mesh.element_length.end());
  RequireResolvableBending(beam.section.EA, beam.section.EI, beam.length, shortest, beam.path + ".EI");
  spec_.beams.push_back(std::move(beam));
  meshes_.push_back(std::move(mesh));
  return static_cast<int>(spec_.beams.size()) - 1;
}

int ModelBuilder::AddBody(BodySpec body) {
  NameOnce(&body.path, "bodies", spec_.bodies.size());
  RequireUniqueName(body, spec_.bodies);
  RequireBounded(body.position, body.path + ".position");
  RequireBounded(body.angle, body.path + ".angle");
  RequireMagnitude(body.mass, body.path + ".mass");
  RequireMagnitude(body.inertia, body.path + ".inertia");
  spec_.bodies.push_back(std::move(body));
  return static_cast<int>(spec_.bodies.size()) - 1;
}

NodeRef ModelBuilder::End(int beam, const std::string& path) const {
  Node(beam, 0, path);  // checks the beam index
  return Node(beam, spec_.beams[beam].elements, path);
}

NodeRef ModelBuilder::Node(int beam, int node, const std::string& path) const {
  NodeRef ref{beam, node, path.empty() ? "node" : path};
  CheckNode(&ref, ref.path);
  ref.path = path;
  return ref;
}

void ModelBuilder::CheckNode(NodeRef* node, const std::string& default_path) const {
  if (node->path.empty()) node->path = default_path;
  CheckIndex(node->beam, spec_.beams.size(), "beam", node->path + ".beam");
  const BeamSpec& beam = spec_.beams[node->beam];
  if (node->node < 0 || node->node > beam.elements) {
    throw InputError(node->path + ".node", "beam " + Quote(beam.name) + " has nodes 0.." +
                                               std::to_string(beam.elements) + ", got " + std::to_string(node->node));
  }
}

int ModelBuilder::FindBeam(const std::string& name, const std::string& path) const {
  for (size_t b = 0; b < spec_.beams.size(); ++b) {
    if (spec_.beams[b].name == name) return static_cast<int>(b);
  }
  throw InputError(path, "no beam named " + Quote(name) + "; beams: " + Names(spec_.beams));
}

int ModelBuilder::FindBody(const std::string& name, const std::string& path) const {
  for (size_t b = 0; b < spec_.bodies.size(); ++b) {
    if (spec_.bodies[b].name == name) return static_cast<int>(b);
  }
  throw InputError(
      path, "no body named " + Quote(name) +
                (spec_.bodies.empty() ? std::string("; the model has no bodies") : "; bodies: " + Names(spec_.bodies)));
}

void ModelBuilder::CheckPoint(PointRef* point, const std::string& default_path) const {
  if (point->path.empty()) point->path = default_path;
  switch (point->kind) {
    case PointRef::Kind::kNode: CheckNode(&point->node, point->path); break;
    case PointRef::Kind::kBody:
      CheckIndex(point->body, spec_.bodies.size(), "body", point->path + ".body");
      RequireBounded(point->point, point->path + ".point");
      break;
    case PointRef::Kind::kGround: RequireBounded(point->point, point->path + ".ground"); break;
  }
}

std::string ModelBuilder::Describe(const NodeRef& node) const {
  return "beam " + Quote(spec_.beams[node.beam].name) + " node " + std::to_string(node.node);
}

std::string ModelBuilder::Describe(const PointRef& point) const {
  switch (point.kind) {
    case PointRef::Kind::kNode: return Describe(point.node);
    case PointRef::Kind::kBody:
      return "body " + Quote(spec_.bodies[point.body].name) + " point " + ShowPoint(point.point);
    case PointRef::Kind::kGround: break;
  }
  return "ground point " + ShowPoint(point.point);
}

Eigen::Vector2d ModelBuilder::ReferencePoint(const PointRef& point) const {
  switch (point.kind) {
    case PointRef::Kind::kNode: return meshes_[point.node.beam].position[point.node.node];
    case PointRef::Kind::kBody: {
      const BodySpec& body = spec_.bodies[point.body];
      return body.position + Rotate(body.angle, point.point);
    }
    case PointRef::Kind::kGround: break;
  }
  return point.point;
}

// Joined points must coincide in the reference to within 1e-9 of the structure's size: the
// positions are given to ~9 digits at best.
double ModelBuilder::CoincidenceTolerance() const {
  double length = 0;
  for (const BeamSpec& beam : spec_.beams) length = std::max(length, beam.length);
  return 1e-9 * length;
}

void ModelBuilder::AddJoint(JointSpec joint) {
  if (joint.path.empty()) joint.path = NextJointPath();
  const std::string nodes = joint.path + ".nodes";
  CheckNode(&joint.a, nodes + "[0]");
  CheckNode(&joint.b, nodes + "[1]");
  if (joint.a.beam == joint.b.beam && joint.a.node == joint.b.node) {
    throw InputError(nodes, "joins " + Describe(joint.a) + " to itself");
  }
  const Eigen::Vector2d pa = meshes_[joint.a.beam].position[joint.a.node];
  const Eigen::Vector2d pb = meshes_[joint.b.beam].position[joint.b.node];
  if ((pa - pb).norm() > CoincidenceTolerance()) {
    throw InputError(nodes, Describe(joint.a) + " is at " + ShowPoint(pa) + " but " + Describe(joint.b) + " is at " +
                                ShowPoint(pb) + "; joined nodes must coincide");
  }
  spec_.joints.push_back(std::move(joint));
}

void ModelBuilder::AddJoint(PointJointSpec joint) {
  if (joint.path.empty()) joint.path = NextJointPath();
  const std::string points = joint.path + ".points";
  CheckPoint(&joint.a, points + "[0]");
  CheckPoint(&joint.b, points + "[1]");
  using Kind = PointRef::Kind;
  const Kind a = joint.a.kind, b = joint.b.kind;
  if (a == Kind::kNode && b == Kind::kNode) {
    throw InputError(points, "joins two beam nodes: list them as \"nodes\" (eliminated exactly, no multipliers)");
  }
  if (a == Kind::kGround && b == Kind::kGround) throw InputError(points, "joins the ground to itself");
  if (a == Kind::kBody && b == Kind::kBody && joint.a.body == joint.b.body) {
    throw InputError(points, "joins body " + Quote(spec_.bodies[joint.a.body].name) + " to itself");
  }
  const bool prismatic = joint.type == PointJointSpec::Type::kPrismatic;
  if (joint.type == PointJointSpec::Type::kRigid && (a != Kind::kNode || b == Kind::kNode)) {
    throw InputError(points, "a rigid joint with points welds a beam node (first) to a body or the ground (second)");
  }
  if (prismatic) {
    if (b == Kind::kNode) {
      throw InputError(points + "[1]",
                       "the line of a prismatic joint belongs to a body or the ground, not a beam node");
    }
    if (a == Kind::kGround) throw InputError(points + "[0]", "the ground cannot slide: list the sliding point first");
    const double norm = joint.axis.norm();
    if (!(norm > 0) || !std::isfinite(norm)) {
      throw InputError(joint.path + ".axis", "must be a nonzero direction, got " + ShowPoint(joint.axis));
    }
    joint.axis /= norm;
  }
  const Eigen::Vector2d pa = ReferencePoint(joint.a), pb = ReferencePoint(joint.b);
  const Eigen::Vector2d d = pa - pb;
  const double off = prismatic ? std::abs(joint.axis.x() * d.y() - joint.axis.y() * d.x()) : d.norm();
  if (off > CoincidenceTolerance()) {
    throw InputError(
        points,
        Describe(joint.a) + " is at " + ShowPoint(pa) + " but " + Describe(joint.b) + " is at " + ShowPoint(pb) +
            (prismatic ? "; the sliding point must start on the joint's line" : "; joined points must coincide"));
  }
  spec_.point_joints.push_back(std::move(joint));
}

void ModelBuilder::AddSupport(SupportSpec support) {
  NameOnce(&support.path, "supports", spec_.supports.size());
  CheckNode(&support.node, support.path);
  const std::string list = support.path + ".coordinates";
  if (support.type != SupportSpec::Type::kFixed) {
    if (!support.coordinates.empty()) throw InputError(list, "only a \"fixed\" support takes coordinates");
  } else if (support.coordinates.empty()) {
    throw InputError(list, "must list at least one coordinate");
  }
  for (size_t k = 0; k < support.coordinates.size(); ++k) {
    const int c = support.coordinates[k];
    const std::string item = list + "[" + std::to_string(k) + "]";
    if (c < kX || c > kSlopeY)
      throw InputError(item, "must be 0..3 (x, y, slope_x, slope_y), got " + std::to_string(c));
    if (std::count(support.coordinates.begin(), support.coordinates.begin() + k, c) > 0) {
      throw InputError(item, std::string("coordinate \"") + kCoordinateNames[c] + "\" listed twice");
    }
  }
  spec_.supports.push_back(std::move(support));
}

void ModelBuilder::AddLoad(LoadSpec load) {
  NameOnce(&load.path, "loads", spec_.loads.size());
  if (load.function) CheckFunction(*load.function, load.path + ".time_function");
  RequireBounded(load.value, load.path + ".value");
  switch (load.type) {
    case LoadSpec::Type::kForce:
    case LoadSpec::Type::kFollower: CheckNode(&load.node, load.path); break;
    case LoadSpec::Type::kMoment:
      CheckNode(&load.node, load.path);
      RequireBounded(load.moment, load.path + ".value");
      break;
    case LoadSpec::Type::kDistributed: CheckIndex(load.beam, spec_.beams.size(), "beam", load.path + ".beam"); break;
    case LoadSpec::Type::kGravity: {
      const bool has_mass = !spec_.bodies.empty() || std::any_of(spec_.beams.begin(), spec_.beams.end(),
                                                                 [](const BeamSpec& b) { return b.section.rhoA > 0; });
      if (!has_mass) {
        throw InputError(load.path,
                         "gravity acts on rhoA and bodies, but every beam has rhoA = 0 and there are no bodies");
      }
      break;
    }
  }
  spec_.loads.push_back(std::move(load));
}

void ModelBuilder::AddDrive(DriveSpec drive) {
  NameOnce(&drive.path, "drives", spec_.drives.size());
  CheckIndex(drive.body, spec_.bodies.size(), "body", drive.path + ".body");
  if (drive.coordinate < 0 || drive.coordinate > 2) {
    throw InputError(drive.path + ".coordinate", "must be 0..2 (x, y, angle), got " + std::to_string(drive.coordinate));
  }
  CheckFunction(drive.function, drive.path + ".function");
  const double start = drive.function(0)(0);
  if (start != 0) {
    throw InputError(drive.path + ".function",
                     "must be 0 at t = 0 (the body starts at its reference), got " + Show(start));
  }
  spec_.drives.push_back(std::move(drive));
}

void ModelBuilder::DriveCoordinate(DrivenCoordinate driven) {
  if (driven.path.empty()) driven.path = "driven";
  if (spec_.driven)
    throw InputError(driven.path,
                     "a model drives one coordinate at most; " + spec_.driven->path + " is driven already");
  CheckNode(&driven.node, driven.path);
  if (driven.coordinate < kX || driven.coordinate > kSlopeY) {
    throw InputError(driven.path + ".coordinate",
                     "must be 0..3 (x, y, slope_x, slope_y), got " + std::to_string(driven.coordinate));
  }
  RequireBounded(driven.target, driven.path + ".target");
  spec_.driven = std::move(driven);
}

Model ModelBuilder::Build() const {
  if (spec_.beams.empty()) throw InputError("beams", "at least one beam required");
  return Model::Build(spec_);
}

std::string ModelBuilder::NextJointPath() const {
  return IndexedPath("joints", spec_.joints.size() + spec_.point_joints.size());
}

}  // namespace ancf
