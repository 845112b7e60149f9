// `tumblerig yield` and `tumblerig spc` on a real results store, SQLite and PostgreSQL with the same
// test bodies. The store is filled through SQL (a line of two stations with retests, late uploads
// and one second shared by two sockets); every figure the commands print is compared with SQL
// written here, independently of quality/store_query.cpp, and run by the sqlite3 and psql clients.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <soci/soci.h>
#include <sys/wait.h>
#include <unistd.h>

#include "store/store.hpp"
#include "tests/pg/pg_cluster.hpp"
#include "tests/quality/yield_sql.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using tr_test::PgCluster;

namespace {

struct Cli {
  int code = -1;
  std::string out;
};

Cli sh(const std::string& cmd) {
  Cli r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = ::pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// tumblerig ARGS: stdout only (JSON), or stdout and stderr (messages).
Cli tumblerig(const std::string& args, bool with_stderr = false) {
  return sh(std::string(TUMBLERIG_BINARY) + " " + args + (with_stderr ? " 2>&1" : " 2>/dev/null"));
}

std::string test_name() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string n = std::string(info->test_suite_name()) + "_" + info->name();
  for (char& c : n) c = std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::tolower(c)) : '_';
  return n;
}

// One backend: a fresh, migrated store per test, and an independent SQL client for it.
class Backend {
 public:
  explicit Backend(bool pg) : pg_(pg) {
    const std::string name = "q_" + test_name();
    if (pg_) {
      locator_ = PgCluster::shared().createdb(name.substr(0, 60));
    } else {
      const fs::path dir = fs::temp_directory_path() / ("tumblerig-quality-" + std::to_string(::getpid()));
      fs::create_directories(dir);
      locator_ = (dir / (name + ".db")).string();
      fs::remove(locator_);
    }
    store_ = tr::store::Store::open(locator_);
  }
  ~Backend() {
    store_.reset();
    if (!pg_) fs::remove_all(fs::path(locator_).parent_path());  // the cluster goes with the fixture
  }
  Backend(const Backend&) = delete;
  Backend& operator=(const Backend&) = delete;
  const std::string& locator() const { return locator_; }
  soci::session& sql() { return store_->session(); }

  // Rows of `query` as lines of tab-separated fields, from the backend's own command-line client.
  std::string query(const std::string& q) const {
    if (pg_) return PgCluster::shared().psql(locator_, q);
    const Cli r = sh("sqlite3 -batch -tabs -noheader " + PgCluster::q(locator_) + " " + PgCluster::q(q) + " 2>&1");
    if (r.code != 0) throw std::runtime_error("sqlite3: " + r.out);
    return r.out;
  }
  std::vector<std::vector<std::string>> rows(const std::string& q) const {
    std::vector<std::vector<std::string>> out;
    std::istringstream in(query(q));
    std::string line;
    while (std::getline(in, line)) {
      std::vector<std::string> f;
      std::string cell;
      std::istringstream cells(line);
      while (std::getline(cells, cell, '\t')) f.push_back(cell);
      out.push_back(f);
    }
    return out;
  }
  long long number(const std::string& q) const { return std::stoll(rows(q).at(0).at(0)); }

 private:
  bool pg_;
  std::string locator_;
  std::unique_ptr<tr::store::Store> store_;
};

// A deterministic line: 40 serials on stations A and B, sockets 1-4, 1 to 3 attempts each.
struct Line {
  static constexpr int kSerials = 40;
  static constexpr const char* kOutlierSerial = "SN0020";  // its first scale_z is far off
};

uint32_t lcg(uint32_t& s) { return s = s * 1664525u + 1013904223u; }
double unit(uint32_t& s) { return (lcg(s) >> 8) / 16777216.0; }

