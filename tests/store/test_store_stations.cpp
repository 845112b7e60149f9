// A line of stations on one PostgreSQL database, through the real command line: two stations
// screening at the same time (every row arrives, unique keys hold), and the database stopped
// mid-shift (runs go on and queue; after it is back, db sync uploads them and the counts match).
// Counts come from psql, not from the tool.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "store/store.hpp"
#include "tests/pg/pg_cluster.hpp"
#include "tests/quality/yield_sql.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string q(const std::string& s) { return "'" + s + "'"; }

int sh(const std::string& cmd, std::string* out = nullptr) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  size_t n;
  std::string o;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) o.append(buf, n);
  const int st = pclose(p);
  if (out) *out = o;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::string tumblerig() {
  const std::string launcher = TUMBLERIG_LAUNCHER;
  return (launcher.empty() ? "" : launcher + " ") + std::string(TUMBLERIG_BINARY);
}

fs::path fresh(const std::string& name) {
  auto d = fs::temp_directory_path() / ("tumblerig-stations-" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string rig(const fs::path& dir, const std::string& station) {
  const auto p = dir / (station + ".json");
  std::ofstream(p) << json{{"kind", "sim"}, {"station", station}}.dump();
  return p.string();
}

// `runs` runs in sequence on one station, each with 8 fresh serials; a shell command line.
std::string shift(const std::string& rig_path, const fs::path& out, const std::string& db, const std::string& prefix,
                  int runs) {
  std::string cmd;
  for (int r = 1; r <= runs; ++r) {
    std::string serials;
    for (int i = 1; i <= 8; ++i) serials += " --serial dut" + std::to_string(i) + "=" + prefix + std::to_string(r) + "-" + std::to_string(i);
    cmd += (cmd.empty() ? "" : " && ") + tumblerig() + " run -q " + q(std::string(TUMBLERIG_SOURCE_DIR) + "/fixtures/recipes/eol_8dut.json") +
           " --rig " + q(rig_path) + " --out " + q((out / (prefix + std::to_string(r))).string()) + " --db " + q(db) +
           serials + " </dev/null >/dev/null";
  }
  return cmd;
}

long long pg_count(const tr_test::PgCluster& pg, const std::string& uri, const std::string& sql) {
  return std::stoll(pg.psql(uri, sql));
}

long long document_measurements(const fs::path& root) {
  long long m = 0;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.path().parent_path().filename() == "duts" && e.path().extension() == ".json") {
      std::ifstream f(e.path());
      m += json::parse(f).at("checks").size();
    }
  return m;
}

// psql's rows as text fields, for the yield-against-SQL comparison.
tr_test::SqlRows psql_rows(const tr_test::PgCluster& pg, const std::string& uri) {
  return [&pg, uri](const std::string& sql) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream lines(pg.psql(uri, sql));
    for (std::string line; std::getline(lines, line);) {
      std::vector<std::string> fields;
      std::istringstream f(line);
      for (std::string v; std::getline(f, v, '\t');) fields.push_back(v);
      if (!line.empty() && line.back() == '\t') fields.emplace_back();
      rows.push_back(fields);
    }
    return rows;
  };
}

json yield_json(const std::string& uri, const std::string& filters) {
  std::string out;
  EXPECT_EQ(sh(tumblerig() + " yield --json --db " + q(uri) + " " + filters + " 2>/dev/null", &out), 0) << out;
  return json::parse(out);
}

}  // namespace

