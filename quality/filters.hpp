#pragma once
// Which stored DUT tests a `yield` or `spc` looks at: the command line's filters, as SQL.
#include <string>
#include <vector>

namespace tr::quality {

struct Filters {
  std::string since;    // started_utc >= since (normalised ISO 8601 UTC), "" = all
  std::string station;  // "" = every station
  std::string model;    // mpu9250 | lsm9ds1 | "" = every model
  std::string lot;      // "" = every lot
};

// --since as the store's time text: "YYYY-MM-DD" (midnight UTC) or "YYYY-MM-DDTHH:MM:SSZ".
// Anything else, or a date that does not exist, throws std::invalid_argument with the reason.
std::string normalize_since(const std::string& text);

// " AND ..." conditions on the dut_tests alias `d`, with one named placeholder per filter set;
// `values` are bound in order (the same SQL text on SQLite and PostgreSQL).
struct WhereClause {
  std::string sql;
  std::vector<std::string> values;
};
WhereClause where_clause(const Filters& f);

// "since 2026-12-12T00:00:00Z, station A" for messages ("" when no filter is set).
std::string describe(const Filters& f);

}  // namespace tr::quality