std::string utc(int minutes) {  // minutes after 2026-12-12T06:00:00Z
  const int h = 6 + minutes / 60, m = minutes % 60;
  char b[32];
  std::snprintf(b, sizeof b, "2026-12-%02dT%02d:%02d:00Z", 12 + h / 24, h % 24, m);
  return b;
}

void fill(soci::session& sql) {
  uint32_t seed = 2026;
  struct Test {
    std::string serial, station, started, outcome, model, lot;
    int socket;
    int attempt;
  };
  std::vector<Test> tests;
  for (int i = 1; i <= Line::kSerials; ++i) {
    char sn[16];
    std::snprintf(sn, sizeof sn, "SN%04d", i);
    const int attempts = 1 + static_cast<int>(lcg(seed) % 3);
    for (int a = 1; a <= attempts; ++a) {
      const double u = unit(seed);
      const char* outcome = u < 0.55 ? "PASS" : u < 0.85 ? "FAIL" : u < 0.93 ? "ERROR" : "ABORTED";
      Test t{sn, (i + a) % 2 ? "A" : "B", utc(i * 7 + a * 90), outcome, i % 2 ? "lsm9ds1" : "mpu9250",
             i <= 20 ? "L1" : "L2", 1 + static_cast<int>(lcg(seed) % 4), a};
      tests.push_back(t);
    }
  }
  // Two attempts of SN0003 in the same second on two sockets: the row id orders them.
  tests.push_back({"SN0003", "A", utc(3000), "FAIL", "lsm9ds1", "L1", 1, 4});
  tests.push_back({"SN0003", "A", utc(3000), "PASS", "lsm9ds1", "L1", 2, 5});
  // Late uploads: every 5th serial's attempts are inserted newest first (higher id, earlier start),
  // and their stored attempt numbers say the opposite of their times.
  for (size_t i = 0; i + 1 < tests.size(); ++i) {
    if (tests[i].serial == tests[i + 1].serial && (tests[i].serial.back() == '5' || tests[i].serial.back() == '0')) {
      std::swap(tests[i], tests[i + 1]);
      std::swap(tests[i].attempt, tests[i + 1].attempt);
      ++i;
    }
  }

  soci::transaction tx(sql);
  int run_no = 0;
  for (const auto& t : tests) {
    ++run_no;
    const std::string key = t.station + "/" + t.started + "/run" + std::to_string(run_no);
    const std::string outcome = t.outcome;
    sql << "INSERT INTO runs (run_key, station, recipe_name, recipe_sha256, tool_version, lot, started_utc, "
           "finished_utc, outcome) VALUES (:k, :s, 'eol_8dut', 'abc', '0.1.0', :l, :t, :t2, :o)",
        soci::use(key), soci::use(t.station), soci::use(t.lot), soci::use(t.started), soci::use(t.started),
        soci::use(outcome);
    long long run_id = 0;
    sql << "SELECT id FROM runs WHERE run_key = :k", soci::use(key), soci::into(run_id);
    const std::string label = "s" + std::to_string(t.socket);
    const int marginal = 0;
    sql << "INSERT INTO dut_tests (run_id, serial, model, device_id, station, socket_label, socket_number, lot, "
           "attempt, started_utc, finished_utc, outcome, marginal, record_sha256) VALUES (:r, :sn, :m, 'dut', :st, "
           ":lab, :num, :lot, :a, :t, :t2, :o, :mg, 'sha')",
        soci::use(run_id), soci::use(t.serial), soci::use(t.model), soci::use(t.station), soci::use(label),
        soci::use(t.socket), soci::use(t.lot), soci::use(t.attempt), soci::use(t.started), soci::use(t.started),
        soci::use(outcome), soci::use(marginal);
    long long dut_id = 0;
    sql << "SELECT id FROM dut_tests WHERE run_id = :r", soci::use(run_id), soci::into(dut_id);
    // A FAIL fails one or two checks; bias_x is measured on Z and Y, scale_z and noise on 'all'.
    const bool fail = outcome == "FAIL";
    const uint32_t pick = lcg(seed) % 4;
    struct M {
      const char* check;
      const char* segment;
      double value;
      std::optional<double> lo, hi;
      const char* cmp;
      bool passed;
      bool null_value;
    };
    const bool outlier = t.serial == Line::kOutlierSerial && t.attempt == 1;
    std::vector<M> ms = {
        {"bias_x", "Z", 0.02 * (unit(seed) - 0.5), -0.1, 0.1, "in", !(fail && pick == 0), false},
        {"bias_x", "Y", 0.02 * (unit(seed) - 0.5), -0.1, 0.1, "in", !(fail && (pick == 0 || pick == 1)), false},
        {"scale_z", "all", outlier ? 1.5 : 1.0 + 0.004 * (unit(seed) - 0.5), 0.98, 1.02, "in",
         !(fail && (pick == 2 || outlier)), false},
        {"noise_density", "all", 100 + 20 * unit(seed), std::nullopt, 150.0, "<=", !(fail && pick == 3),
         run_no % 11 == 0},
    };
    if (fail && pick == 1) ms[2].passed = false;  // two checks: bias_x (Y) and scale_z
    for (const auto& m : ms) {
      const std::string check = m.check, seg = m.segment, cmp = m.cmp;
      const int passed = m.passed ? 1 : 0;
      soci::indicator vi = m.null_value ? soci::i_null : soci::i_ok, li = m.lo ? soci::i_ok : soci::i_null,
                      hi = m.hi ? soci::i_ok : soci::i_null;
      const double v = m.value, lo = m.lo.value_or(0), h = m.hi.value_or(0);
      sql << "INSERT INTO measurements (dut_test_id, check_name, segment, value, limit_low, limit_high, comparison, "
             "units, passed, marginal) VALUES (:d, :c, :s, :v, :lo, :hi, :cmp, 'm/s^2', :p, 0)",
          soci::use(dut_id), soci::use(check), soci::use(seg), soci::use(v, vi), soci::use(lo, li), soci::use(h, hi),
          soci::use(cmp), soci::use(passed);
    }
  }
  tx.commit();
}

