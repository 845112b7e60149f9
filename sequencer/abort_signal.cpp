#include "sequencer/abort_signal.hpp"

#include <csignal>

namespace tr::sequencer {

namespace {
std::atomic<bool> g_abort{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the flag is set from a signal handler");
extern "C" void on_abort_signal(int) { g_abort.store(true); }
}  // namespace

const std::atomic<bool>& install_abort_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_abort_signal;
  sigemptyset(&sa.sa_mask);
  // SIGHUP (the terminal closed) and SIGPIPE (stdout's reader went away: `run … | head -1`) would
  // otherwise kill the process on the spot, motor energised and no report written.
  for (const int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) sigaction(sig, &sa, nullptr);
  return g_abort;
}

void clear_abort_flag() { g_abort.store(false); }

void request_abort() { g_abort.store(true); }

}  // namespace tr::sequencer
