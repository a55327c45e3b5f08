#pragma once

// The output folder and its files: checked before a solve, each file written whole.

#include <string>

namespace ancf {

// Throws InputError("output", ...) when `directory` cannot be created or written: checked
// before solving, so a long run never ends with nowhere to put its results.
void PrepareOutputDirectory(const std::string& directory);

// Writes `text` to `path` atomically (temporary file + rename). Throws std::runtime_error.
void WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace ancf
