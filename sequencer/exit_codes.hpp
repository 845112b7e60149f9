#pragma once
// The process exit codes of every tumblerig command, in one place (README "Exit codes").
#include "sequencer/record.hpp"

namespace tr::sequencer {

inline constexpr int kExitPass = 0;           // every DUT PASS (or a bring-up command succeeded)
inline constexpr int kExitFail = 1;           // some DUT FAIL
inline constexpr int kExitInvalidInput = 2;   // invalid input: nothing moved
inline constexpr int kExitError = 3;          // rig or device ERROR
inline constexpr int kExitAborted = 130;      // SIGINT, SIGTERM, SIGHUP or SIGPIPE (128 + SIGINT)

int exit_code(Outcome o);
// The run's outcome, and at least kExitError when an output could not be written: CI that asked
// for JUnit XML and got none must not read the run as green.
int exit_code(const RunRecord& r);

}  // namespace tr::sequencer