void expect_yield_matches_sql(const Backend& b, const json& j, const std::string& cond) {
  tr_test::expect_yield_matches_sql([&b](const std::string& q) { return b.rows(q); }, j, cond);
}

json yield_json(const Backend& b, const std::string& filters) {
  const Cli r = tumblerig("yield --db " + PgCluster::q(b.locator()) + " --json " + filters);
  EXPECT_EQ(r.code, 0) << r.out;
  return json::parse(r.out);
}

class QualityCommands : public ::testing::TestWithParam<bool> {};

}  // namespace

TEST_P(QualityCommands, YieldAgreesWithPlainSqlWithAndWithoutFilters) {
  Backend b(GetParam());
  fill(b.sql());
  const json all = yield_json(b, "");
  EXPECT_GT(all.at("tested").get<long long>(), 30);
  EXPECT_GT(all.at("tests").get<long long>(), all.at("tested").get<long long>());  // retests are there
  EXPECT_GT(all.at("first_pass").get<long long>(), 0);
  EXPECT_LT(all.at("fpy").get<double>(), all.at("lpy").get<double>());
  EXPECT_FALSE(all.at("pareto").empty());
  expect_yield_matches_sql(b, all, "1 = 1");
  expect_yield_matches_sql(b, yield_json(b, "--station A"), "station = 'A'");
  expect_yield_matches_sql(b, yield_json(b, "--since 2026-12-12T09:00:00Z"), "started_utc >= '2026-12-12T09:00:00Z'");
  expect_yield_matches_sql(b, yield_json(b, "--model lsm9ds1 --lot L2"), "model = 'lsm9ds1' AND lot = 'L2'");
  // A station's entry is that station's yield.
  const json a = yield_json(b, "--station A");
  for (const auto& e : all.at("per_station")) {
    if (e.at("station") != "A") continue;
    for (const char* k : {"tested", "tests", "passed", "failed", "error", "fpy", "lpy"}) EXPECT_EQ(e.at(k), a.at(k)) << k;
  }
}

