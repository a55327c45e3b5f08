#pragma once

// The command-line tool's analyses: each runs its solver with progress and interrupts, writes
// its result files into the run's folder and prints its report. The folder itself (lock,
// replacement, the run record) is the caller's RunFolder.

#include <string>

#include <ancf/ancf.h>

namespace ancf::cli {

// How a run ended: what its folder's summary records, and the exit status.
struct Outcome {
  int exit_code = 0;
  RunFolder::End end = RunFolder::End::kFinished;
  std::string detail;
};

// The scene's analysis with its results in `directory`; the outcome says how it ended: an
// InputError found once it started, a file that cannot be written or a signal end it, never
// an exception.
Outcome RunAnalysis(const Scene& scene, const std::string& scene_file, const std::string& directory, bool quiet);

}  // namespace ancf::cli
