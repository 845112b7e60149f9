#pragma once
// A seam for the kill test (tests/e2e/test_kill.cpp): with TUMBLERIG_CRASH_AT=PHASE:N in the
// environment the process kills itself with SIGKILL at the N-th crash point of PHASE, so a test
// can cut a run at a known moment (homing, mid-move, mid-capture, mid-write of capture.csv,
// mid-write of report.json) although the simulated rig runs far faster than real time.
// TUMBLERIG_CRASH_COUNTS=1 prints how many points of each phase a run passed (on stderr, at
// exit), so the test can draw N within a phase. Unset (production), a crash point is one load.
#include <string_view>

namespace tr::hal {

enum class CrashPhase { homing, move, capture, capture_write, report };
inline constexpr int kCrashPhases = 5;
std::string_view to_string(CrashPhase p);

void crash_point(CrashPhase p);

}  // namespace tr::hal
