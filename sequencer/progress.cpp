#include "sequencer/progress.hpp"

#include <utility>

#include <unistd.h>

#include <spdlog/spdlog.h>

namespace tr::sequencer {

Progress::Progress(bool enabled, ProgressHook hook)
    : enabled_(enabled), hook_(std::move(hook)), tty_(isatty(STDERR_FILENO) == 1) {}
Progress::~Progress() { finish(); }

void Progress::stop_done(char segment, int index, int count, double angle_deg, int done, int total, double eta_s) {
  if (hook_) hook_({segment, index, count, angle_deg, done, total, eta_s});
  if (!enabled_) return;
  if (tty_) {
    std::fprintf(stderr, "\r\033[Ksegment %c  stop %2d/%d  %7.2f deg  [%d/%d]  ETA %.0f s rig time", segment, index,
                 count, angle_deg, done, total, eta_s);
    std::fflush(stderr);
    open_line_ = true;
  } else {
    spdlog::info("segment {} stop {}/{} at {:.2f} deg done ({}/{}), ETA {:.0f} s rig time", segment, index, count,
                 angle_deg, done, total, eta_s);
  }
}

void Progress::finish() {
  if (open_line_) std::fputc('\n', stderr);
  open_line_ = false;
}

}  // namespace tr::sequencer
