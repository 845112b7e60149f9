// Run folders as a production line relies on them (README "Run folders", "Signals"): one run's
// outputs per folder, nothing of an earlier run overwritten or followed, and a report.json only for
// the capture beside it. Each test names the issue-10 defect it guards against.
#include <gtest/gtest.h>

#include <csignal>
#include <regex>
#include <set>

#include "e2e_support.hpp"

namespace fs = std::filesystem;
using e2e::q;

namespace {

std::string paper() { return e2e::fixture("recipes/paper_procedure.json"); }

// The paper recipe with fewer samples per stop: many runs in a test, or a long one to interrupt.
std::string recipe_with_samples(const fs::path& dir, int samples) {
  auto j = e2e::read_json(paper());
  j["capture"]["samples"] = samples;
  const auto p = dir / ("samples" + std::to_string(samples) + ".json");
  std::ofstream(p) << j.dump(2);
  return p.string();
}

size_t data_rows(const fs::path& capture) { return e2e::count_lines(capture) - 1; }

}  // namespace

// Defect 1: two runs started in the same second with the default --out shared a folder (the
// folder was checked, then created non-exclusively; both wrote report.json.tmp). Eight runs start
// at once, three times over: eight folders each time, each with its own whole capture and a report
// that names it, and every process names its own report.
TEST(RunFolder, Defect1_RunsStartedInTheSameSecondNeverShareAFolder) {
  const auto dir = e2e::fresh_dir("folder-same-second");
  const std::string recipe = recipe_with_samples(dir, 20);
  const size_t rows_per_run = 48u * 2u * 20u;
  std::set<std::string> reports;
  for (int round = 0; round < 3; ++round) {
    std::vector<pid_t> pids;
    for (int k = 0; k < 8; ++k) {
      e2e::Spawn s;
      s.args = {"run", "--no-serials", recipe, "-q"};
      s.cwd = dir.string();
      s.out_file = (dir / ("out-" + std::to_string(round) + "-" + std::to_string(k) + ".txt")).string();
      pids.push_back(e2e::spawn(s));
    }
    for (size_t k = 0; k < pids.size(); ++k) {
      const int st = e2e::wait_status(pids[k]);
      ASSERT_TRUE(WIFEXITED(st)) << st;
      const std::string out = e2e::slurp(dir / ("out-" + std::to_string(round) + "-" + std::to_string(k) + ".txt"));
      EXPECT_EQ(WEXITSTATUS(st), 0) << out;
      std::smatch m;
      ASSERT_TRUE(std::regex_search(out, m, std::regex("outcome PASS.*report: (\\S+)"))) << out;
      EXPECT_TRUE(reports.insert(m[1]).second) << "two runs printed the same report " << m[1];
    }
  }
  size_t folders = 0;
  for (const auto& e : fs::directory_iterator(dir / "runs")) {
    ++folders;
    EXPECT_EQ(e2e::folder_invariants(e.path()), "") << e.path();
    EXPECT_EQ(data_rows(e.path() / "capture.csv"), rows_per_run) << e.path() << ": rows of more than one run";
    EXPECT_EQ(e2e::read_json(e.path() / "report.json")["outcome"], "PASS") << e.path();
  }
  EXPECT_EQ(folders, 24u);
}

