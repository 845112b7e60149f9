// The results store through the command line, as a station calls it (issue 11 items 3 and 4): rows
// written after the report, the retest policy (attempts 1, 2, 3; a pass refused without --retest;
// max_attempts), and store-and-forward (an unreachable store queues the run, `db sync` uploads it
// once). Counts are checked with the sqlite3 command-line tool, not the tool's own queries.
#include <gtest/gtest.h>

#include "e2e_support.hpp"

namespace fs = std::filesystem;
using e2e::q;
using nlohmann::json;

namespace {

const std::string kRecipe = e2e::fixture("recipes/eol_8dut.json");

std::string serials(const std::string& prefix) {
  std::string s;
  for (int i = 1; i <= 8; ++i) s += " --serial dut" + std::to_string(i) + "=" + prefix + std::to_string(i);
  return s;
}

long long sql_count(const fs::path& db, const std::string& query) {
  // In double quotes: the queries hold single-quoted SQL strings (and no '"', '$' or '`').
  const auto r = e2e::run_shell("sqlite3 " + q(db.string()) + " \"" + query + "\"", true);
  return r.code == 0 ? std::stoll(r.out) : -1;
}

// Measurements and stops as the run's own documents hold them: what the store must end up with.
std::pair<long long, long long> expected_rows(const fs::path& run) {
  const json rep = e2e::read_json(run / "report.json");
  long long m = 0, s = 0;
  for (const auto& f : rep.at("dut_records")) m += e2e::read_json(run / f.get<std::string>()).at("checks").size();
  for (const auto& d : rep.at("devices"))
    for (const auto& seg : d.at("segments"))
      for (const auto& st : seg.at("stops")) s += st.at("g_norm_mps2").is_number();
  return {m, s};
}

}  // namespace

TEST(ResultsStore, ARunsRowsAreWrittenOnceAfterItsReport) {
  const auto dir = e2e::fresh_dir("store_written");
  const fs::path db = dir / "line.db";
  const auto r = e2e::run_cli("run -q " + q(kRecipe) + " --out " + q((dir / "r1").string()) + " --db " +
                              q(db.string()) + serials("SN-A") + " </dev/null");
  ASSERT_EQ(r.code, 0) << r.out;
  const json rep = e2e::read_json(dir / "r1" / "report.json");
  EXPECT_EQ(rep.at("store").at("status"), "written");
  EXPECT_EQ(rep.at("store").at("dut_tests"), 8);
  EXPECT_FALSE(fs::exists(dir / "r1" / "store.pending"));
  const auto [m, s] = expected_rows(dir / "r1");
  EXPECT_GT(m, 8);
  EXPECT_EQ(sql_count(db, "SELECT COUNT(*) FROM runs"), 1);
  EXPECT_EQ(sql_count(db, "SELECT COUNT(*) FROM dut_tests WHERE attempt = 1 AND outcome = 'PASS'"), 8);
  EXPECT_EQ(sql_count(db, "SELECT COUNT(*) FROM measurements"), m);
  EXPECT_EQ(sql_count(db, "SELECT COUNT(*) FROM stops"), s);
  // db sync of a run already in the store (queued by hand) inserts nothing and clears the marker.
  std::ofstream(dir / "r1" / "store.pending") << "{}\n";
  const auto sync = e2e::run_cli("db sync " + q(dir.string()) + " --db " + q(db.string()));
  ASSERT_EQ(sync.code, 0) << sync.out;
  EXPECT_NE(sync.out.find("1 run uploaded"), std::string::npos) << sync.out;
  EXPECT_NE(sync.out.find("(0 runs, 0 DUT tests, 0 measurements, 0 stops inserted)"), std::string::npos) << sync.out;
  EXPECT_FALSE(fs::exists(dir / "r1" / "store.pending"));
  EXPECT_EQ(sql_count(db, "SELECT COUNT(*) FROM dut_tests"), 8);
}

TEST(ResultsStore, LabRunsStoreNothingAndSaySo) {
  const auto dir = e2e::fresh_dir("store_lab");
  const fs::path db = dir / "line.db";
  const auto r = e2e::run_cli("run -q --no-serials " + q(kRecipe) + " --out " + q((dir / "r").string()) + " --db " +
                              q(db.string()) + " </dev/null");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(e2e::read_json(dir / "r" / "report.json").at("store").at("status"), "not stored");
  EXPECT_FALSE(fs::exists(db));  // never even opened
}

