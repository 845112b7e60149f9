#pragma once
// The rows `yield` and `spc` compute on, read from the results store's session (store/store.hpp)
// with the same SQL text on SQLite and PostgreSQL.
#include <cstdint>
#include <string>
#include <vector>

#include "quality/filters.hpp"
#include "quality/spc.hpp"
#include "quality/yield.hpp"

namespace soci {
class session;
}

namespace tr::quality {

// The DUT tests matching the filters, each with its failed checks (measurements passed = 0).
std::vector<DutTestRow> fetch_yield_rows(soci::session& sql, const Filters& f);

// How many DUT tests the store holds (for "empty store" against "nothing matches the filters").
int64_t count_dut_tests(soci::session& sql);

// Every check name in the store, sorted (for an unknown check's message).
std::vector<std::string> check_names(soci::session& sql);
// The segments a check was measured on ('' is the record's null segment), sorted.
std::vector<std::string> check_segments(soci::session& sql, const std::string& check);

struct SpcSeries {
  std::vector<SpcPoint> points;  // oldest first: the last `last` DUT tests with a value
  SpcLimits limits;              // of the newest point
  std::string comparison, units;  // of the newest point
  bool limits_vary = false;       // some point was judged against other limits than the newest
  int64_t null_values = 0;        // DUT tests in the filters whose value was not computable
};

// One check on one segment over the last `last` DUT tests (by started_utc, then id) matching the
// filters that have a value for it.
SpcSeries fetch_spc_series(soci::session& sql, const std::string& check, const std::string& segment, int64_t last,
                           const Filters& f);

}  // namespace tr::quality