TEST_P(QualityCommands, FirstAttemptIsByStartTimeNotByStoredAttemptNumber) {
  Backend b(GetParam());
  fill(b.sql());
  // SN0003's two attempts in the same second: id order says FAIL first, PASS last.
  const json j = yield_json(b, "--since 2026-12-14T00:00:00Z");
  EXPECT_EQ(j.at("tests"), 2);
  EXPECT_EQ(j.at("tested"), 1);
  EXPECT_EQ(j.at("first_pass"), 0);
  EXPECT_EQ(j.at("last_pass"), 1);
  // Ordering by the stored attempt numbers (swapped on the late uploads) gives another FPY here.
  const long long by_attempt = b.number(
      "SELECT COUNT(*) FROM dut_tests d WHERE outcome = 'PASS' AND attempt = (SELECT MIN(attempt) FROM dut_tests e "
      "WHERE e.serial = d.serial)");
  EXPECT_NE(yield_json(b, "").at("first_pass").get<long long>(), by_attempt);
}

TEST_P(QualityCommands, YieldTableOnATerminal) {
  Backend b(GetParam());
  fill(b.sql());
  const Cli r = tumblerig("yield --db " + PgCluster::q(b.locator()) + " --station B");
  ASSERT_EQ(r.code, 0) << r.out;
  const json j = yield_json(b, "--station B");
  EXPECT_NE(r.out.find("Yield (station B)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Failing checks"), std::string::npos);
  EXPECT_NE(r.out.find("Per socket"), std::string::npos);
  char fpy[32];
  std::snprintf(fpy, sizeof fpy, "%.1f %%", 100 * j.at("fpy").get<double>());
  EXPECT_NE(r.out.find(fpy), std::string::npos) << fpy << "\n" << r.out;
}

TEST_P(QualityCommands, SpcAgreesWithTheValuesSqlSelects) {
  Backend b(GetParam());
  fill(b.sql());
  const Cli r = tumblerig("spc bias_x --segment Z --last 15 --json --db " + PgCluster::q(b.locator()));
  ASSERT_EQ(r.code, 0) << r.out;
  const json j = json::parse(r.out);
  const auto v = b.rows(
      "SELECT d.serial, m.value FROM measurements m JOIN dut_tests d ON d.id = m.dut_test_id WHERE m.check_name = "
      "'bias_x' AND m.segment = 'Z' AND m.value IS NOT NULL ORDER BY d.started_utc DESC, d.id DESC LIMIT 15");
  ASSERT_EQ(v.size(), 15u);
  ASSERT_EQ(j.at("n"), 15);
  ASSERT_EQ(j.at("points").size(), 15u);
  std::vector<double> x;
  for (size_t i = 0; i < 15; ++i) {  // oldest first
    const auto& want = v[14 - i];
    EXPECT_EQ(j["points"][i].at("serial"), want[0]);
    EXPECT_NEAR(j["points"][i].at("value").get<double>(), std::stod(want[1]), 1e-12);
    x.push_back(std::stod(want[1]));
  }
  double mean = 0, mr = 0;
  for (double e : x) mean += e / 15;
  for (size_t i = 1; i < 15; ++i) mr += std::fabs(x[i] - x[i - 1]) / 14;
  EXPECT_NEAR(j.at("mean").get<double>(), mean, 1e-12);
  EXPECT_NEAR(j.at("mr_bar").get<double>(), mr, 1e-12);
  EXPECT_NEAR(j.at("i_chart").at("ucl").get<double>(), mean + 2.66 * mr, 1e-12);
  EXPECT_NEAR(j.at("cp").get<double>(), 0.2 / (6 * mr / 1.128), 1e-9);
  EXPECT_EQ(j.at("cpk_side"), "both");
  EXPECT_EQ(j.at("limits").at("low"), -0.1);
  EXPECT_EQ(j.at("limits").at("high"), 0.1);
}

