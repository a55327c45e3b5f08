#include "cli/progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace ancf::cli {
namespace {

constexpr std::chrono::milliseconds kLiveInterval{100};    // a terminal redraws no faster
constexpr std::chrono::milliseconds kAliveInterval{2000};  // and a line at least this often
constexpr int kBarWidth = 20;

std::string Bar(double fraction) {
  if (fraction < 0) return "";
  const int filled = static_cast<int>(std::lround(std::min(1.0, fraction) * kBarWidth));
  char percent[16];
  std::snprintf(percent, sizeof percent, "] %3d %% ",
                static_cast<int>(std::floor(100 * std::min(1.0, fraction) + 1e-6)));
  return "[" + std::string(filled, '#') + std::string(kBarWidth - filled, ' ') + percent;
}

}  // namespace

Progress::Progress(bool quiet)
    : quiet_(quiet), terminal_(::isatty(STDERR_FILENO) == 1), last_(std::chrono::steady_clock::now()) {}

bool Progress::Due(double fraction, bool milestone) const {
  if (quiet_) return false;
  const auto since = std::chrono::steady_clock::now() - last_;
  if (terminal_) return !(since < kLiveInterval && live_ && fraction < 1);
  return milestone || since >= kAliveInterval || fraction >= 1;
}

void Progress::Show(const std::string& text, double fraction, bool milestone) {
  if (!Due(fraction, milestone)) return;
  if (terminal_) {
    std::fprintf(stderr, "\r%s%s\033[K", Bar(fraction).c_str(), text.c_str());
    live_ = true;
  } else {
    std::fprintf(stderr, "%s%s\n", Bar(fraction).c_str(), text.c_str());
  }
  std::fflush(stderr);
  last_ = std::chrono::steady_clock::now();
}

void Progress::Done() {
  if (!live_) return;
  std::fputs("\n", stderr);
  live_ = false;
}

}  // namespace ancf::cli
