#pragma once
// Wall-clock times in records, always UTC and whole seconds: ISO 8601 in JSON, and a compact
// form without ':' where a time is part of a file name (duts/<serial>.<start>.json).
#include <chrono>
#include <string>

namespace tr::sequencer {

using WallTime = std::chrono::system_clock::time_point;

WallTime wall_now_seconds();                // now, truncated to the second
std::string iso8601_utc(WallTime t);        // "2026-12-12T10:15:00Z"
std::string file_stamp_utc(WallTime t);     // "20261212T101500Z"

}  // namespace tr::sequencer
