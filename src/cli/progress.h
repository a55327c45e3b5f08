#pragma once

// Progress of long work on stderr: on a terminal one live line (a bar, rewritten in place at
// most ten times a second); otherwise (a log, a pipe) plain lines, one per milestone (a load
// step, a tenth of the simulated time, an eigen-solve phase) and, between milestones, one
// every two seconds so a long step still shows it is alive. Quiet: nothing.

#include <chrono>
#include <string>

namespace ancf::cli {

class Progress {
 public:
  explicit Progress(bool quiet);
  ~Progress() { Done(); }

  // `text` describes the state now; `fraction` of the work done, in [0, 1], or negative when
  // unknown. A milestone is always shown in a log; other updates only now and then.
  void Show(const std::string& text, double fraction, bool milestone);
  // Whether Show(text, fraction, milestone) would print now: a caller checks before it
  // formats a line for every step.
  bool Due(double fraction, bool milestone) const;
  // Ends a live line (before the report is printed).
  void Done();

 private:
  bool quiet_, terminal_, live_ = false;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace ancf::cli
