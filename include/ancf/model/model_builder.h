#pragma once

// Builds a Model item by item, from C++ (no scene file): beams, rigid bodies, joints,
// supports, loads, drives and a driven coordinate (model_spec.h says what each field means).
//
//   ancf::ModelBuilder builder;
//   ancf::BeamSpec beam;
//   beam.name = "cantilever"; beam.length = 1; beam.elements = 8;
//   beam.section.EA = 1e7; beam.section.EI = 1;
//   const int b = builder.AddBeam(beam);
//   builder.AddSupport({ancf::SupportSpec::Type::kClamp, builder.Start(b)});
//   ancf::LoadSpec tip;
//   tip.node = builder.End(b); tip.value = {0, -3};
//   builder.AddLoad(tip);
//   const ancf::Model model = builder.Build();
//
// Each Add checks its item at once, against the items added before it (a joint's nodes must
// exist and coincide, gravity needs a mass, ...), and throws InputError naming the item and
// field with the offending value, exactly as a scene file's reader reports it:
// `beams[2].EI: must be >= 0, got -1`; the ranges (magnitudes, counts, names) are those of
// docs/scene-format.md, "Ranges". An item whose `path` is empty is named by its list and
// index ("beams[2]", "joints[0]": joints with and without points share one list, as in a
// scene file). A rejected item is not added; the builder stays usable.

#include <string>

#include <ancf/model/model.h>
#include <ancf/model/model_spec.h>

namespace ancf {

class ModelBuilder {
 public:
  // Returns the beam's index (NodeRef::beam). `direction` is normalized; an arc's length, and
  // a curve's start, direction, length and elements, are set from its shape (model_spec.h).
  int AddBeam(BeamSpec beam);
  // Returns the body's index (PointRef::body).
  int AddBody(BodySpec body);
  // A joint between two beam nodes, eliminated exactly.
  void AddJoint(JointSpec joint);
  // A joint with points (beam nodes, body points, the ground), enforced by multipliers
  // (dynamic analyses only). A prismatic joint's axis is normalized.
  void AddJoint(PointJointSpec joint);
  void AddSupport(SupportSpec support);
  void AddLoad(LoadSpec load);
  void AddDrive(DriveSpec drive);
  // Displacement control (at most one driven coordinate). An empty path names it "driven".
  void DriveCoordinate(DrivenCoordinate driven);

  // Node references of beam `beam`: its first and last node, and node `node` (0 ..
  // elements). `path` names the reference in errors (empty: the item it is given to names
  // it); @throws InputError at path + ".beam" or path + ".node" when there is no such beam
  // or node.
  NodeRef Start(int beam, const std::string& path = "") const { return Node(beam, 0, path); }
  NodeRef End(int beam, const std::string& path = "") const;
  NodeRef Node(int beam, int node, const std::string& path = "") const;
  // The index of the beam (body) named `name`; @throws InputError(path, "no beam named ...")
  // listing the names there are.
  int FindBeam(const std::string& name, const std::string& path) const;
  int FindBody(const std::string& name, const std::string& path) const;

  const ModelSpec& spec() const { return spec_; }
  // @throws InputError when there is no beam, or the supports, joints and driven coordinate
  // conflict (Model::Build).
  Model Build() const;

 private:
  void CheckNode(NodeRef* node, const std::string& default_path) const;
  void CheckPoint(PointRef* point, const std::string& default_path) const;
  std::string NextJointPath() const;
  std::string Describe(const NodeRef& node) const;
  std::string Describe(const PointRef& point) const;
  Eigen::Vector2d ReferencePoint(const PointRef& point) const;
  double CoincidenceTolerance() const;

  ModelSpec spec_;
  std::vector<BeamMesh> meshes_;  // of spec_.beams, for the reference positions of nodes
};

}  // namespace ancf
