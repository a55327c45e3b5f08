#pragma once

// The discrete model: beams meshed into elements, every node's 4 coordinates
// (x, y, slope_x, slope_y) in one "raw" vector x, and the linear constraints (supports,
// joints, a driven coordinate) eliminated so that
//
//     x(q, lambda) = T q + x0 + lambda x1,
//
// with q the free coordinates ("dofs"). Every constraint here is linear (Eq. 14, clamps,
// prescribed coordinates), so elimination is exact and costs nothing per iteration; the
// driven coordinate of displacement control sits in x1. Rigid bodies add 3 raw coordinates
// each (x, y, angle of the centre of mass) after the beams'; joints with points and drives
// are not linear and are left to the dynamic solver's multipliers (dynamics/constraints.h).
//
// Build with ModelBuilder (model_builder.h), which checks every item it is given; Build
// throws InputError naming the item when the constraints conflict. A Model holds its items'
// specifications (beams, bodies, loads, ...) for the layers above it, with the values derived
// from them (element length, node positions, the structure's size) computed once, here.

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <ancf/element/beam_element.h>
#include <ancf/model/model_spec.h>

namespace ancf {

// A raw coordinate written in the dofs: x_v = sum coef * q[dof] + offset + lambda * offset_rate.
struct CoordinateMap {
  std::vector<std::pair<int, double>> terms;  // (dof, coefficient)
  double offset = 0;
  double offset_rate = 0;
};

// A group of raw coordinates that one kernel reads (an element's 8, a node's slope), with
// the dofs they depend on and the local map: x_local = T_local q[dofs] + offsets.
struct Gather {
  std::vector<int> raw;                 // raw coordinate indices
  std::vector<int> dofs;                // distinct dofs, ascending
  Eigen::MatrixXd T;                    // raw.size() x dofs.size()
  Eigen::VectorXd offset, offset_rate;  // raw.size()
};

struct ModelElement {
  int beam = 0;
  BeamElement element;
  Gather gather;  // the element's 8 raw coordinates, Eq. 3-4 order
};

struct NodalLoad {
  LoadSpec::Type type;  // kForce, kMoment or kFollower
  int load = 0;         // index into Model::loads()
  int node_raw = 0;     // raw index of the node's x coordinate
  Eigen::Vector2d value = Eigen::Vector2d::Zero();
  double moment = 0;
  Gather gather;  // the node's 4 raw coordinates
  std::string path;
};

// A distributed load or gravity as its constant consistent vector in raw coordinates.
struct DistributedLoadVector {
  int load = 0;  // index into Model::loads()
  Eigen::VectorXd value;
};

// What a raw coordinate is: a node position, a node slope, a body position, a body angle.
enum class RawKind { kPosition, kSlope, kBodyPosition, kBodyAngle };

// The signed angle from a to b in (-pi, pi]: how far a slope turned between two states.
inline double TurnAngle(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
}

struct LinearConstraint;  // model.cc: one equation of the elimination

class Model {
 public:
  // @pre every item was checked (ModelBuilder does). @throws InputError when the
  // constraints conflict, or the driven coordinate has nothing to drive.
  static Model Build(const ModelSpec& spec);

