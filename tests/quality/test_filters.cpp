// --since and the filters' SQL (quality/filters.hpp).
#include <gtest/gtest.h>

#include "quality/filters.hpp"

using namespace tr::quality;

TEST(Filters, SinceAcceptsADateOrAUtcTimeAndRefusesTheRest) {
  EXPECT_EQ(normalize_since("2026-12-12"), "2026-12-12T00:00:00Z");
  EXPECT_EQ(normalize_since("2026-12-12T06:30:00Z"), "2026-12-12T06:30:00Z");
  EXPECT_EQ(normalize_since("2028-02-29"), "2028-02-29T00:00:00Z");  // a leap day
  for (const char* bad : {"", "yesterday", "2026-12-12 06:30:00", "2026-12-12T06:30:00", "2026-12-12T06:30:00+01:00",
                          "2026-13-01", "2026-02-29", "2026-04-31", "2026-12-12T24:00:00Z", "2026-12-12T06:60:00Z",
                          "12/12/2026", "2026-1-12"}) {
    EXPECT_THROW(normalize_since(bad), std::invalid_argument) << bad;
  }
}

TEST(Filters, OnlyTheSetFiltersBecomeConditionsInOrder) {
  EXPECT_EQ(where_clause({}).sql, "");
  const auto w = where_clause({"2026-12-12T00:00:00Z", "", "mpu9250", "L7"});
  EXPECT_EQ(w.sql, " AND d.started_utc >= :since AND d.model = :model AND d.lot = :lot");
  EXPECT_EQ(w.values, (std::vector<std::string>{"2026-12-12T00:00:00Z", "mpu9250", "L7"}));
  EXPECT_EQ(describe({"", "A", "", "L7"}), "station A, lot L7");
}
