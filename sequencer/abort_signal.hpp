#pragma once
// SIGINT, SIGTERM, SIGHUP and SIGPIPE end a run deliberately: the handler only sets a flag; the
// sequencer checks it between samples and stops, de-energises the motor and writes the partial
// report (ABORTED, exit 130 whichever the signal). With SIGPIPE handled, a write to a closed pipe
// fails with EPIPE instead of killing the process; the CLI tolerates that on stdout.
#include <atomic>

namespace tr::sequencer {

// Installs the handlers (idempotent) and returns the flag they set.
const std::atomic<bool>& install_abort_signals();
void clear_abort_flag();
// The operator panel's Stop button (`tumblerig serve`): sets the very flag the handlers set, so a
// Stop ends the run exactly as SIGINT does (motor stopped at the next step, disabled, ABORTED).
void request_abort();

}  // namespace tr::sequencer
