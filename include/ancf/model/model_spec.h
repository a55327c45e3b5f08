#pragma once

// What a model is made of, as plain data: beams, joints, supports, loads, rigid bodies, joints
// with points, drives and time functions (docs/scene-format.md gives each field's meaning and
// rules). Hand them to ModelBuilder (model_builder.h), which checks each one as it is added
// and builds the Model. Every item keeps `path`, the name errors give it ("beams[1]",
// "loads[0]"; ModelBuilder fills it in when it is empty), so a problem found at any later
// stage names the item and field it comes from.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <ancf/element/beam_element.h>

namespace ancf {

// A node of a beam: node 0 is the start, node `elements` the end.
struct NodeRef {
  int beam = 0;  // index into ModelSpec::beams
  int node = 0;  // 0 .. beams[beam].elements
  std::string path;
};

// A beam and its reference (stress-free) shape, meshed into `elements` elements:
//  - kStraight: from `start` along `direction` (any nonzero length: ModelBuilder makes it a
//    unit vector), `length` long, in equal elements;
//  - kArc: from `start`, tangent to `direction` there, a circular arc of `radius` turning
//    through `angle` (radians, > 0 counterclockwise, < 0 clockwise), in equal elements;
//    ModelBuilder sets `length` to radius |angle| (leave it 0);
//  - kCurve: through `points` with tangents along `tangents` (one per point, any nonzero
//    length: ModelBuilder makes them unit vectors), one element per interval whose length is
//    the arc length of its Hermite cubic; ModelBuilder sets start, direction, length and
//    elements (leave length 0, elements 1).
// A curved beam's elements are stress-free in the interpolated shape itself.
struct BeamSpec {
  enum class Shape { kStraight, kArc, kCurve };
  std::string name;  // unique among the beams, not empty
  Shape shape = Shape::kStraight;
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();
  double length = 0;
  int elements = 1;
  double radius = 0, angle = 0;                   // kArc
  std::vector<Eigen::Vector2d> points, tangents;  // kCurve
  BeamSection section;
  std::string path;
};

// A beam's reference mesh: each node's position and unit tangent (its reference slope), and
// each element's length.
struct BeamMesh {
  std::vector<Eigen::Vector2d> position, tangent;  // elements + 1
  std::vector<double> element_length;              // elements
};
// @pre `beam` was checked (ModelBuilder::AddBeam). @throws InputError for a curve interval
// whose element length cannot be found (a tangent turning back on the chord).
BeamMesh MeshBeam(const BeamSpec& beam);

// Joins two beam nodes at the same point. Revolute: positions shared, slopes independent
// (Eq. 14). Rigid: positions shared and slope b = R(phi) slope a, phi the angle between
// the reference slopes (phi = 0 for collinear beams: slopes shared).
struct JointSpec {
  enum class Type { kRevolute, kRigid };
  Type type = Type::kRevolute;
  NodeRef a, b;
  std::string path;
};

// Node coordinate indices: 0 = x, 1 = y, 2 = slope_x, 3 = slope_y, and their scene names.
enum Coordinate { kX = 0, kY = 1, kSlopeX = 2, kSlopeY = 3 };
inline constexpr const char* kCoordinateNames[4] = {"x", "y", "slope_x", "slope_y"};

// Clamp: position fixed and slope direction fixed at its reference (the slope may stretch).
// Pin: position fixed. Fixed: the listed coordinates held at their reference values.
struct SupportSpec {
  enum class Type { kClamp, kPin, kFixed };
  Type type = Type::kClamp;
  NodeRef node;
  std::vector<int> coordinates;  // kFixed only
  std::string path;
};

// A scalar function of time f(t) with exact f' and f'' (dynamic analyses): the factor of a
// load, or the motion of a driven body coordinate. Constant: value. Ramp: rate t. Spin-up
// (Simo & Vu-Quoc, D2): (speed/T)[t^2/2 + (T/2pi)^2 (cos(2pi t/T) - 1)] for t <= T, then
// speed (t - T/2). Harmonic: amplitude sin(frequency t + phase). Table: piecewise linear
// through `points` (t ascending), constant outside; its f'' is 0 (kinks are not smoothed).
struct TimeFunction {
  // kCustom: a caller's function returning (f, f', f'') at t (no scene file name; e.g. a
  // Python callable through the Python package). Called once or twice per force evaluation.
  enum class Type { kConstant, kRamp, kSpinUp, kHarmonic, kTable, kCustom };
  Type type = Type::kConstant;
  double value = 1;                                // constant
  double rate = 0;                                 // ramp
  double speed = 0, time = 0;                      // spin-up
  double amplitude = 0, frequency = 0, phase = 0;  // harmonic
  std::vector<Eigen::Vector2d> points;             // table: (t, f)
  std::function<Eigen::Vector3d(double)> custom;   // custom
  // f(t), f'(t), f''(t).
  Eigen::Vector3d operator()(double t) const;
};

// Loads, all scaled by the load factor (and, in dynamic analyses, by their time function).
// Force: dead nodal force (global frame). Moment:
// nodal moment M_z. Follower: nodal force given in the node's tangent frame (components
// along the slope direction and normal to it), turning with it. Distributed: constant load
// per unit length on one beam (global frame). Gravity: acceleration g on every beam's rhoA.
struct LoadSpec {
  enum class Type { kForce, kMoment, kFollower, kDistributed, kGravity };
  Type type = Type::kForce;
  NodeRef node;                                     // force, moment, follower
  int beam = -1;                                    // distributed
  Eigen::Vector2d value = Eigen::Vector2d::Zero();  // force, follower, distributed, gravity
  double moment = 0;                                // moment
  std::optional<TimeFunction> function;             // dynamics: factor f(t); none: 1
  std::string path;
};

// A planar rigid body: centre of mass `position`, orientation `angle`, mass and moment of
// inertia about the centre of mass. Its coordinates are (x, y, angle) of the centre of mass.
struct BodySpec {
  std::string name;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double angle = 0;
  double mass = 0;
  double inertia = 0;
  std::string path;
};

// A point of a joint with multipliers: a beam node, a point of a body (`point` in the body's
// frame, relative to its centre of mass) or a fixed point of the ground (`point` global).
struct PointRef {
  enum class Kind { kNode, kBody, kGround };
  Kind kind = Kind::kGround;
  NodeRef node;                                     // kNode
  int body = -1;                                    // kBody: index into ModelSpec::bodies
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  // kBody (body frame), kGround (global)
  std::string path;
};

// Joints that involve bodies or the ground through "points", enforced by Lagrange
// multipliers (they are nonlinear in a body's angle). Revolute: a and b coincide. Rigid: a
// beam node `a` welded to `b`: positions coincide and a's slope keeps its reference direction
// in b's frame. Prismatic: a slides on the line through b along `axis` (fixed in b's frame;
// given in global coordinates at the reference), and when a is a body its angle relative to
// b stays at its reference.
struct PointJointSpec {
  enum class Type { kRevolute, kRigid, kPrismatic };
  Type type = Type::kRevolute;
  PointRef a, b;
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();  // prismatic, unit, global at reference
  std::string path;
};

// A prescribed motion: coordinate `coordinate` (0 x, 1 y, 2 angle) of body `body` equals its
// reference value + f(t), enforced by a multiplier (its velocity and acceleration terms
// come from f' and f'').
struct DriveSpec {
  int body = 0;
  int coordinate = 2;
  TimeFunction function;
  std::string path;
};

// Displacement control of a static load path: coordinate `coordinate` of `node` is driven
// from its reference value to `target` as x = ref + lambda (target - ref) while the load
// factor lambda runs 0 -> 1 (together with the loads), and the solvers report the reaction
// there: the way past limit points of the load-displacement curve.
struct DrivenCoordinate {
  NodeRef node;
  int coordinate = kY;
  double target = 0;
  std::string path;
};

// Everything a Model is built from, each list in the order its items were added.
struct ModelSpec {
  std::vector<BeamSpec> beams;
  std::vector<JointSpec> joints;  // joints between beam nodes (eliminated)
  std::vector<SupportSpec> supports;
  std::vector<LoadSpec> loads;
  std::vector<BodySpec> bodies;
  std::vector<PointJointSpec> point_joints;  // joints with points (multipliers)
  std::vector<DriveSpec> drives;
  std::optional<DrivenCoordinate> driven;  // displacement control
};

}  // namespace ancf
