#pragma once

// summary.json as the writers leave it. In a run folder (io/run_folder.h) the file already
// holds the run's "run" record, state "running", and the writers' summary keeps it: a
// process killed between the writers and RunFolder::Finish then still says it did not
// finish, rather than looking like a run that ended without saying how.

#include <string>

#include <nlohmann/json.hpp>

namespace ancf {

// Writes `summary` to directory/summary.json atomically, with the "run" record of the file
// it replaces, if that has one. @throws std::runtime_error (result_files.h)
void WriteSummaryFile(const std::string& directory, nlohmann::ordered_json summary);

}  // namespace ancf
