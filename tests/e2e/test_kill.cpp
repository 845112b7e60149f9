// The kill test (README "Kill test"): `tumblerig run` killed with SIGKILL at 50 moments spread over
// homing, mid-move, mid-capture (between samples, and mid-write of capture.csv) and mid-report, and
// runs on a full disk; after each, the run folder must hold what README "Run folders" promises
// (e2e::folder_invariants): no report, or a whole one that names the capture beside it; a capture
// of whole rows, its cut last row (no '\n') ignored by analyze.
// The simulated rig runs far faster than real time, so the moment is chosen through the crash
// seam (hal/crash_point.hpp): TUMBLERIG_CRASH_AT=PHASE:N kills the process at the N-th crash point
// of PHASE, N drawn from a seeded generator over the points a whole run passes (counted first).
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <map>
#include <random>
#include <regex>

#include "e2e_support.hpp"

namespace fs = std::filesystem;
using e2e::q;

namespace {

std::string small_recipe(const fs::path& dir) {
  auto j = e2e::read_json(e2e::fixture("recipes/paper_procedure.json"));
  j["capture"]["samples"] = 200;  // 48 stops x 2 DUTs x 200 rows: ~1 MB, 16 KiB write pieces
  const auto p = dir / "kill.json";
  std::ofstream(p) << j.dump(2);
  return p.string();
}

// The crash points a whole run passes, per phase.
std::map<std::string, long long> count_points(const fs::path& dir, const std::string& recipe) {
  e2e::Spawn s;
  s.args = {"run", "--no-serials", "-q", recipe, "--out", (dir / "count").string()};
  s.env = {"TUMBLERIG_CRASH_COUNTS=1"};
  s.out_file = (dir / "count.txt").string();
  const int st = e2e::wait_status(e2e::spawn(s));
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << e2e::slurp(s.out_file);
  std::map<std::string, long long> n;
  const std::string out = e2e::slurp(s.out_file);
  const std::regex kv("(\\w+)=(\\d+)");
  const auto line = out.substr(out.find("crash points:"));
  for (std::sregex_iterator it(line.begin(), line.end(), kv), end; it != end; ++it) n[(*it)[1]] = std::stoll((*it)[2]);
  return n;
}

}  // namespace

TEST(Kill, FiftySigkillsOverHomingMoveCaptureAndReportLeaveAConsistentFolder) {
  const auto dir = e2e::fresh_dir("kill");
  const std::string recipe = small_recipe(dir);
  const auto points = count_points(dir, recipe);
  const std::array<std::string, 5> phases = {"homing", "move", "capture", "capture_write", "report"};
  for (const auto& p : phases) ASSERT_GT(points.count(p) ? points.at(p) : 0, 0) << "no crash point in phase " << p;

  std::mt19937_64 rng(10);
  std::map<std::string, int> killed, cut_rows, reports_left;
  for (int i = 0; i < 50; ++i) {
    const std::string& phase = phases[i % phases.size()];
    const long long n = std::uniform_int_distribution<long long>(1, points.at(phase))(rng);
    const auto out = dir / ("k" + std::to_string(i));
    e2e::Spawn s;
    s.args = {"run", "--no-serials", "-q", recipe, "--out", out.string()};
    s.env = {"TUMBLERIG_CRASH_AT=" + phase + ":" + std::to_string(n)};
    s.out_file = (dir / ("k" + std::to_string(i) + ".txt")).string();
    const int st = e2e::wait_status(e2e::spawn(s));
    const std::string what = phase + ":" + std::to_string(n);
    ASSERT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL) << what << " was not killed: " << e2e::slurp(s.out_file);
    ++killed[phase];
    bool cut = false;
    EXPECT_EQ(e2e::folder_invariants(out, &cut), "") << what;
    cut_rows[phase] += cut;
    reports_left[phase] += fs::exists(out / "report.json");
    if (phase != "report") EXPECT_FALSE(fs::exists(out / "report.json")) << what << ": a report before the run ended";
    // What the kill left re-analyses: a cut row is ignored, a short stop judged as incomplete
    // (ERROR, 3); a capture killed while its report was written is whole and PASSes as the run would.
    if (fs::exists(out / "capture.csv") && e2e::count_lines(out / "capture.csv") >= 1) {
      const auto a = e2e::run_cli("analyze " + q((out / "capture.csv").string()) + " --recipe " + q(recipe) +
                                  " --out " + q((out / "an").string()));
      EXPECT_EQ(a.code, phase == "report" ? 0 : 3) << what << "\n" << a.out;
    }
  }
  std::string summary = "kills per phase:";
  for (const auto& p : phases)
    summary += " " + p + "=" + std::to_string(killed[p]) + " (cut rows " + std::to_string(cut_rows[p]) + ", reports " +
               std::to_string(reports_left[p]) + ")";
  std::printf("%s\n", summary.c_str());
  RecordProperty("kills", summary);
  for (const auto& p : phases) EXPECT_EQ(killed[p], 10) << p;
  EXPECT_GT(cut_rows["capture_write"], 0) << "no kill cut a row: the cut-row path went untested";
}