TEST_P(QualityCommands, SpcFlagsTheOutlierAndLeavesOutValuesThatWereNotComputable) {
  Backend b(GetParam());
  fill(b.sql());
  const Cli r = tumblerig("spc scale_z --last 1000 --json --db " + PgCluster::q(b.locator()));
  ASSERT_EQ(r.code, 0) << r.out;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("segment"), "all");  // the one segment scale_z has
  EXPECT_EQ(j.at("n").get<long long>(), b.number("SELECT COUNT(*) FROM dut_tests"));
  ASSERT_EQ(j.at("rule1").size(), 1u) << j.at("rule1").dump();
  EXPECT_EQ(j["rule1"][0].at("serial"), Line::kOutlierSerial);
  EXPECT_EQ(j["rule1"][0].at("side"), "above");
  // noise_density: one-sided "<=" limit, and every 11th run's value was not computable.
  const Cli n = tumblerig("spc noise_density --last 1000 --json --db " + PgCluster::q(b.locator()));
  ASSERT_EQ(n.code, 0) << n.out;
  const json k = json::parse(n.out);
  EXPECT_TRUE(k.at("cp").is_null());
  EXPECT_FALSE(k.at("cpk").is_null());
  EXPECT_EQ(k.at("cpk_side"), "upper");
  const long long nulls = b.number("SELECT COUNT(*) FROM measurements WHERE check_name = 'noise_density' AND value IS NULL");
  EXPECT_GT(nulls, 0);
  EXPECT_EQ(k.at("null_values").get<long long>(), nulls);
  EXPECT_EQ(k.at("n").get<long long>() + nulls, b.number("SELECT COUNT(*) FROM dut_tests"));
}

TEST_P(QualityCommands, ClearExitTwoErrors) {
  Backend b(GetParam());
  const std::string db = " --db " + PgCluster::q(b.locator());
  // An empty store.
  Cli r = tumblerig("yield" + db, true);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("holds no DUT tests"), std::string::npos) << r.out;
  r = tumblerig("spc bias_x" + db, true);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("holds no DUT tests"), std::string::npos) << r.out;
  fill(b.sql());
  r = tumblerig("spc bias_y" + db, true);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("unknown check 'bias_y'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bias_x, noise_density, scale_z"), std::string::npos) << r.out;
  r = tumblerig("spc bias_x" + db, true);  // measured on Z and Y
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("measured on segments Y, Z: choose one with --segment"), std::string::npos) << r.out;
  r = tumblerig("spc bias_x --segment X" + db, true);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("no segment 'X'; its segments: Y, Z"), std::string::npos) << r.out;
  r = tumblerig("yield --since yesterday" + db, true);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--since 'yesterday'"), std::string::npos) << r.out;
  r = tumblerig("spc bias_x --segment Z --since 2026-02-30" + db, true);
  EXPECT_EQ(r.code, 2) << r.out;
  r = tumblerig("yield --station NOPE" + db, true);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("match station NOPE"), std::string::npos) << r.out;
  r = tumblerig("spc bias_x --segment Z --last 1" + db, true);
  EXPECT_EQ(r.code, 2) << r.out;
}

INSTANTIATE_TEST_SUITE_P(Backends, QualityCommands, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "PostgreSQL" : "SQLite"; });

TEST(QualityCommandsSqlite, AMissingStoreFileIsExitTwoAndIsNotCreated) {
  const fs::path p = fs::temp_directory_path() / ("tumblerig-no-such-" + std::to_string(::getpid()) + ".db");
  const Cli r = tumblerig("yield --db " + PgCluster::q(p.string()), true);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("no results store"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(p));
}