  // The items the model was built from, in the order they were added; beams' and bodies'
  // indices are those of NodeRef::beam and PointRef::body.
  const ModelSpec& spec() const { return spec_; }
  const std::vector<BeamSpec>& beams() const { return spec_.beams; }
  const std::vector<BodySpec>& bodies() const { return spec_.bodies; }
  const std::vector<LoadSpec>& loads() const { return spec_.loads; }
  const std::vector<PointJointSpec>& point_joints() const { return spec_.point_joints; }
  const std::vector<DriveSpec>& drives() const { return spec_.drives; }
  // Displacement control's driven coordinate, if any.
  const std::optional<DrivenCoordinate>& driven() const { return spec_.driven; }
  // Reference mesh of beam `beam`: node positions and tangents, element lengths.
  const BeamMesh& mesh(int beam) const { return meshes_[beam]; }
  // Total mass: beams' rhoA times length, plus the bodies'.
  double mass() const;
  // Names the first beam whose Gauss axial rule will lock (membrane locking: the answer
  // converges at second order in the mesh, to a stiffer one) and the rule that does not;
  // empty if none. Gauss rules lock from EA L^2/EI ~ 1e5 on straight beams and ~1e3 on
  // curved ones (docs/locking-study.md, docs/kernels.md).
  std::string MembraneLockingWarning() const;
  // @throws InputError naming the first item that only a dynamic analysis can take (a rigid
  // body, a joint with points, a drive, a load's time function).
  void RequireStatic() const;
  int num_raw() const { return static_cast<int>(raw_.size()); }
  int num_dofs() const { return num_dofs_; }
  const std::vector<ModelElement>& elements() const { return elements_; }
  const std::vector<NodalLoad>& nodal_loads() const { return nodal_loads_; }
  // Constant consistent load vector (distributed loads and gravity, also on bodies) in raw
  // coordinates, at load factor 1; empty when the model has none. Per load, for time functions:
  const Eigen::VectorXd& distributed_load() const { return distributed_load_; }
  const std::vector<DistributedLoadVector>& distributed_loads() const { return distributed_loads_; }

  // Reference position of beam node `node` of beam `beam`.
  Eigen::Vector2d NodePosition(int beam, int node) const { return reference_.segment<2>(RawIndex(beam, node, 0)); }
  // Raw index of coordinate c of beam node `ref`.
  int RawIndex(const NodeRef& ref, int c) const { return beam_offset_[ref.beam] + 4 * ref.node + c; }
  int RawIndex(int beam, int node, int c) const { return beam_offset_[beam] + 4 * node + c; }
  // Raw index of coordinate c (0 x, 1 y, 2 angle) of rigid body `body`; they follow the beams'.
  int BodyRawIndex(int body, int c) const { return body_offset_ + 3 * body + c; }
  RawKind Kind(int v) const;
  const CoordinateMap& raw(int v) const { return raw_[v]; }
  // Reference (unloaded) raw coordinates and the dofs there.
  const Eigen::VectorXd& reference() const { return reference_; }
  Eigen::VectorXd ReferenceDofs() const;
  // x(q, lambda).
  Eigen::VectorXd Expand(const Eigen::VectorXd& q, double lambda) const;
  // x' = T q' at a constant load factor (dynamics).
  Eigen::VectorXd ExpandVelocity(const Eigen::VectorXd& v) const;
  // Raw coordinate that a dof stands for (its own value), for scaling and messages.
  int DofRaw(int dof) const { return dof_raw_[dof]; }
  // "beam \"name\" node 3 slope_x", for messages.
  std::string DescribeRaw(int v) const;
  // Size of the structure: the largest beam length (scales position tolerances).
  double length_scale() const { return length_scale_; }
  // Per dof, the size its steps are measured against: length_scale() for positions, 1 for
  // slopes (the Newton step tests of the static and dynamic solvers).
  Eigen::VectorXd StepScale() const;
  // The path of the first follower load, or empty: the solvers that need a potential or a
  // symmetric tangent refuse follower loads by naming it.
  std::string FirstFollowerLoad() const;
  // The map from the dofs to the given raw coordinates.
  Gather MakeGather(const std::vector<int>& raw) const;

 private:
  // The steps of Build.
  void LayOut();
  void Eliminate(const std::vector<LinearConstraint>& constraints);
  void MakeElements();
  void MakeLoads();

  ModelSpec spec_;
  std::vector<BeamMesh> meshes_;
  std::vector<int> beam_offset_;
  int body_offset_ = 0;
  std::vector<CoordinateMap> raw_;
  std::vector<int> dof_raw_;
  int num_dofs_ = 0;
  Eigen::VectorXd reference_;
  std::vector<ModelElement> elements_;
  std::vector<NodalLoad> nodal_loads_;
  Eigen::VectorXd distributed_load_;
  std::vector<DistributedLoadVector> distributed_loads_;
  double length_scale_ = 1;
};

}  // namespace ancf
