#include "hal/crash_point.hpp"

#include <array>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace tr::hal {

std::string_view to_string(CrashPhase p) {
  switch (p) {
    case CrashPhase::homing: return "homing";
    case CrashPhase::move: return "move";
    case CrashPhase::capture: return "capture";
    case CrashPhase::capture_write: return "capture_write";
    case CrashPhase::report: return "report";
  }
  return "?";
}

namespace {

struct CrashPlan {
  bool armed = false;   // TUMBLERIG_CRASH_AT or TUMBLERIG_CRASH_COUNTS set
  int target = -1;      // the phase to crash in
  long long at = 0;     // at its at-th point
  std::array<std::atomic<long long>, kCrashPhases> hits{};
};

CrashPlan& plan();

void print_counts() {
  auto& p = plan();
  std::string line = "crash points:";
  for (int i = 0; i < kCrashPhases; ++i)
    line += " " + std::string(to_string(static_cast<CrashPhase>(i))) + "=" + std::to_string(p.hits[i].load());
  std::fprintf(stderr, "%s\n", line.c_str());
}

CrashPlan& plan() {
  static CrashPlan* p = [] {
    auto* cp = new CrashPlan;  // never destroyed: crash points may run during static destruction
    if (const char* at = std::getenv("TUMBLERIG_CRASH_AT")) {
      const std::string s = at;
      const auto colon = s.find(':');
      for (int i = 0; i < kCrashPhases && colon != std::string::npos; ++i)
        if (s.substr(0, colon) == to_string(static_cast<CrashPhase>(i))) cp->target = i;
      if (cp->target >= 0) {
        cp->at = std::atoll(s.c_str() + colon + 1);
        cp->armed = true;
      }
    }
    if (std::getenv("TUMBLERIG_CRASH_COUNTS")) {
      cp->armed = true;
      std::atexit(print_counts);
    }
    return cp;
  }();
  return *p;
}

}  // namespace

void crash_point(CrashPhase phase) {
  static CrashPlan& p = plan();
  if (!p.armed) return;
  const int i = static_cast<int>(phase);
  const long long n = ++p.hits[i];
  if (i == p.target && n == p.at) std::raise(SIGKILL);
}

}  // namespace tr::hal
