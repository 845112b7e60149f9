// Opening a store: the locator's backend, migrations from an empty database, re-opening it.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <soci/soci.h>

#include "quality/store_query.hpp"
#include "store/migrations.hpp"
#include "store/store.hpp"

namespace fs = std::filesystem;
using tr::store::Backend;
using tr::store::Store;
using tr::store::StoreError;

namespace {

fs::path scratch(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("tr_test_store_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::path p = dir / name;
  fs::remove(p);
  return p;
}

long long count(soci::session& sql, const std::string& table) {
  long long n = -1;
  sql << "SELECT COUNT(*) FROM " + table, soci::into(n);
  return n;
}

}  // namespace

TEST(StoreLocator, SqlitePathsAndPostgresqlUrisAndKeywordStrings) {
  EXPECT_EQ(tr::store::parse_locator("./tumblerig.db").backend, Backend::sqlite);
  EXPECT_EQ(tr::store::parse_locator("/var/lib/x/db file.db").backend, Backend::sqlite);
  EXPECT_EQ(tr::store::parse_locator("postgresql://u@localhost/line").backend, Backend::postgresql);
  EXPECT_EQ(tr::store::parse_locator("postgres://localhost/line").backend, Backend::postgresql);
  EXPECT_EQ(tr::store::parse_locator("host=/tmp port=5433 dbname=line").backend, Backend::postgresql);
  EXPECT_THROW(tr::store::parse_locator(""), StoreError);
}

TEST(StoreLocator, PasswordsAreRedactedInMessages) {
  EXPECT_EQ(tr::store::redacted(tr::store::parse_locator("postgresql://op:s3cret@db.line/yield")),
            "postgresql://op:***@db.line/yield");
  EXPECT_EQ(tr::store::redacted(tr::store::parse_locator("host=db password=s3cret dbname=y")),
            "host=db password=*** dbname=y");
  EXPECT_EQ(tr::store::redacted(tr::store::parse_locator("./a.db")), "./a.db");
}

TEST(StoreMigrations, AnEmptySqliteFileGetsTheSchemaAndReopeningAddsNothing) {
  const fs::path db = scratch("migrate with space.db");
  {
    auto s = Store::open(db.string());
    EXPECT_EQ(s->schema_version(), tr::store::kSchemaVersion);
    EXPECT_EQ(count(s->session(), "schema_migrations"), tr::store::kSchemaVersion);
    for (const char* t : {"runs", "dut_tests", "measurements", "stops"}) EXPECT_EQ(count(s->session(), t), 0) << t;
  }
  ASSERT_TRUE(fs::exists(db));
  auto again = Store::open(db.string());
  EXPECT_EQ(again->schema_version(), tr::store::kSchemaVersion);
  EXPECT_EQ(count(again->session(), "schema_migrations"), tr::store::kSchemaVersion);
}

TEST(StoreMigrations, ANewerSchemaIsRefused) {
  const fs::path db = scratch("newer.db");
  {
    auto s = Store::open(db.string());
    s->session() << "INSERT INTO schema_migrations (version, applied_utc) VALUES (:v, '2030-01-01T00:00:00Z')",
        soci::use(tr::store::kSchemaVersion + 1);
  }
  try {
    Store::open(db.string());
    FAIL() << "opened a schema newer than this build's";
  } catch (const StoreError& e) {
    const std::string newer = "schema version " + std::to_string(tr::store::kSchemaVersion + 1) + " is newer";
    EXPECT_NE(std::string(e.what()).find(newer), std::string::npos) << e.what();
  }
}

TEST(StoreOpen, AMissingFolderIsAnErrorThatNamesThePath) {
  const std::string db = "/nonexistent-tumblerig-dir/x.db";
  try {
    Store::open(db);
    FAIL() << "opened a database in a folder that does not exist";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find(db), std::string::npos) << e.what();
  }
}

// ---- Upload: the same bodies on SQLite and, when TUMBLERIG_TEST_PG holds a libpq locator, PostgreSQL.
#include <cstdlib>

