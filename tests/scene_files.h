#pragma once

// The example scenes in scenes/, read as a user would (tests built with ANCF_SOURCE_DIR),
// as a TestScene so that a test can vary one field before building the model.

#include <string>

#include <ancf/io/scene_reader.h>

#include "test_scene.h"

namespace ancf::testing {

inline TestScene SceneFile(const std::string& name) {
  const Scene scene = ReadSceneFile(std::string(ANCF_SOURCE_DIR) + "/scenes/" + name);
  TestScene test;
  static_cast<ModelSpec&>(test) = scene.model.spec();
  test.analysis = scene.analysis.statics;
  test.dynamic = scene.analysis.dynamic;
  test.initial = scene.analysis.initial;
  test.output = scene.output;
  return test;
}

}  // namespace ancf::testing