TEST(RetestPolicy, AttemptsCountUpARetestNeedsTheFlagAndMaxAttemptsRefuses) {
  const auto dir = e2e::fresh_dir("retest");
  const fs::path db = dir / "line.db";
  const auto run = [&](const std::string& name, const std::string& flags) {
    return e2e::run_cli("run -q " + q(kRecipe) + " --out " + q((dir / name).string()) + " --db " + q(db.string()) +
                        serials("SN-R") + flags + " </dev/null");
  };
  ASSERT_EQ(run("a1", "").code, 0);
  const auto refused = run("a2", "");
  EXPECT_EQ(refused.code, 2) << refused.out;
  EXPECT_NE(refused.out.find("serial SN-R1 (socket dut1) already passed (1 earlier test): pass --retest"),
            std::string::npos) << refused.out;
  EXPECT_NE(refused.out.find("nothing was moved"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "a2"));  // no run folder: nothing moved, nothing written
  ASSERT_EQ(run("a2", " --retest").code, 0);
  ASSERT_EQ(run("a3", " --retest").code, 0);
  for (int a = 1; a <= 3; ++a) {
    EXPECT_EQ(sql_count(db, "SELECT COUNT(*) FROM dut_tests WHERE serial = 'SN-R5' AND attempt = " + std::to_string(a)), 1);
    const json rep = e2e::read_json(dir / ("a" + std::to_string(a)) / "report.json");
    const json rec = e2e::read_json(dir / ("a" + std::to_string(a)) / rep.at("dut_records")[0].get<std::string>());
    EXPECT_EQ(rec.at("attempt"), a);
    EXPECT_FALSE(rec.contains("attempt_confirmed"));
  }
  const auto at_max = run("a4", " --retest");
  EXPECT_EQ(at_max.code, 2) << at_max.out;
  EXPECT_NE(at_max.out.find("was tested 3 times already: the recipe's retest.max_attempts is 3"), std::string::npos)
      << at_max.out;
  EXPECT_FALSE(fs::exists(dir / "a4"));
  EXPECT_EQ(sql_count(db, "SELECT COUNT(*) FROM dut_tests"), 24);
}

// A station stopped after the upload committed and before it removed the marker: the run is queued
// and stored at once. Its test counts once for the next attempt number, not twice.
TEST(RetestPolicy, ATestThatIsQueuedAndStoredAtOnceCountsOnce) {
  const auto dir = e2e::fresh_dir("retest_crash");
  const fs::path db = dir / "line.db";
  const auto run = [&](const std::string& name) {
    return e2e::run_cli("run -q " + q(kRecipe) + " --out " + q((dir / name).string()) + " --db " + q(db.string()) +
                        serials("SN-C") + " --retest </dev/null");
  };
  ASSERT_EQ(run("b1").code, 0);
  ASSERT_EQ(sql_count(db, "SELECT COUNT(*) FROM dut_tests WHERE serial = 'SN-C1'"), 1);
  std::ofstream(dir / "b1" / "store.pending") << "{}\n";  // what the stop between commit and removal leaves
  const auto r = run("b2");
  ASSERT_EQ(r.code, 0) << r.out;
  const json rep = e2e::read_json(dir / "b2" / "report.json");
  for (const auto& f : rep.at("dut_records")) {
    const json rec = e2e::read_json(dir / "b2" / f.get<std::string>());
    EXPECT_EQ(rec.at("attempt"), 2) << f;
  }
  EXPECT_EQ(sql_count(db, "SELECT COUNT(*) FROM dut_tests WHERE serial = 'SN-C1' AND attempt = 2"), 1);
  // db sync then clears b1's marker and inserts nothing.
  const auto sync = e2e::run_cli("db sync " + q(dir.string()) + " --db " + q(db.string()));
  ASSERT_EQ(sync.code, 0) << sync.out;
  EXPECT_NE(sync.out.find("(0 runs, 0 DUT tests, 0 measurements, 0 stops inserted)"), std::string::npos) << sync.out;
  EXPECT_FALSE(fs::exists(dir / "b1" / "store.pending"));
}