#include <nlohmann/json.hpp>

#include <cctype>

#include "store/upload.hpp"
#include "tests/pg/pg_cluster.hpp"

namespace {

using nlohmann::json;

// A run of `n` DUTs with 2 checks and 3 stops each, as report.json and duts/*.json hold them.
tr::store::RunDocuments synthetic_run(int n, const std::string& started = "2026-12-12T10:00:00Z") {
  tr::store::RunDocuments docs;
  docs.folder = "20261212-100000-eol";
  json devices = json::array(), records = json::array();
  for (int i = 1; i <= n; ++i) {
    const std::string id = "dut" + std::to_string(i);
    devices.push_back({{"id", id},
                       {"segments", {{{"axis", "Z"}, {"stops", {{{"angle_deg", 0.0}, {"g_norm_mps2", 9.80}},
                                                                {{"angle_deg", 90.0}, {"g_norm_mps2", 9.81}},
                                                                {{"angle_deg", 180.0}, {"g_norm_mps2", nullptr}}}}}}}});
    const std::string file = "duts/SN" + std::to_string(i) + ".20261212T100000Z.json";
    records.push_back(file);
    json d = {{"serial", "SN" + std::to_string(i)}, {"part_number", "ACC-1"}, {"station", "st-A"},
              {"socket", {{"label", id}, {"number", i}}}, {"operator", "anna"}, {"lot", nullptr},
              {"attempt", 1}, {"started_utc", started}, {"finished_utc", "2026-12-12T10:05:00Z"},
              {"outcome", i == 2 ? "FAIL" : "PASS"}, {"marginal", false},
              {"device", {{"id", id}, {"model", "mpu9250"}}},
              {"checks", {{{"name", "bias_x"}, {"segment", nullptr}, {"value", 0.01}, {"limit", {-0.6, 0.6}},
                           {"units", "m/s^2"}, {"comparison", "in"}, {"passed", true}, {"u", 0.002}, {"marginal", false}},
                          {{"name", "g_norm_std"}, {"segment", "Z"}, {"value", 0.03}, {"limit", 0.05},
                           {"units", "m/s^2"}, {"comparison", "<="}, {"passed", true}, {"u", nullptr}, {"marginal", true}}}}};
    docs.duts.push_back({file, d.dump(2)});
  }
  docs.report = {{"tool", {{"version", "0.1.0"}}}, {"recipe", "eol"}, {"rig", {{"station", "st-A"}}},
                 {"inputs", {{"recipe_sha256", std::string(64, 'a')}, {"rig_config_sha256", nullptr}}},
                 {"operator", "anna"}, {"lot", nullptr}, {"part_number", "ACC-1"},
                 {"started_utc", started}, {"finished_utc", "2026-12-12T10:05:00Z"}, {"outcome", "FAIL"},
                 {"devices", devices}, {"dut_records", records}};
  return docs;
}

class StoreUpload : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (GetParam() == "postgresql") {
      if (const char* pg = std::getenv("TUMBLERIG_TEST_PG"); pg && *pg) {
        locator_ = pg;
        auto s = Store::open(locator_);  // a clean schema for this test
        s->session() << "DROP TABLE IF EXISTS stops, measurements, dut_tests, runs, schema_migrations";
      } else {
        // A fresh database of the throwaway cluster, named after the test.
        std::string name = std::string("store_") + ::testing::UnitTest::GetInstance()->current_test_info()->name();
        for (char& c : name) c = std::isalnum(static_cast<unsigned char>(c)) ? std::tolower(c) : '_';
        locator_ = tr_test::PgCluster::shared().createdb(name.substr(0, 60));
      }
    } else {
      std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
      for (char& c : name)
        if (c == '/') c = '_';  // "Case/0": one file name
      locator_ = scratch(name + ".db").string();
    }
    store_ = Store::open(locator_);
  }
  std::string locator_;
  std::unique_ptr<Store> store_;
};