namespace {

struct Sizes {
  long long capture = 0, report = 0;
};

Sizes whole_run_sizes(const fs::path& dir, const std::string& recipe) {
  const auto r = e2e::run_cli("run -q --no-serials " + q(recipe) + " --out " + q((dir / "sizes").string()));
  EXPECT_EQ(r.code, 0) << r.out;
  return {static_cast<long long>(fs::file_size(dir / "sizes" / "capture.csv")),
          static_cast<long long>(fs::file_size(dir / "sizes" / "report.json"))};
}

}  // namespace

// A full disk, as RLIMIT_FSIZE (no tmpfs mount is possible unprivileged; the limit makes the
// kernel fail the write with EFBIG exactly where a full disk fails it with ENOSPC). The capture
// fills the disk mid-run: the run is ERROR (3), the capture is cut back to whole stops and the
// report names it as it is.
TEST(Kill, AFullDiskDuringTheCaptureLeavesWholeRowsAndAMatchingReport) {
  const auto dir = e2e::fresh_dir("fulldisk-capture");
  const std::string recipe = small_recipe(dir);
  const auto sizes = whole_run_sizes(dir, recipe);
  e2e::Spawn s;
  s.args = {"run", "--no-serials", "-q", recipe, "--out", (dir / "out").string()};
  s.fsize_limit = sizes.capture / 2;
  s.out_file = (dir / "out.txt").string();
  const int st = e2e::wait_status(e2e::spawn(s));
  ASSERT_TRUE(WIFEXITED(st)) << e2e::slurp(s.out_file);
  EXPECT_EQ(WEXITSTATUS(st), 3) << e2e::slurp(s.out_file);
  bool cut = false;
  EXPECT_EQ(e2e::folder_invariants(dir / "out", &cut), "");
  EXPECT_FALSE(cut) << "a failed write must be undone to whole rows";
  ASSERT_TRUE(fs::exists(dir / "out" / "report.json")) << e2e::slurp(s.out_file);
  const auto rep = e2e::read_json(dir / "out" / "report.json");
  EXPECT_EQ(rep["outcome"], "ERROR");
  EXPECT_NE(rep.value("error", "").find("cannot write"), std::string::npos) << rep.value("error", "");
  EXPECT_LE(static_cast<long long>(fs::file_size(dir / "out" / "capture.csv")), sizes.capture / 2);
  // Whole stops: header + k x 200 rows per DUT.
  EXPECT_EQ((e2e::count_lines(dir / "out" / "capture.csv") - 1) % 200u, 0u);
}

