#include "store/migrations.hpp"

namespace tr::store {

namespace {

// Migration 1: the agreed schema (notes/store-schema.md), text for text, with <PK> per backend.
std::vector<std::string> schema_v1(Backend backend) {
  const std::string pk = backend == Backend::sqlite ? "INTEGER PRIMARY KEY" : "BIGSERIAL PRIMARY KEY";
  return {
      "CREATE TABLE runs ("
      " id            " + pk + ","
      " run_key       TEXT NOT NULL UNIQUE,"
      " station       TEXT NOT NULL,"
      " recipe_name   TEXT NOT NULL,"
      " recipe_sha256 TEXT NOT NULL,"
      " rig_sha256    TEXT,"
      " tool_version  TEXT NOT NULL,"
      " operator      TEXT, lot TEXT, part_number TEXT,"
      " started_utc   TEXT NOT NULL,"
      " finished_utc  TEXT NOT NULL,"
      " outcome       TEXT NOT NULL)",

      "CREATE TABLE dut_tests ("
      " id            " + pk + ","
      " run_id        BIGINT NOT NULL REFERENCES runs(id),"
      " serial        TEXT NOT NULL,"
      " part_number   TEXT,"
      " model         TEXT NOT NULL,"
      " device_id     TEXT NOT NULL,"
      " station       TEXT NOT NULL,"
      " socket_label  TEXT NOT NULL,"
      " socket_number INTEGER NOT NULL,"
      " operator      TEXT, lot TEXT,"
      " attempt       INTEGER NOT NULL,"
      " started_utc   TEXT NOT NULL,"
      " finished_utc  TEXT NOT NULL,"
      " outcome       TEXT NOT NULL,"
      " marginal      INTEGER NOT NULL,"
      " record_sha256 TEXT NOT NULL,"
      " UNIQUE (serial, station, socket_number, started_utc))",
      "CREATE INDEX dut_tests_serial  ON dut_tests (serial)",
      "CREATE INDEX dut_tests_started ON dut_tests (started_utc)",

      "CREATE TABLE measurements ("
      " dut_test_id   BIGINT NOT NULL REFERENCES dut_tests(id),"
      " check_name    TEXT NOT NULL,"
      " segment       TEXT NOT NULL,"
      " value         DOUBLE PRECISION,"
      " limit_low     DOUBLE PRECISION,"
      " limit_high    DOUBLE PRECISION,"
      " comparison    TEXT NOT NULL,"
      " units         TEXT NOT NULL,"
      " u             DOUBLE PRECISION,"
      " passed        INTEGER NOT NULL,"
      " marginal      INTEGER NOT NULL,"
      " UNIQUE (dut_test_id, check_name, segment))",
      "CREATE INDEX measurements_check ON measurements (check_name, dut_test_id)",

      "CREATE TABLE stops ("
      " dut_test_id   BIGINT NOT NULL REFERENCES dut_tests(id),"
      " segment       TEXT NOT NULL,"
      " angle_deg     DOUBLE PRECISION NOT NULL,"
      " g_norm_mps2   DOUBLE PRECISION NOT NULL,"
      " UNIQUE (dut_test_id, segment, angle_deg))",
  };
}

// Migration 2: indexes that keep `tumblerig spc` under a second on PostgreSQL at 100 000 DUT tests
// (README "Results store: speed"). Migration 1's (check_name, dut_test_id) index finds a check's
// rows, but the segment and the NULL test then need the row itself: a heap visit per DUT test,
// 0.7 s each on PostgreSQL. With the segment in the index a check's segments are read from the
// index alone, and the partial index holds only the rare measurements without a value.
std::vector<std::string> schema_v2() {
  return {
      "CREATE INDEX measurements_check_segment ON measurements (check_name, segment, dut_test_id)",
      "CREATE INDEX measurements_no_value ON measurements (check_name, segment, dut_test_id) WHERE value IS NULL",
  };
}

}  // namespace

std::vector<Migration> migrations(Backend backend) {
  return {{1, "runs, dut_tests, measurements, stops (issue 11)", schema_v1(backend)},
          {2, "measurement indexes for spc: (check, segment) and the values that are NULL", schema_v2()}};
}

}  // namespace tr::store
