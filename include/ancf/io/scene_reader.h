#pragma once

// Reads scene files (JSON, docs/scene-format.md) into a Scene. The reader checks what is
// particular to the file: unknown or repeated fields, types, which fields go together, names
// of beams and bodies; every item then goes through ModelBuilder and every option set through
// its Validate, so a scene file and a C++ program get the same rules and messages. The first
// problem found is thrown as an InputError whose path is the JSON path of the field
// ("beams[0].EI", "loads[2].node", "analysis.controlled") and whose message names the
// offending value, e.g. `beams[0].EA: must be a number, got "abc"`.

#include <string>

#include <ancf/io/scene.h>

namespace ancf {

// Reads and parses the scene file `filename`. A file that cannot be read, or is not valid
// JSON, throws InputError with path `filename`; any other problem, with the field's path.
Scene ReadSceneFile(const std::string& filename);

// Parses scene JSON text. `source` is the path of JSON syntax errors (and of a top level
// that is not an object); every other error carries the field's JSON path.
Scene ParseScene(const std::string& json_text, const std::string& source = "scene");

}  // namespace ancf
