#pragma once
// `tumblerig yield --json` against plain SQL written here, independently of quality/store_query.cpp:
// every count, FPY and LPY (window functions for a serial's first and last attempt), the Pareto,
// per station and per socket. For any test that fills a store (tests/quality/store_commands.cpp;
// the two-station test can call it with its own psql/sqlite3 runner).
//   expect_yield_matches_sql(query, yield_json, "station = 'A'")
// `query` runs one SELECT on the store and returns its rows as text fields; `cond` is the SQL
// condition on dut_tests (alias d) that the yield command's filters mean.
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tr_test {

using SqlRows = std::function<std::vector<std::vector<std::string>>(const std::string&)>;

inline void expect_yield_matches_sql(const SqlRows& query, const nlohmann::json& j, const std::string& cond) {
  using nlohmann::json;
  const auto number = [&query](const std::string& q) { return std::stoll(query(q).at(0).at(0)); };
  const auto c = query(
      "SELECT COUNT(*), COUNT(DISTINCT serial), SUM(CASE WHEN outcome = 'PASS' THEN 1 ELSE 0 END), "
      "SUM(CASE WHEN outcome = 'FAIL' THEN 1 ELSE 0 END), SUM(CASE WHEN outcome IN ('ERROR', 'ABORTED') THEN 1 ELSE 0 "
      "END), SUM(CASE WHEN outcome = 'ABORTED' THEN 1 ELSE 0 END) FROM dut_tests d WHERE " + cond)[0];
  EXPECT_EQ(j.at("tests").get<long long>(), std::stoll(c[0])) << cond;
  EXPECT_EQ(j.at("tested").get<long long>(), std::stoll(c[1])) << cond;
  EXPECT_EQ(j.at("passed").get<long long>(), std::stoll(c[2])) << cond;
  EXPECT_EQ(j.at("failed").get<long long>(), std::stoll(c[3])) << cond;
  EXPECT_EQ(j.at("error").get<long long>(), std::stoll(c[4])) << cond;
  EXPECT_EQ(j.at("aborted").get<long long>(), std::stoll(c[5])) << cond;
  const auto ends = [&](const char* order) {
    return number("SELECT COUNT(*) FROM (SELECT outcome, ROW_NUMBER() OVER (PARTITION BY serial ORDER BY " +
                    std::string(order) + ") AS k FROM dut_tests d WHERE " + cond +
                    ") t WHERE k = 1 AND outcome = 'PASS'");
  };
  const long long first = ends("started_utc, id"), last = ends("started_utc DESC, id DESC");
  const double tested = std::stod(c[1]);
  EXPECT_EQ(j.at("first_pass").get<long long>(), first) << cond;
  EXPECT_EQ(j.at("last_pass").get<long long>(), last) << cond;
  EXPECT_DOUBLE_EQ(j.at("fpy").get<double>(), first / tested) << cond;
  EXPECT_DOUBLE_EQ(j.at("lpy").get<double>(), last / tested) << cond;

  const auto pareto = query(
      "SELECT m.check_name, COUNT(DISTINCT m.dut_test_id) FROM measurements m JOIN dut_tests d ON d.id = "
      "m.dut_test_id WHERE m.passed = 0 AND " + cond + " GROUP BY m.check_name ORDER BY 2 DESC, 1");
  ASSERT_EQ(j.at("pareto").size(), pareto.size()) << cond;
  for (size_t i = 0; i < pareto.size(); ++i) {
    EXPECT_EQ(j["pareto"][i].at("check"), pareto[i][0]) << cond;
    EXPECT_EQ(j["pareto"][i].at("count").get<long long>(), std::stoll(pareto[i][1])) << cond;
  }

  const auto group = [&](const std::string& cols, const json& entries, const std::vector<std::string>& keys) {
    const auto g = query("SELECT " + cols + ", COUNT(*), COUNT(DISTINCT serial), SUM(CASE WHEN outcome = 'PASS' "
                          "THEN 1 ELSE 0 END), SUM(CASE WHEN outcome = 'FAIL' THEN 1 ELSE 0 END) FROM dut_tests d "
                          "WHERE " + cond + " GROUP BY " + cols + " ORDER BY " + cols);
    ASSERT_EQ(entries.size(), g.size()) << cols << " " << cond;
    for (size_t i = 0; i < g.size(); ++i) {
      for (size_t k = 0; k < keys.size(); ++k) {
        const json& v = entries[i].at(keys[k]);
        EXPECT_EQ(v.is_string() ? v.get<std::string>() : std::to_string(v.get<long long>()), g[i][k]) << cols;
      }
      const size_t n = keys.size();
      EXPECT_EQ(entries[i].at("tests").get<long long>(), std::stoll(g[i][n])) << cols;
      EXPECT_EQ(entries[i].at("tested").get<long long>(), std::stoll(g[i][n + 1])) << cols;
      EXPECT_EQ(entries[i].at("passed").get<long long>(), std::stoll(g[i][n + 2])) << cols;
      EXPECT_EQ(entries[i].at("failed").get<long long>(), std::stoll(g[i][n + 3])) << cols;
    }
  };
  group("station", j.at("per_station"), {"station"});
  group("socket_number, socket_label", j.at("per_socket"), {"socket_number", "socket"});
}

}  // namespace tr_test
