#pragma once

// The example scenes in scenes/, read as a user would (tests built with ANCF_SOURCE_DIR).

#include <string>

#include "scene/scene_reader.h"

namespace ancf::testing {

inline Scene SceneFile(const std::string& name) {
  return ReadSceneFile(std::string(ANCF_SOURCE_DIR) + "/scenes/" + name);
}

}  // namespace ancf::testing
