// Opening a store: the locator's backend, migrations from an empty database, re-opening it.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <soci/soci.h>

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
    EXPECT_EQ(s->schema_version(), 1);
    EXPECT_EQ(count(s->session(), "schema_migrations"), 1);
    for (const char* t : {"runs", "dut_tests", "measurements", "stops"}) EXPECT_EQ(count(s->session(), t), 0) << t;
  }
  ASSERT_TRUE(fs::exists(db));
  auto again = Store::open(db.string());
  EXPECT_EQ(again->schema_version(), 1);
  EXPECT_EQ(count(again->session(), "schema_migrations"), 1);
}

TEST(StoreMigrations, ANewerSchemaIsRefused) {
  const fs::path db = scratch("newer.db");
  {
    auto s = Store::open(db.string());
    s->session() << "INSERT INTO schema_migrations (version, applied_utc) VALUES (2, '2030-01-01T00:00:00Z')";
  }
  try {
    Store::open(db.string());
    FAIL() << "opened a schema newer than this build's";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("schema version 2 is newer"), std::string::npos) << e.what();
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
