// The throwaway PostgreSQL harness (pg_cluster.sh, pg_cluster.hpp): what the store tests rely on.
#include <gtest/gtest.h>

#include <unistd.h>

#include "tests/pg/pg_cluster.hpp"

using tr_test::PgCluster;

TEST(PgCluster, SharedClusterGivesEachTestItsOwnDatabase) {
  auto& pg = PgCluster::shared();
  const std::string a = pg.createdb("harness_a"), b = pg.createdb("harness_b");
  EXPECT_EQ(a, pg.uri("harness_a"));
  pg.psql(a, "CREATE TABLE t (x INTEGER); INSERT INTO t VALUES (1), (2), (3)");
  EXPECT_EQ(pg.psql(a, "SELECT sum(x) FROM t"), "6\n");
  // The other database does not see the table.
  EXPECT_THROW(pg.psql(b, "SELECT count(*) FROM t"), std::runtime_error);
  // createdb again starts empty.
  const std::string a2 = pg.createdb("harness_a");
  EXPECT_EQ(pg.psql(a2, "SELECT count(*) FROM pg_tables WHERE tablename = 't'"), "0\n");
}

TEST(PgCluster, UnixSocketOnlyAndPostgres15) {
  auto& pg = PgCluster::shared();
  const std::string db = pg.createdb("harness_version");
  EXPECT_EQ(pg.psql(db, "SHOW listen_addresses"), "\n");
  EXPECT_EQ(pg.psql(db, "SELECT current_setting('server_version_num')::int / 10000"), "15\n");
  EXPECT_EQ(pg.psql(db, "SHOW port"), pg.value("port") + "\n");
}

TEST(PgCluster, PrivateClusterGoesDownAndComesBackWithItsData) {
  const auto state = std::filesystem::temp_directory_path() /
                     ("tumblerig-pg-test-" + std::to_string(::getpid())) / "state";
  std::string root;
  {
    auto pg = PgCluster::start_private(state);
    root = pg->value("root");
    const std::string db = pg->createdb("shift");
    pg->psql(db, "CREATE TABLE t (x INTEGER); INSERT INTO t VALUES (7)");
    pg->pause();
    EXPECT_THROW(pg->psql(db, "SELECT 1"), std::runtime_error);  // the database is down
    pg->resume();
    EXPECT_EQ(pg->psql(db, "SELECT x FROM t"), "7\n");
    EXPECT_TRUE(std::filesystem::exists(root));
  }
  // Gone with its object: folder and state file.
  EXPECT_FALSE(std::filesystem::exists(root));
  EXPECT_FALSE(std::filesystem::exists(state));
}