// yield, spc and db sync find a station's store through its rig config, as run does.
TEST(ResultsStore, YieldSpcAndDbSyncUseTheRigConfigsStore) {
  const auto dir = e2e::fresh_dir("store_rig");
  const fs::path db = dir / "station.db";
  json rig = e2e::read_json(e2e::fixture("rigs/paper_sim.json"));
  rig.erase("$schema");
  rig["station"] = "st-rig";
  rig["store"] = {{"db", db.string()}};
  const fs::path rig_file = dir / "rig.json";
  std::ofstream(rig_file) << rig.dump(2);
  const std::string recipe = e2e::fixture("recipes/paper_procedure.json");
  auto r = e2e::run_cli("run -q " + q(recipe) + " --rig " + q(rig_file.string()) + " --out " +
                        q((dir / "r1").string()) + " --serial mpu=SN-RIGCFG-M1 --serial lsm=SN-RIGCFG-L1 </dev/null");
  ASSERT_EQ(r.code, 0) << r.out;
  ASSERT_EQ(sql_count(db, "SELECT COUNT(*) FROM dut_tests"), 2);
  r = e2e::run_cli("yield --json --rig " + q(rig_file.string()), true);
  ASSERT_EQ(r.code, 0) << r.out;
  const json y = json::parse(r.out);
  EXPECT_EQ(y.at("tests"), 2);
  EXPECT_EQ(y.at("tested"), 2);
  EXPECT_EQ(y.at("per_station").size(), 1u);
  EXPECT_NE(y.at("per_station").dump().find("st-rig"), std::string::npos) << y.dump();
  r = e2e::run_cli("spc bias_x --json --rig " + q(rig_file.string()), true);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(json::parse(r.out).at("n"), 2);
  // --db still wins over the rig config: an empty folder's store does not exist.
  r = e2e::run_cli("yield --rig " + q(rig_file.string()) + " --db " + q((dir / "none.db").string()));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("no results store at " + (dir / "none.db").string()), std::string::npos) << r.out;
  // A rig config that cannot be read is exit 2 naming it.
  r = e2e::run_cli("spc bias_x --rig " + q((dir / "missing.json").string()));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("missing.json"), std::string::npos) << r.out;
  // db sync: a queued run goes into the rig config's store.
  std::ofstream(dir / "r1" / "store.pending") << "{}\n";
  r = e2e::run_cli("db sync " + q(dir.string()) + " --rig " + q(rig_file.string()));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("into " + db.string()), std::string::npos) << r.out;
}

TEST(StoreAndForward, AnUnreachableStoreQueuesTheRunAndDbSyncUploadsItOnce) {
  const auto dir = e2e::fresh_dir("store_forward");
  const std::string down = (dir / "no-such-folder" / "line.db").string();  // cannot be opened
  const fs::path db = dir / "line.db";
  fs::create_directories(dir / "runs");
  for (const std::string name : {"q1", "q2"}) {
    const auto r = e2e::run_cli("run -q " + q(kRecipe) + " --out " + q((dir / "runs" / name).string()) + " --db " +
                                q(down) + serials("SN-" + name + "-") + " </dev/null");
    ASSERT_EQ(r.code, 0) << r.out;  // the verdicts stand: PASS
    EXPECT_NE(r.out.find("store: QUEUED"), std::string::npos) << r.out;
    const json rep = e2e::read_json(dir / "runs" / name / "report.json");
    EXPECT_EQ(rep.at("outcome"), "PASS");
    EXPECT_EQ(rep.at("store").at("status"), "queued");
    EXPECT_NE(rep.at("store").at("error").get<std::string>().find("cannot open"), std::string::npos);
    EXPECT_TRUE(fs::exists(dir / "runs" / name / "store.pending"));
    const json rec = e2e::read_json(dir / "runs" / name / rep.at("dut_records")[0].get<std::string>());
    EXPECT_EQ(rec.at("attempt_confirmed"), false);  // the store was not asked
  }
  // A queued PASS still blocks its serial, even before it is uploaded.
  const auto again = e2e::run_cli("run -q " + q(kRecipe) + " --out " + q((dir / "runs" / "q3").string()) +
                                  " --db " + q(down) + serials("SN-q1-") + " </dev/null");
  EXPECT_EQ(again.code, 2) << again.out;

  const auto sync = e2e::run_cli("db sync " + q((dir / "runs").string()) + " --db " + q(db.string()));
  ASSERT_EQ(sync.code, 0) << sync.out;
  EXPECT_NE(sync.out.find("2 runs uploaded"), std::string::npos) << sync.out;
  const auto [m1, s1] = expected_rows(dir / "runs" / "q1");
  const auto [m2, s2] = expected_rows(dir / "runs" / "q2");
  EXPECT_EQ(sql_count(db, "SELECT COUNT(*) FROM runs"), 2);
  EXPECT_EQ(sql_count(db, "SELECT COUNT(*) FROM dut_tests"), 16);
  EXPECT_EQ(sql_count(db, "SELECT COUNT(*) FROM measurements"), m1 + m2);
  EXPECT_EQ(sql_count(db, "SELECT COUNT(*) FROM stops"), s1 + s2);
  EXPECT_FALSE(fs::exists(dir / "runs" / "q1" / "store.pending"));
  const auto twice = e2e::run_cli("db sync " + q((dir / "runs").string()) + " --db " + q(db.string()));
  ASSERT_EQ(twice.code, 0) << twice.out;
  EXPECT_NE(twice.out.find("0 runs uploaded"), std::string::npos) << twice.out;
  EXPECT_EQ(sql_count(db, "SELECT COUNT(*) FROM dut_tests"), 16);
}