// Defect 3: --out on a folder holding an earlier run overwrote its capture.csv without a word. Now
// it is invalid input (exit 2, nothing moved, the earlier files untouched); --overwrite moves the
// earlier outputs into DIR/earlier-1/ first.
TEST(RunFolder, Defect3_AnEarlierRunsOutputsAreRefusedOrMovedAsideNeverOverwritten) {
  const auto dir = e2e::fresh_dir("folder-earlier");
  const std::string recipe = recipe_with_samples(dir, 20);
  const std::string out = (dir / "out").string();
  ASSERT_EQ(e2e::run_cli("run -q --no-serials " + q(recipe) + " --out " + q(out)).code, 0);
  const std::string capture_before = e2e::slurp(dir / "out" / "capture.csv");
  const std::string report_before = e2e::slurp(dir / "out" / "report.json");
  // A second rig, so that the second run's capture differs from the first's.
  auto rig = e2e::read_json(e2e::fixture("rigs/paper_sim.json"));
  rig["seed"] = 77;
  std::ofstream(dir / "rig2.json") << rig.dump(2);
  const auto again = e2e::run_cli("run -q --no-serials " + q(recipe) + " --rig " + q((dir / "rig2.json").string()) + " --out " + q(out));
  EXPECT_EQ(again.code, 2) << again.out;
  EXPECT_NE(again.out.find("holds an earlier run's report.json; use --overwrite"), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("nothing was moved"), std::string::npos) << again.out;
  EXPECT_TRUE(e2e::slurp(dir / "out" / "capture.csv") == capture_before);
  EXPECT_TRUE(e2e::slurp(dir / "out" / "report.json") == report_before);

  const auto over = e2e::run_cli("run -q --no-serials " + q(recipe) + " --rig " + q((dir / "rig2.json").string()) + " --out " +
                                 q(out) + " --overwrite");
  EXPECT_EQ(over.code, 0) << over.out;
  EXPECT_TRUE(e2e::slurp(dir / "out" / "earlier" / "capture.csv") == capture_before);
  EXPECT_TRUE(e2e::slurp(dir / "out" / "earlier" / "report.json") == report_before);
  EXPECT_TRUE(e2e::slurp(dir / "out" / "capture.csv") != capture_before) << "the second run's capture is the first's";
  EXPECT_EQ(e2e::folder_invariants(dir / "out"), "");
  EXPECT_EQ(e2e::folder_invariants(dir / "out" / "earlier"), "");
  // A third run moves the second's outputs to the next free name.
  ASSERT_EQ(e2e::run_cli("run -q --no-serials " + q(recipe) + " --out " + q(out) + " --overwrite").code, 0);
  EXPECT_TRUE(fs::exists(dir / "out" / "earlier-2" / "capture.csv"));
  EXPECT_TRUE(e2e::slurp(dir / "out" / "earlier" / "capture.csv") == capture_before);
}

// Defect 4: a capture.csv that was a symlink was followed and its target overwritten. Now the run
// refuses it (exit 2); with --overwrite the link itself is moved aside; the target is never touched.
TEST(RunFolder, Defect4_ACaptureSymlinkIsNeverFollowed) {
  const auto dir = e2e::fresh_dir("folder-symlink");
  const std::string recipe = recipe_with_samples(dir, 20);
  const auto target = dir / "precious.txt";
  std::ofstream(target) << "not a capture\n";
  fs::create_directories(dir / "out");
  fs::create_symlink(target, dir / "out" / "capture.csv");
  const auto r = e2e::run_cli("run -q --no-serials " + q(recipe) + " --out " + q((dir / "out").string()));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("capture.csv is a symlink; it is not followed"), std::string::npos) << r.out;
  EXPECT_EQ(e2e::slurp(target), "not a capture\n");
  const auto o = e2e::run_cli("run -q --no-serials " + q(recipe) + " --out " + q((dir / "out").string()) + " --overwrite");
  EXPECT_EQ(o.code, 0) << o.out;
  EXPECT_EQ(e2e::slurp(target), "not a capture\n");
  EXPECT_TRUE(fs::is_symlink(dir / "out" / "earlier" / "capture.csv"));
  EXPECT_FALSE(fs::is_symlink(dir / "out" / "capture.csv"));
  EXPECT_EQ(e2e::folder_invariants(dir / "out"), "");
}

