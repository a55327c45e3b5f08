#pragma once

// Scenes for the static tests, built in code: the cantilevers of
// docs/reference-problems.md (S1 tip load, S2 tip moment).

#include <string>

#include "test_scene.h"

namespace ancf::testing {

// A cantilever of length L along +x, clamped at the start, `elements` elements; the tip is
// the one output node.
inline TestScene Cantilever(const std::string& formulation, int elements, double EA, double EI, double L = 1.0) {
  TestScene scene;
  BeamSpec beam;
  beam.name = "cantilever";
  beam.length = L;
  beam.elements = elements;
  beam.section.EA = EA;
  beam.section.EI = EI;
  beam.section.formulation = formulation;
  beam.path = "beams[0]";
  scene.beams.push_back(beam);
  SupportSpec clamp;
  clamp.node = {0, 0, "supports[0]"};
  clamp.path = "supports[0]";
  scene.supports.push_back(clamp);
  scene.output.nodes.push_back({0, elements, "output.nodes[0]"});  // the tip
  return scene;
}

inline NodeRef Tip(const TestScene& scene) {
  return {0, scene.beams[0].elements, "tip"};
}

// S1: dead tip load P = alpha_max EI / L^2 downward, in `steps` equal load steps.
inline TestScene S1(const std::string& formulation, int elements, double alpha_max, int steps,
                    double EA_L2_over_EI = 1e7) {
  TestScene scene = Cantilever(formulation, elements, EA_L2_over_EI, 1.0);
  LoadSpec load;
  load.type = LoadSpec::Type::kForce;
  load.node = Tip(scene);
  load.value = Eigen::Vector2d(0, -alpha_max);
  load.path = "loads[0]";
  scene.loads.push_back(load);
  scene.analysis.load_steps = steps;
  return scene;
}

// S2: tip moment M = 2 pi k_max EI / L, in `steps` equal load steps.
inline TestScene S2(const std::string& formulation, int elements, double k_max, int steps, double EA_L2_over_EI = 1e7) {
  TestScene scene = Cantilever(formulation, elements, EA_L2_over_EI, 1.0);
  LoadSpec load;
  load.type = LoadSpec::Type::kMoment;
  load.node = Tip(scene);
  load.moment = 2 * M_PI * k_max;
  load.path = "loads[0]";
  scene.loads.push_back(load);
  scene.analysis.load_steps = steps;
  return scene;
}

}  // namespace ancf::testing
