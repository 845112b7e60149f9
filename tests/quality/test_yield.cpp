// Yield from typed rows (quality/yield.hpp), against counts worked out by hand below.
#include <gtest/gtest.h>

#include "quality/yield.hpp"

using namespace tr::quality;

namespace {

DutTestRow row(int64_t id, const char* serial, const char* station, int socket, const char* started,
               const char* outcome, std::vector<std::string> failed = {}) {
  return {id, serial, station, "s" + std::to_string(socket), socket, started, outcome, std::move(failed)};
}

// Six serials on two stations, two sockets each:
//   SN1  A  #1 10:00 FAIL (bias_x on two segments, scale_z)  ->  #2 A s2 11:00 PASS
//   SN2  A  #3 s1 10:00 PASS
//   SN3  B  #4 s1 10:05 ERROR  ->  #5 B s1 12:00 FAIL (scale_z)
//   SN4  B  #6 s2 10:05 ABORTED  ->  #7 B s2 13:00 PASS
//   SN5  A  #8 s2 14:00 FAIL (noise_density_x), but #9 s2 09:00 PASS: a late upload of an
//        earlier test (a higher id, an earlier start): #9 is the first attempt, #8 the last
//   SN6  A  #10 s1 15:00 FAIL (bias_x) and #11 s2 15:00 PASS: the same second; the id orders them
std::vector<DutTestRow> line() {
  return {row(1, "SN1", "A", 1, "2026-12-12T10:00:00Z", "FAIL", {"bias_x", "bias_x", "scale_z"}),
          row(2, "SN1", "A", 2, "2026-12-12T11:00:00Z", "PASS"),
          row(3, "SN2", "A", 1, "2026-12-12T10:00:00Z", "PASS"),
          row(4, "SN3", "B", 1, "2026-12-12T10:05:00Z", "ERROR"),
          row(5, "SN3", "B", 1, "2026-12-12T12:00:00Z", "FAIL", {"scale_z"}),
          row(6, "SN4", "B", 2, "2026-12-12T10:05:00Z", "ABORTED"),
          row(7, "SN4", "B", 2, "2026-12-12T13:00:00Z", "PASS"),
          row(8, "SN5", "A", 2, "2026-12-12T14:00:00Z", "FAIL", {"noise_density_x"}),
          row(9, "SN5", "A", 2, "2026-12-12T09:00:00Z", "PASS"),
          row(10, "SN6", "A", 1, "2026-12-12T15:00:00Z", "FAIL", {"bias_x"}),
          row(11, "SN6", "A", 2, "2026-12-12T15:00:00Z", "PASS")};
}

void expect_counts(const YieldCounts& c, int64_t tested, int64_t tests, int64_t passed, int64_t failed,
                   int64_t error, int64_t aborted, int64_t first_pass, int64_t last_pass) {
  EXPECT_EQ(c.tested, tested);
  EXPECT_EQ(c.tests, tests);
  EXPECT_EQ(c.passed, passed);
  EXPECT_EQ(c.failed, failed);
  EXPECT_EQ(c.error, error);
  EXPECT_EQ(c.aborted, aborted);
  EXPECT_EQ(c.first_pass, first_pass);
  EXPECT_EQ(c.last_pass, last_pass);
  EXPECT_DOUBLE_EQ(c.fpy, static_cast<double>(first_pass) / static_cast<double>(tested));
  EXPECT_DOUBLE_EQ(c.lpy, static_cast<double>(last_pass) / static_cast<double>(tested));
}

}  // namespace

