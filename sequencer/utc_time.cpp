#include "sequencer/utc_time.hpp"

#include <ctime>

namespace tr::sequencer {

namespace {
std::string format_utc(WallTime t, const char* format) {
  const std::time_t secs = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[32];
  return std::string(buf, std::strftime(buf, sizeof buf, format, &tm));
}
}  // namespace

WallTime wall_now_seconds() { return std::chrono::floor<std::chrono::seconds>(std::chrono::system_clock::now()); }
std::string iso8601_utc(WallTime t) { return format_utc(t, "%Y-%m-%dT%H:%M:%SZ"); }
std::string file_stamp_utc(WallTime t) { return format_utc(t, "%Y%m%dT%H%M%SZ"); }

}  // namespace tr::sequencer
