#pragma once

// What the tests build in code and then vary one field of: a model's items with the
// analysis options and outputs beside them. BuildModel hands the items to ModelBuilder, so
// a test's model passes the same checks as a scene file's.

#include <string>

#include <ancf/io/scene.h>
#include <ancf/model/model_builder.h>

namespace ancf::testing {

// Fixed steps: the tests of a scheme's properties (order, step counts, matrix reuse, times
// n h) want the step they set; error control is asked for where it is tested.
inline DynamicOptions FixedStepOptions() {
  DynamicOptions options;
  options.step_control = DynamicOptions::StepControl::kFixed;
  return options;
}

struct TestScene : ModelSpec {
  StaticOptions analysis;
  DynamicOptions dynamic = FixedStepOptions();
  InitialMotion initial;
  OutputSpec output;
};

// Displacement control of `coordinate` of `node` to `target`, named as a scene file names it.
inline DrivenCoordinate Driven(const NodeRef& node, int coordinate, double target) {
  DrivenCoordinate driven;
  driven.node = node;
  driven.coordinate = coordinate;
  driven.target = target;
  driven.path = "analysis.controlled";
  return driven;
}

// D3 (docs/reference-problems.md): a free beam of unit length, 8 gerstmayr_irschik elements,
// EA = 1e4, EI = 10, rhoA = 1, from (-0.5, 0) along x, spinning at 6 rad/s about its midpoint
// and drifting at (0.3, -0.2).
inline TestScene FreeSpinner() {
  TestScene scene;
  BeamSpec beam;
  beam.name = "spinner";
  beam.start = Eigen::Vector2d(-0.5, 0);
  beam.length = 1.0;
  beam.elements = 8;
  beam.section.EA = 1e4;
  beam.section.EI = 10;
  beam.section.rhoA = 1;
  beam.section.formulation = "gerstmayr_irschik";
  scene.beams.push_back(beam);
  scene.initial.angular_velocity = 6.0;
  scene.initial.velocity = Eigen::Vector2d(0.3, -0.2);
  return scene;
}

// A straight cantilever of unit length along x, clamped at its start (beams[0], "cantilever").
inline TestScene Cantilever(int elements, double EA, double EI, double rhoA,
                            const std::string& formulation = "gerstmayr_irschik") {
  TestScene scene;
  BeamSpec beam;
  beam.name = "cantilever";
  beam.length = 1;
  beam.elements = elements;
  beam.section.EA = EA;
  beam.section.EI = EI;
  beam.section.rhoA = rhoA;
  beam.section.formulation = formulation;
  scene.beams.push_back(beam);
  SupportSpec clamp;
  clamp.node = {0, 0, "supports[0]"};
  scene.supports.push_back(clamp);
  return scene;
}

inline Model BuildModel(const ModelSpec& spec) {
  ModelBuilder builder;
  for (const BeamSpec& beam : spec.beams) builder.AddBeam(beam);
  for (const BodySpec& body : spec.bodies) builder.AddBody(body);
  for (const JointSpec& joint : spec.joints) builder.AddJoint(joint);
  for (const PointJointSpec& joint : spec.point_joints) builder.AddJoint(joint);
  for (const DriveSpec& drive : spec.drives) builder.AddDrive(drive);
  for (const SupportSpec& support : spec.supports) builder.AddSupport(support);
  for (const LoadSpec& load : spec.loads) builder.AddLoad(load);
  if (spec.driven) builder.DriveCoordinate(*spec.driven);
  return builder.Build();
}

}  // namespace ancf::testing
