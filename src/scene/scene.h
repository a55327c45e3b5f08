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

// Loads, all scaled by the load factor. Force: dead nodal force (global frame). Moment:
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

// Time integration (analysis type "dynamic", ancf dynamic): generalized-alpha with the
// scene's loads held constant from t = 0.
struct DynamicOptions {
  double end_time = 1.0;
  double time_step = 1e-3;       // h; cut by halves on Newton failure, regrown after easy steps
  double min_time_step = 1e-9;   // below this a failed step stops the run
  double rho_infinity = 1.0;     // spectral radius at infinity in [0, 1]; 1: no numerical dissipation
  int max_iterations = 20;       // Newton iterations per step
  double tolerance = 1e-10;      // scaled Newton step, as in the static solver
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

// What to write. `nodes` are tracked in the summary and along the load path.
struct OutputSpec {
  std::vector<NodeRef> nodes;
  bool shape = true;      // shape.csv: every node's coordinates
  bool load_path = true;  // load_path.csv: one row per converged step
  std::string path;
};

struct Scene {
  std::vector<BeamSpec> beams;
  std::vector<JointSpec> joints;
  std::vector<SupportSpec> supports;
  std::vector<LoadSpec> loads;
  StaticOptions analysis;
  DynamicOptions dynamic;  // analysis.type == kDynamic
  InitialMotion initial;   // dynamic scenes
  OutputSpec output;
};

}  // namespace ancf