// Defect 2 (full disk): the report write fails after a whole capture, into a folder that held an
// earlier PASS run. The earlier verdict must not stay beside the new capture: --overwrite moved it
// aside before anything moved, and the new run's report is nowhere in the folder (exit 3).
TEST(Kill, Defect2_AReportThatCannotBeWrittenLeavesNoStaleVerdict) {
  const auto dir = e2e::fresh_dir("fulldisk-report");
  // Few samples per stop: a capture smaller than its report, so a limit between the two lets the
  // capture through and stops the report.
  auto j = e2e::read_json(e2e::fixture("recipes/paper_procedure.json"));
  j["capture"]["samples"] = 5;
  std::ofstream(dir / "tiny.json") << j.dump(2);
  const std::string recipe = (dir / "tiny.json").string();
  const auto sizes = whole_run_sizes(dir, recipe);
  ASSERT_LT(sizes.capture, sizes.report) << "the recipe no longer makes a capture smaller than its report";
  const auto out = dir / "out";
  ASSERT_EQ(e2e::run_cli("run -q --no-serials " + q(recipe) + " --out " + q(out.string())).code, 0);
  e2e::Spawn s;
  s.args = {"run", "--no-serials", "-q", recipe, "--out", out.string(), "--overwrite"};
  s.fsize_limit = (sizes.capture + sizes.report) / 2;
  s.out_file = (dir / "out.txt").string();
  const int st = e2e::wait_status(e2e::spawn(s));
  ASSERT_TRUE(WIFEXITED(st)) << e2e::slurp(s.out_file);
  EXPECT_EQ(WEXITSTATUS(st), 3) << e2e::slurp(s.out_file);
  EXPECT_FALSE(fs::exists(out / "report.json")) << "a report.json beside the new capture";
  EXPECT_EQ(e2e::folder_invariants(out), "");
  EXPECT_EQ(e2e::read_json(out / "earlier" / "report.json")["outcome"], "PASS");
  EXPECT_EQ(e2e::folder_invariants(out / "earlier"), "");
  // The fallback in /tmp is refused by the same limit; the record then goes to stderr (cut there
  // too by the limit, so not checked here).
}

// Defect 2 (SIGKILL): a folder with an earlier PASS run, a new run with --overwrite killed
// mid-capture. Before, the earlier report.json (PASS) stayed beside the new, truncated capture.
TEST(Kill, Defect2_AKilledRunLeavesNoStaleVerdictBesideItsCapture) {
  const auto dir = e2e::fresh_dir("kill-stale");
  const std::string recipe = small_recipe(dir);
  const auto out = dir / "out";
  ASSERT_EQ(e2e::run_cli("run -q --no-serials " + q(recipe) + " --out " + q(out.string())).code, 0);
  e2e::Spawn s;
  s.args = {"run", "--no-serials", "-q", recipe, "--out", out.string(), "--overwrite"};
  s.env = {"TUMBLERIG_CRASH_AT=capture:1000"};
  const int st = e2e::wait_status(e2e::spawn(s));
  ASSERT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL);
  EXPECT_FALSE(fs::exists(out / "report.json")) << "a stale verdict beside the new capture";
  EXPECT_GT(e2e::count_lines(out / "capture.csv"), 1u);
  EXPECT_EQ(e2e::folder_invariants(out), "");
  EXPECT_EQ(e2e::read_json(out / "earlier" / "report.json")["outcome"], "PASS");
}

// The seam chooses the moment; this is the same check with the moment left to chance: ten
// SIGKILLs from outside at random wall-clock times within a run's duration (some may come after
// the run has ended: then the folder must be whole and PASS).
TEST(Kill, SigkillsFromOutsideAtRandomTimesLeaveAConsistentFolder) {
  const auto dir = e2e::fresh_dir("kill-outside");
  const std::string recipe = small_recipe(dir);
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(e2e::run_cli("run -q --no-serials " + q(recipe) + " --out " + q((dir / "timing").string())).code, 0);
  const auto run_us = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0).count();
  std::mt19937_64 rng(11);
  int killed = 0;
  for (int i = 0; i < 10; ++i) {
    const auto out = dir / ("k" + std::to_string(i));
    e2e::Spawn s;
    s.args = {"run", "--no-serials", "-q", recipe, "--out", out.string()};
    const pid_t pid = e2e::spawn(s);
    usleep(static_cast<useconds_t>(std::uniform_int_distribution<long long>(0, run_us)(rng)));
    kill(pid, SIGKILL);
    const int st = e2e::wait_status(pid);
    killed += WIFSIGNALED(st);
    EXPECT_EQ(e2e::folder_invariants(out), "") << "kill " << i;
    if (WIFEXITED(st)) EXPECT_EQ(e2e::read_json(out / "report.json")["outcome"], "PASS") << "kill " << i;
  }
  std::printf("%d of 10 kills came while the run was going\n", killed);
}
