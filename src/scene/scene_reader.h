#pragma once

// Reads scene files (JSON, docs/scene-format.md) into a Scene, validating everything a model
// builder would otherwise trip over later: unknown or repeated fields, types, ranges, beam
// and node references, element parameters (through BeamElement::Create) and joint geometry.
// The first problem found is thrown as an InputError whose path is the JSON path of the
// field ("beams[0].EI", "loads[2].node", "analysis.controlled") and whose message names the
// offending value, e.g. `beams[0].EA: must be a number, got "abc"`.
//
// Analyses accepted: "static", "modes" and "dynamic" (docs/scene-format.md).

#include <string>

#include "scene/scene.h"

namespace ancf {

// Reads and parses the scene file `filename`. A file that cannot be read, or is not valid
// JSON, throws InputError with path `filename`; any other problem, with the field's path.
Scene ReadSceneFile(const std::string& filename);

// Parses scene JSON text. `source` is the path of JSON syntax errors (and of a top level
// that is not an object); every other error carries the field's JSON path.
Scene ParseScene(const std::string& json_text, const std::string& source = "scene");

}  // namespace ancf
