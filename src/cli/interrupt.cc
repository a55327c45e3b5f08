#include "cli/interrupt.h"

#include <csignal>
#include <cstring>
#include <unistd.h>

namespace ancf::cli {
namespace {

volatile std::sig_atomic_t requested = 0;

void OnSignal(int signal) {
  requested = signal;
  // Only async-signal-safe calls here: write(2) of a fixed text.
  const char* text = signal == SIGINT
                         ? "\nancf: SIGINT: stopping after this step and writing the results (again: stop now)\n"
                         : "\nancf: SIGTERM: stopping after this step and writing the results (again: stop now)\n";
  const ssize_t written = ::write(STDERR_FILENO, text, std::strlen(text));
  (void)written;
}

}  // namespace

void InstallInterruptHandlers() {
  struct sigaction action;
  std::memset(&action, 0, sizeof action);
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // the second signal takes its default action: the process ends
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  std::signal(SIGXFSZ, SIG_IGN);
  std::signal(SIGPIPE, SIG_IGN);
}

int InterruptSignal() {
  return requested;
}

const char* SignalName(int signal) {
  switch (signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
  }
  return "a signal";
}

}  // namespace ancf::cli