TEST_P(StoreUpload, EveryRowOnceAndASecondUploadInsertsNothing) {
  const auto docs = synthetic_run(3);
  const auto n = tr::store::upload_run(*store_, docs);
  EXPECT_EQ(n.runs, 1);
  EXPECT_EQ(n.dut_tests, 3);
  EXPECT_EQ(n.measurements, 6);
  EXPECT_EQ(n.stops, 6);  // the stop whose |g| was not computable has no row
  soci::session& sql = store_->session();
  std::string key, seg;
  sql << "SELECT run_key FROM runs", soci::into(key);
  EXPECT_EQ(key, "st-A/2026-12-12T10:00:00Z/20261212-100000-eol");
  double lo = 0, hi = 0;
  soci::indicator lo_ind = soci::i_ok, hi_ind = soci::i_ok, u_ind = soci::i_ok;
  double u = 0;
  sql << "SELECT limit_low, limit_high FROM measurements WHERE check_name = 'bias_x' AND dut_test_id ="
         " (SELECT id FROM dut_tests WHERE serial = 'SN1')", soci::into(lo, lo_ind), soci::into(hi, hi_ind);
  EXPECT_DOUBLE_EQ(lo, -0.6);
  EXPECT_DOUBLE_EQ(hi, 0.6);
  sql << "SELECT limit_low, limit_high, u, segment FROM measurements WHERE check_name = 'g_norm_std' AND dut_test_id ="
         " (SELECT id FROM dut_tests WHERE serial = 'SN3')", soci::into(lo, lo_ind), soci::into(hi, hi_ind),
      soci::into(u, u_ind), soci::into(seg);
  EXPECT_EQ(lo_ind, soci::i_null);
  EXPECT_DOUBLE_EQ(hi, 0.05);
  EXPECT_EQ(u_ind, soci::i_null);
  EXPECT_EQ(seg, "Z");
  long long fails = 0;
  sql << "SELECT COUNT(*) FROM dut_tests WHERE outcome = 'FAIL'", soci::into(fails);
  EXPECT_EQ(fails, 1);

  const auto again = tr::store::upload_run(*store_, docs);
  EXPECT_EQ(again.runs + again.dut_tests + again.measurements + again.stops, 0);
  EXPECT_EQ(count(sql, "runs"), 1);
  EXPECT_EQ(count(sql, "dut_tests"), 3);
  EXPECT_EQ(count(sql, "measurements"), 6);
  EXPECT_EQ(count(sql, "stops"), 6);
}

TEST_P(StoreUpload, AFailureMidRunLeavesNoRowAtAll) {
  auto docs = synthetic_run(3);
  json bad = json::parse(docs.duts[2].bytes);
  bad["checks"][1].erase("comparison");  // the third DUT's second check: after 2 DUTs' rows went in
  docs.duts[2].bytes = bad.dump();
  EXPECT_THROW(tr::store::upload_run(*store_, docs), StoreError);
  for (const char* t : {"runs", "dut_tests", "measurements", "stops"}) EXPECT_EQ(count(store_->session(), t), 0) << t;
  // and the store is usable afterwards: the good run goes in whole
  EXPECT_EQ(tr::store::upload_run(*store_, synthetic_run(3)).dut_tests, 3);
}