TEST(LineOfStations, TwoStationsAtOnceIntoOnePostgresqlDatabase) {
  auto& pg = tr_test::PgCluster::shared();
  const std::string uri = pg.createdb("store_two_stations");
  const auto dir = fresh("two");
  const int runs = 3;
  const std::string both = "( " + shift(rig(dir, "st-A"), dir / "A", uri, "A", runs) + " ) & a=$!; ( " +
                           shift(rig(dir, "st-B"), dir / "B", uri, "B", runs) + " ) & b=$!; wait $a && wait $b";
  std::string out;
  std::ofstream(dir / "two.sh") << both << "\n";  // a file: the command lines hold quotes of their own
  ASSERT_EQ(sh("bash " + q((dir / "two.sh").string()), &out), 0) << out;
  EXPECT_EQ(pg_count(pg, uri, "SELECT COUNT(*) FROM runs"), 2 * runs);
  EXPECT_EQ(pg_count(pg, uri, "SELECT COUNT(*) FROM dut_tests"), 2 * runs * 8);
  EXPECT_EQ(pg_count(pg, uri, "SELECT COUNT(*) FROM dut_tests WHERE station = 'st-A'"), runs * 8);
  EXPECT_EQ(pg_count(pg, uri, "SELECT COUNT(DISTINCT serial) FROM dut_tests"), 2 * runs * 8);
  EXPECT_EQ(pg_count(pg, uri, "SELECT COUNT(*) FROM (SELECT DISTINCT serial, station, socket_number, started_utc FROM dut_tests) k"),
            2 * runs * 8);
  EXPECT_EQ(pg_count(pg, uri, "SELECT COUNT(*) FROM measurements"), document_measurements(dir));
  EXPECT_EQ(pg_count(pg, uri, "SELECT COUNT(*) FROM dut_tests t JOIN runs r ON r.id = t.run_id WHERE r.station <> t.station"), 0);
  EXPECT_EQ(pg_count(pg, uri, "SELECT COUNT(*) FROM schema_migrations"), tr::store::kSchemaVersion);
  // What the line reads: `tumblerig yield` over both stations' rows agrees with plain SQL.
  const auto rows = psql_rows(pg, uri);
  const json all = yield_json(uri, "");
  EXPECT_EQ(all.at("tested").get<long long>(), 2 * runs * 8);
  EXPECT_EQ(all.at("per_station").size(), 2u);
  tr_test::expect_yield_matches_sql(rows, all, "1 = 1");
  tr_test::expect_yield_matches_sql(rows, yield_json(uri, "--station st-A"), "station = 'st-A'");
  tr_test::expect_yield_matches_sql(rows, yield_json(uri, "--station st-B"), "station = 'st-B'");
}

TEST(LineOfStations, PostgresqlStoppedMidShiftQueuesAndDbSyncUploads) {
  const auto dir = fresh("down");
  auto pg = tr_test::PgCluster::start_private(dir / "cluster" / "state");
  const std::string uri = pg->createdb("store_down");
  const std::string st = rig(dir, "st-C");
  std::string out;
  ASSERT_EQ(sh(shift(st, dir / "runs", uri, "U", 1), &out), 0) << out;  // up: written
  pg->pause();
  ASSERT_EQ(sh(shift(st, dir / "runs", uri, "Q", 2), &out), 0) << out;  // down: PASS, queued
  for (const char* r : {"Q1", "Q2"}) {
    std::ifstream f(dir / "runs" / r / "report.json");
    const json rep = json::parse(f);
    EXPECT_EQ(rep.at("outcome"), "PASS");
    EXPECT_EQ(rep.at("store").at("status"), "queued");
    EXPECT_TRUE(fs::exists(dir / "runs" / r / "store.pending"));
  }
  pg->resume();
  EXPECT_EQ(pg_count(*pg, uri, "SELECT COUNT(*) FROM dut_tests"), 8);
  ASSERT_EQ(sh(tumblerig() + " db sync " + q((dir / "runs").string()) + " --db " + q(uri), &out), 0) << out;
  EXPECT_NE(out.find("2 runs uploaded"), std::string::npos) << out;
  EXPECT_EQ(pg_count(*pg, uri, "SELECT COUNT(*) FROM runs"), 3);
  EXPECT_EQ(pg_count(*pg, uri, "SELECT COUNT(*) FROM dut_tests"), 24);
  EXPECT_EQ(pg_count(*pg, uri, "SELECT COUNT(*) FROM measurements"), document_measurements(dir / "runs"));
  ASSERT_EQ(sh(tumblerig() + " db sync " + q((dir / "runs").string()) + " --db " + q(uri), &out), 0) << out;
  EXPECT_NE(out.find("0 runs uploaded"), std::string::npos) << out;
  EXPECT_EQ(pg_count(*pg, uri, "SELECT COUNT(*) FROM dut_tests"), 24);
}
