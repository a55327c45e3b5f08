#pragma once

// SIGINT and SIGTERM ask the run to stop: the solvers' observers see the request at their next
// step or iteration and end the solve there, so its results are written and marked. A second
// signal kills the process at once (the folder then says the run did not finish).

namespace ancf::cli {

// Installs the handlers (and ignores SIGXFSZ and SIGPIPE, so a file size limit or a closed
// pipe becomes a write error the run reports instead of a silent death).
void InstallInterruptHandlers();

// The signal that asked the run to stop, or 0.
int InterruptSignal();

// "SIGINT", "SIGTERM".
const char* SignalName(int signal);

}  // namespace ancf::cli
