#pragma once

// A results folder owned by one run from its start to its end (docs/results-folder.md), so
// that after any outcome it holds exactly one run's files:
//   - a lock (flock on ".<name>.lock" beside the folder, released by the kernel however the
//     process ends) refuses a second run into the folder, naming the run that holds it;
//   - the folder is replaced at the start by a fresh one (built beside it, then swapped in),
//     holding a summary.json with status "running" that says how to tell a killed run;
//   - Finish merges a "run" record (how the run ended, its exit code, and the folder's file
//     list) into the summary.json the writers left, or writes one if they left none.
// A folder that holds anything but an earlier run's files is never replaced: the run is
// refused instead, naming an entry that does not belong.

#include <string>

namespace ancf {

class RunFolder {
 public:
  // How the run ended: every outcome the summary can record.
  enum class End {
    kFinished,     // the analysis ran to its end (converged or not: the summary's status says)
    kInterrupted,  // a signal stopped it; what was computed until then is written
    kOutputError,  // a result file could not be written (the detail has the OS's reason)
    kBadInput,     // the input was refused once the run had started (e.g. its initial state)
  };

  // Locks `directory`, clears leftovers of killed runs and swaps in a fresh folder with a
  // "running" summary.json. `command` (the command line) is recorded in the lock and the
  // summary. @throws InputError("output", ...) when another run holds the folder, when it holds
  // files that are not a run's, or when it cannot be created or written.
  RunFolder(const std::string& directory, const std::string& command);
  ~RunFolder();  // releases the lock
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  const std::string& path() const { return directory_; }

  // Records how the run ended in summary.json (see above). Space for it was reserved at the
  // start, so a full disk still gets its summary. @throws std::runtime_error when even that
  // cannot be written.
  void Finish(End end, const std::string& detail, int exit_code);

 private:
  std::string directory_, parent_, name_, command_, started_;
  int lock_fd_ = -1;
};

// "finished", "interrupted", "output_error", "bad_input": the names summary.json's run.state uses.
const char* EndName(RunFolder::End end);

}  // namespace ancf