// Defect 4, the writer itself: even when a symlink appears after the folder was checked (a race),
// the capture is created O_EXCL | O_NOFOLLOW and the link's target is not written.
TEST(RunFolder, Defect4_TheCaptureWriterNeitherFollowsNorReplaces) {
  const auto dir = e2e::fresh_dir("writer-symlink");
  std::ofstream(dir / "target.txt") << "keep\n";
  fs::create_symlink(dir / "target.txt", dir / "capture.csv");
  EXPECT_THROW(tr::sequencer::CaptureWriter((dir / "capture.csv").string()), std::runtime_error);
  EXPECT_EQ(e2e::slurp(dir / "target.txt"), "keep\n");
  std::ofstream(dir / "other.csv") << "someone else's\n";
  EXPECT_THROW(tr::sequencer::CaptureWriter((dir / "other.csv").string()), std::runtime_error);
  EXPECT_EQ(e2e::slurp(dir / "other.csv"), "someone else's\n");
}

namespace {

// A long run (20000 samples per stop), signalled once its first stop is in the capture.
nlohmann::json signal_mid_run(const fs::path& dir, int sig, int* code) {
  const std::string recipe = recipe_with_samples(dir, 20000);
  e2e::Spawn s;
  s.args = {"run", "--no-serials", "-q", recipe, "--out", (dir / "out").string()};
  const pid_t pid = e2e::spawn(s);
  const auto capture = dir / "out" / "capture.csv";
  for (int i = 0; i < 6000 && (!fs::exists(capture) || e2e::count_lines(capture) < 2); ++i) usleep(10'000);
  kill(pid, sig);
  const int st = e2e::wait_status(pid);
  *code = WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
  return fs::exists(dir / "out" / "report.json") ? e2e::read_json(dir / "out" / "report.json") : nlohmann::json();
}

}  // namespace

// Defect 9: SIGHUP (a closed terminal) killed the process without a report and with the motor
// energised. It now takes SIGINT's path: ABORTED, exit 130, motor disabled, whole stops kept.
TEST(RunFolder, Defect9_SighupAbortsWithAReportAndTheMotorOff) {
  const auto dir = e2e::fresh_dir("sighup");
  int code = 0;
  const auto rep = signal_mid_run(dir, SIGHUP, &code);
  EXPECT_EQ(code, 130);
  ASSERT_FALSE(rep.is_null()) << "no report.json";
  EXPECT_EQ(rep["outcome"], "ABORTED");
  EXPECT_EQ(rep["motion"]["table"]["enabled_at_end"], false);
  const size_t rows = data_rows(dir / "out" / "capture.csv");
  EXPECT_GT(rows, 0u);
  EXPECT_EQ(rows % 40000u, 0u) << rows;
  EXPECT_EQ(e2e::folder_invariants(dir / "out"), "");
}

// Defect 9: `tumblerig run … | head -1` killed the process by SIGPIPE at its next log line. Now the
// write fails harmlessly, the run ends ABORTED (exit 130) with its files, the motor off.
TEST(RunFolder, Defect9_AClosedStdoutPipeAbortsWithAReportAndTheMotorOff) {
  const auto dir = e2e::fresh_dir("sigpipe");
  const std::string recipe = recipe_with_samples(dir, 2000);
  const std::string launcher = TUMBLERIG_LAUNCHER;
  const auto r = e2e::run_shell("bash -c " + q(std::string("set -o pipefail; ") + (launcher.empty() ? "" : launcher + " ") +
                                              TUMBLERIG_BINARY + " run --no-serials " + recipe + " --out " + (dir / "out").string() +
                                              " 2>/dev/null | head -1 >/dev/null; echo rc=${PIPESTATUS[0]}"));
  EXPECT_NE(r.out.find("rc=130"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(dir / "out" / "report.json")) << r.out;
  const auto rep = e2e::read_json(dir / "out" / "report.json");
  EXPECT_EQ(rep["outcome"], "ABORTED");
  EXPECT_EQ(rep["motion"]["table"]["enabled_at_end"], false);
  EXPECT_EQ(e2e::folder_invariants(dir / "out"), "");
}