TEST(Yield, CountsAttemptsSerialsAndOutcomes) {
  // passed #2 #3 #7 #9 #11; failed #1 #5 #8 #10; error #4 and #6 (ABORTED).
  // first attempts: SN1 #1 FAIL, SN2 #3 PASS, SN3 #4 ERROR, SN4 #6 ABORTED, SN5 #9 PASS, SN6 #10 FAIL -> 2
  // last attempts:  SN1 #2 PASS, SN2 #3 PASS, SN3 #5 FAIL, SN4 #7 PASS, SN5 #8 FAIL, SN6 #11 PASS -> 4
  const auto c = yield_counts(line());
  expect_counts(c, 6, 11, 5, 4, 2, 1, 2, 4);
  EXPECT_DOUBLE_EQ(c.fpy, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(c.lpy, 2.0 / 3.0);
}

TEST(Yield, FirstAndLastByStartTimeThenIdNotByRowOrder) {
  auto rows = line();
  std::reverse(rows.begin(), rows.end());  // the order rows arrive in changes nothing
  const auto c = yield_counts(rows);
  EXPECT_EQ(c.first_pass, 2);
  EXPECT_EQ(c.last_pass, 4);
  // Only SN5's late upload: by time #9 (PASS) is first and #8 (FAIL) last.
  const auto sn5 = yield_counts({rows[2], rows[3]});
  ASSERT_EQ(rows[2].serial, "SN5");
  EXPECT_EQ(sn5.first_pass, 1);
  EXPECT_EQ(sn5.last_pass, 0);
  // Only SN6, both in the same second: #10 (FAIL) is first, #11 (PASS) last.
  const auto sn6 = yield_counts({rows[0], rows[1]});
  ASSERT_EQ(rows[0].serial, "SN6");
  EXPECT_EQ(sn6.first_pass, 0);
  EXPECT_EQ(sn6.last_pass, 1);
}

TEST(Yield, ParetoCountsFailedAttemptsPerCheckMostFirst) {
  // bias_x: #1 (two segments, one attempt) and #10 -> 2; scale_z: #1 and #5 -> 2; noise_density_x: #8 -> 1.
  const auto p = failure_pareto(line());
  const std::vector<ParetoEntry> want = {{"bias_x", 2}, {"scale_z", 2}, {"noise_density_x", 1}};
  EXPECT_EQ(p, want);
}

TEST(Yield, PerStationAndPerSocketAreTheSummaryOfTheirRows) {
  const auto s = summarize_yield(line());
  ASSERT_EQ(s.per_station.size(), 2u);
  // A: #1 #2 #3 #8 #9 #10 #11; serials SN1 SN2 SN5 SN6; first PASS: SN2, SN5; last PASS: SN1 SN2 SN6.
  expect_counts(s.per_station.at("A"), 4, 7, 4, 3, 0, 0, 2, 3);
  // B: #4 #5 #6 #7; serials SN3 SN4; first PASS: none; last PASS: SN4.
  expect_counts(s.per_station.at("B"), 2, 4, 1, 1, 2, 1, 0, 1);
  ASSERT_EQ(s.per_socket.size(), 2u);
  // socket 1: #1 #3 #4 #5 #10; serials SN1 SN2 SN3 SN6; first PASS: SN2; last PASS: SN2.
  expect_counts(s.per_socket.at({1, "s1"}), 4, 5, 1, 3, 1, 0, 1, 1);
  // socket 2: #2 #6 #7 #8 #9 #11; serials SN1 SN4 SN5 SN6; first PASS: SN1 (#2) SN5 (#9) SN6 (#11);
  // last PASS: SN1 SN4 SN6.
  expect_counts(s.per_socket.at({2, "s2"}), 4, 6, 4, 1, 1, 1, 3, 3);
  expect_counts(s.total, 6, 11, 5, 4, 2, 1, 2, 4);
}

TEST(Yield, NothingGivesZerosNotNaN) {
  const auto s = summarize_yield({});
  EXPECT_EQ(s.total.tested, 0);
  EXPECT_EQ(s.total.fpy, 0.0);
  EXPECT_EQ(s.total.lpy, 0.0);
  EXPECT_TRUE(s.pareto.empty());
  EXPECT_TRUE(s.per_socket.empty());
}
