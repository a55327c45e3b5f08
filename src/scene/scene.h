#pragma once

// A scene: the plain data read from a scene file (docs/scene-format.md), before any model is
// built. Every entity keeps `path`, its JSON path in the file ("beams[1]", "loads[0]"), so
// errors found later (model building, solving) can name the field they come from.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "element/beam_element.h"

namespace ancf {

// A node of a beam: node 0 is the start, node `elements` the end.
struct NodeRef {
  int beam = 0;  // index into Scene::beams
  int node = 0;  // 0 .. beams[beam].elements
  std::string path;
};

// A straight beam from `start` along unit `direction`, meshed into `elements` equal elements.
struct BeamSpec {
  std::string name;
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();  // unit vector
  double length = 0;
  int elements = 0;
  ElementParameters section;  // section.length is the element length, length / elements
  std::string path;
};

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

// A scalar function of time f(t) with exact f' and f'' (dynamic scenes): the factor of a
// load, or the motion of a driven body coordinate. Constant: value. Ramp: rate t. Spin-up
// (Simo & Vu-Quoc, D2): (speed/T)[t^2/2 + (T/2pi)^2 (cos(2pi t/T) - 1)] for t <= T, then
// speed (t - T/2). Harmonic: amplitude sin(frequency t + phase). Table: piecewise linear
// through `points` (t ascending), constant outside; its f'' is 0 (kinks are not smoothed).
struct TimeFunction {
  enum class Type { kConstant, kRamp, kSpinUp, kHarmonic, kTable };
  Type type = Type::kConstant;
  double value = 1;                              // constant
  double rate = 0;                               // ramp
  double speed = 0, time = 0;                    // spin-up
  double amplitude = 0, frequency = 0, phase = 0;  // harmonic
  std::vector<Eigen::Vector2d> points;           // table: (t, f)
  // f(t), f'(t), f''(t).
  Eigen::Vector3d operator()(double t) const;
};

// Loads, all scaled by the load factor (and, in dynamic scenes, by their time function). Force: dead nodal force (global frame). Moment:
// nodal moment M_z. Follower: nodal force given in the node's tangent frame (components
// along the slope direction and normal to it), turning with it. Distributed: constant load
// per unit length on one beam (global frame). Gravity: acceleration g on every beam's rhoA.
struct LoadSpec {
  enum class Type { kForce, kMoment, kFollower, kDistributed, kGravity };
  Type type = Type::kForce;
  NodeRef node;                                      // force, moment, follower
  int beam = -1;                                     // distributed
  Eigen::Vector2d value = Eigen::Vector2d::Zero();   // force, follower, distributed, gravity
  double moment = 0;                                 // moment
  TimeFunction function;                             // dynamic scenes: factor f(t), 1 by default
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
  NodeRef node;                                       // kNode
  int body = -1;                                      // kBody: index into Scene::bodies
  Eigen::Vector2d point = Eigen::Vector2d::Zero();    // kBody (body frame), kGround (global)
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

// The load factor lambda runs 0 -> 1 through `load_steps` uniform steps (or through the listed
// `load_factors`); a step that fails is cut back by halves down to min_step, and steps grow
// again after easy ones. Load control scales every load by lambda. Displacement control also
// drives coordinate `controlled_coordinate` of `controlled_node` from its reference value
// to `target` as ref + lambda (target - ref), and reports the reaction there: the way past
// limit points of the load-displacement curve.
// How Ceres is set up (solver "ceres" only; docs/static-solver.md has the measurements that
// chose the defaults). Energy form: residuals are the strain residuals and the load
// potential, so J^T J is the material stiffness. Equilibrium form: the residual is R and
// its Jacobian the exact tangent K, so J^T J = K^2 (the condition number squared).
struct CeresOptions {
  enum class Form { kEnergy, kEquilibrium };
  enum class LinearSolver { kSparseNormalCholesky, kDenseQr, kDenseNormalCholesky, kCgnr };
  enum class TrustRegion { kLevenbergMarquardt, kDogleg };
  Form form = Form::kEnergy;
  LinearSolver linear_solver = LinearSolver::kSparseNormalCholesky;
  TrustRegion trust_region = TrustRegion::kLevenbergMarquardt;
};

// Optional damping, off unless set. Strain rate: Kelvin-Voigt, each strain residual of the
// element kernels gets a viscous stress strain_rate * (its elastic stress rate), so a
// rigid motion is not damped and the damping force is strain_rate * J^T J e'. Mass
// proportional: a force -mass_proportional * M v (also damps rigid motion: Rayleigh's alpha).
struct DampingOptions {
  double strain_rate = 0;        // [s]
  double mass_proportional = 0;  // [1/s]
  bool active() const { return strain_rate > 0 || mass_proportional > 0; }
};

// Time integration (analysis type "dynamic", ancf dynamic).
//   generalized_alpha: implicit, index-3 constraints with multipliers (docs/dynamics.md).
//   midpoint: implicit midpoint rule; conserves linear and angular momentum exactly.
//   rk4: explicit fixed-step; dopri5: explicit adaptive Dormand-Prince 5(4). The explicit
//   schemes need every constraint eliminated (no multiplier joints or drives), and refuse a
//   scene whose stiffness would make the step absurd.
struct DynamicOptions {
  enum class Integrator { kGeneralizedAlpha, kMidpoint, kRk4, kDopri5 };
  Integrator integrator = Integrator::kGeneralizedAlpha;
  double relative_tolerance = 1e-6;  // dopri5 error control
  double absolute_tolerance = 1e-9;  // dopri5, relative to the structure's length (positions)
  long max_steps = 10000000;         // a run that would need more steps is refused or stopped
  DampingOptions damping;
  double end_time = 1.0;
  double time_step = 1e-3;       // h; cut by halves on Newton failure, regrown after easy steps
  double min_time_step = 1e-9;   // below this a failed step stops the run
  double rho_infinity = 1.0;     // spectral radius at infinity in [0, 1]; 1: no numerical dissipation
  int max_iterations = 20;       // Newton iterations per step
  double tolerance = 1e-10;      // scaled Newton step, as in the static solver
  // Implicit schemes: keep a factorized iteration matrix across iterations and steps while
  // it converges fast (solvers/implicit_integrators.cc); false: a fresh one every step.
  bool modified_newton = true;
  double output_interval = 0;    // time between written rows; 0: every step
};

// Initial velocity field, a rigid motion: v(x) = velocity + angular_velocity k x (x - center),
// slopes turning at angular_velocity. Zero by default.
struct InitialMotion {
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  double angular_velocity = 0;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
};

struct StaticOptions {
  // static: the load path. modes: the load path too (when the scene has loads), then the
  // `modes` lowest vibration modes about the state reached (ancf modes). dynamic: the
  // options in Scene::dynamic (ancf dynamic); the static fields are not used.
  enum class Type { kStatic, kModes, kDynamic };
  enum class Solver { kNewton, kCeres };
  enum class Control { kLoad, kDisplacement };
  Type type = Type::kStatic;
  int modes = 10;  // modes analysis: how many frequencies to report
  Solver solver = Solver::kNewton;
  Control control = Control::kLoad;
  std::vector<double> load_factors;  // increasing, ending at 1; empty: uniform load_steps
  int load_steps = 1;
  double min_step = 1e-4;           // smallest load-factor (or displacement-fraction) step
  int max_iterations = 50;          // per step, Newton iterations or Ceres iterations / 20
  double tolerance = 1e-10;         // relative: see docs/static-solver.md
  NodeRef controlled_node;          // displacement control
  int controlled_coordinate = kY;   // displacement control
  double target = 0;                // displacement control: final value of the coordinate
  CeresOptions ceres;
  std::string path;
};

// A beam node seen from a body's frame (dynamic output: e.g. a tip deflection in a rotating
// hub's frame): the node's position relative to the body's centre of mass, rotated into the
// body's frame, minus its reference value there.
struct RelativeOutput {
  NodeRef node;
  int body = 0;
  std::string path;
};

// What to write. `nodes` are tracked in the summary and along the load path.
struct OutputSpec {
  std::vector<NodeRef> nodes;
  std::vector<int> bodies;               // dynamic: tracked bodies' x, y, angle
  std::vector<RelativeOutput> relative;  // dynamic
  bool vtk = false;                      // dynamic: a VTK series for ParaView (vtk/*.vtp, series.pvd)
  bool shape = true;      // shape.csv: every node's coordinates
  bool load_path = true;  // load_path.csv: one row per converged step
  std::string path;
};

struct Scene {
  std::vector<BeamSpec> beams;
  std::vector<JointSpec> joints;
  std::vector<SupportSpec> supports;
  std::vector<LoadSpec> loads;
  std::vector<BodySpec> bodies;
  std::vector<PointJointSpec> point_joints;  // the "joints" given with "points"
  std::vector<DriveSpec> drives;
  StaticOptions analysis;
  DynamicOptions dynamic;  // analysis.type == kDynamic
  InitialMotion initial;   // dynamic scenes
  OutputSpec output;
};

}  // namespace ancf
