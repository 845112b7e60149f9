#pragma once
// Yield of a line from its stored DUT tests (issue 11 item 5): pure computation on typed rows, so
// that the numbers are tested by hand and the same on SQLite and PostgreSQL (store_query.hpp
// fetches the rows).
//
// Definitions (README "Yield"):
//   tests   = attempts (rows);  tested = distinct serials
//   passed / failed / error: attempts by outcome. ABORTED (the run was stopped before the DUT's
//           verdict) is no verdict on the part, so it counts under `error`, and `aborted` says how
//           many of those were ABORTED: passed + failed + error = tests.
//   FPY = serials whose FIRST attempt passed / tested;  LPY = serials whose LAST attempt passed / tested.
//           First and last by started_utc, then by row id (the store's insertion order), never by
//           the stored attempt number: a station's late upload of an earlier test still counts as
//           earlier. Both within the rows given (the filters' selection).
//   pareto: per failing check, the number of attempts in which it failed (any of its segments),
//           most first; ties by check name.
//   per_socket / per_station: the same summary over the rows of that socket (socket number and
//           label) / station, so a station's entry equals the summary filtered to that station.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace tr::quality {

struct DutTestRow {
  int64_t id = 0;           // dut_tests.id
  std::string serial;
  std::string station;
  std::string socket_label;
  int socket_number = 0;
  std::string started_utc;  // ISO 8601 UTC text: sorts as time
  std::string outcome;      // PASS | FAIL | ERROR | ABORTED
  std::vector<std::string> failed_checks;  // check names with a measurement passed = 0 (may repeat)
};

struct ParetoEntry {
  std::string check;
  int64_t count = 0;
  bool operator==(const ParetoEntry&) const = default;
};

struct YieldCounts {
  int64_t tested = 0, tests = 0, passed = 0, failed = 0, error = 0, aborted = 0;
  int64_t first_pass = 0, last_pass = 0;  // serials whose first / last attempt passed
  double fpy = 0, lpy = 0;                // first_pass / tested, last_pass / tested (0 when tested = 0)
};

struct SocketKey {
  int number = 0;
  std::string label;
  auto operator<=>(const SocketKey&) const = default;
};

struct YieldSummary {
  YieldCounts total;
  std::vector<ParetoEntry> pareto;
  std::map<SocketKey, YieldCounts> per_socket;
  std::map<std::string, YieldCounts> per_station;
};

YieldCounts yield_counts(const std::vector<DutTestRow>& rows);
std::vector<ParetoEntry> failure_pareto(const std::vector<DutTestRow>& rows);
YieldSummary summarize_yield(const std::vector<DutTestRow>& rows);

}  // namespace tr::quality