// Another run (another folder) whose DUT test has the same key but other content is another test:
// refused whole and loudly (the run stays queued), never merged into the stored one nor dropped.
TEST_P(StoreUpload, ADifferentTestUnderAStoredKeyIsRefusedNotMergedOrDropped) {
  ASSERT_EQ(tr::store::upload_run(*store_, synthetic_run(3)).dut_tests, 3);
  auto other = synthetic_run(3);
  other.folder = "20261212-100000-eol-2";
  json d = json::parse(other.duts[0].bytes);
  d["outcome"] = "FAIL";
  other.duts[0].bytes = d.dump(2);
  try {
    tr::store::upload_run(*store_, other);
    ADD_FAILURE() << "a different DUT test under a stored key was accepted";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("a different DUT test of serial SN1 at station st-A, socket 1, started "
                                         "2026-12-12T10:00:00Z is already stored"),
              std::string::npos) << e.what();
  }
  EXPECT_EQ(count(store_->session(), "runs"), 1);
  EXPECT_EQ(count(store_->session(), "dut_tests"), 3);
  EXPECT_EQ(count(store_->session(), "measurements"), 6);
  long long fails = 0;
  store_->session() << "SELECT COUNT(*) FROM dut_tests WHERE outcome = 'FAIL'", soci::into(fails);
  EXPECT_EQ(fails, 1);  // SN2 only: the stored SN1 is untouched
}

TEST_P(StoreUpload, ReopeningAMigratedStoreKeepsItsRows) {
  tr::store::upload_run(*store_, synthetic_run(2));
  store_.reset();
  auto s = Store::open(locator_);
  EXPECT_EQ(s->schema_version(), tr::store::kSchemaVersion);
  EXPECT_EQ(count(s->session(), "schema_migrations"), tr::store::kSchemaVersion);
  EXPECT_EQ(count(s->session(), "dut_tests"), 2);
}

// A store that a station running the first release made (migration 1 only, with rows in it) is
// brought to this build's version when opened: migration 2's indexes appear, the rows stay, and
// the queries that use them answer as before.
TEST_P(StoreUpload, AStoreOfTheFirstReleaseIsMigratedAndKeepsItsRows) {
  for (const char* t : {"stops", "measurements", "dut_tests", "runs", "schema_migrations"})  // SQLite: one at a time
    store_->session() << std::string("DROP TABLE ") + t;
  const Backend backend = store_->backend();
  {
    soci::session& sql = store_->session();
    sql << "CREATE TABLE schema_migrations (version INTEGER PRIMARY KEY, applied_utc TEXT NOT NULL)";
    const auto all = tr::store::migrations(backend);
    ASSERT_GE(all.size(), 2u);
    ASSERT_EQ(all.front().version, 1);
    for (const auto& stmt : all.front().statements) sql << stmt;
    sql << "INSERT INTO schema_migrations (version, applied_utc) VALUES (1, '2026-12-01T00:00:00Z')";
  }
  tr::store::upload_run(*store_, synthetic_run(3));
  store_.reset();
  auto s = Store::open(locator_);
  EXPECT_EQ(s->schema_version(), tr::store::kSchemaVersion);
  EXPECT_EQ(count(s->session(), "schema_migrations"), tr::store::kSchemaVersion);
  EXPECT_EQ(count(s->session(), "dut_tests"), 3);
  EXPECT_EQ(count(s->session(), "measurements"), 6);
  long long indexes = 0;
  s->session() << (backend == Backend::sqlite
                       ? "SELECT COUNT(*) FROM sqlite_master WHERE type = 'index' AND name IN "
                         "('measurements_check_segment', 'measurements_no_value')"
                       : "SELECT COUNT(*) FROM pg_indexes WHERE indexname IN "
                         "('measurements_check_segment', 'measurements_no_value')"),
      soci::into(indexes);
  EXPECT_EQ(indexes, 2);
  EXPECT_EQ(tr::quality::check_segments(s->session(), "g_norm_std"), std::vector<std::string>{"Z"});
  EXPECT_EQ(tr::quality::check_segments(s->session(), "bias_x"), std::vector<std::string>{""});
  EXPECT_TRUE(tr::quality::check_segments(s->session(), "no_such_check").empty());
  // A second open finds nothing to do.
  s.reset();
  auto again = Store::open(locator_);
  EXPECT_EQ(count(again->session(), "schema_migrations"), tr::store::kSchemaVersion);
}

INSTANTIATE_TEST_SUITE_P(Backends, StoreUpload, ::testing::Values("sqlite", "postgresql"));

}  // namespace
