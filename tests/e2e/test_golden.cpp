// Golden outputs: the command line's files and verdict lines for fixed runs on the simulated rig
// (seeded, virtual clock) are compared with recorded ones, so a refactor that changes a figure, a
// key, a row or a line shows up here. Only what legitimately varies between two runs of the same
// binary is normalised: the tool version and commit, wall-clock durations and times, log timestamps and paths that
// depend on where the tree or the output folder is.
//
// TUMBLERIG_UPDATE_GOLDEN=1 rewrites the golden files from the current binary (review the diff).
#include <gtest/gtest.h>

#include <cstdlib>
#include <regex>
#include <sstream>

#include "e2e_support.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kGolden = fs::path(TUMBLERIG_SOURCE_DIR) / "tests/e2e/golden";

e2e::CliResult tumblerig(const std::string& args) { return e2e::run_cli(args, /*stdout_only=*/true); }
using e2e::q;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

bool updating() {
  const char* u = std::getenv("TUMBLERIG_UPDATE_GOLDEN");
  return u && std::string(u) == "1";
}

// Replaces every occurrence of `from` in `s` by `to`.
std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  if (from.empty()) return s;
  for (size_t i = s.find(from); i != std::string::npos; i = s.find(from, i + to.size())) s.replace(i, from.size(), to);
  return s;
}

nlohmann::json normalise_report(nlohmann::json j) {
  j["tool"]["version"] = "<version>";
  j["tool"]["commit"] = "<commit>";
  j["timing"]["wall_s"] = "<wall>";
  for (const char* k : {"started_utc", "finished_utc"})
    if (j.contains(k)) j[k] = "<utc>";
  j["recipe_file"] = fs::path(j["recipe_file"].get<std::string>()).filename().string();
  if (j.contains("inputs"))  // a rig config's path depends on where the tree is; its hash does not
    j["inputs"]["rig_config"] = fs::path(j["inputs"]["rig_config"].get<std::string>()).filename().string();
  if (j["rig"]["kind"] == "recorded")  // the station of an analysis is the capture's path
    j["rig"]["station"] = fs::path(j["rig"]["station"].get<std::string>()).filename().string();
  return j;
}

std::string normalise_text(std::string s, const fs::path& out_dir) {
  s = replace_all(std::move(s), out_dir.string(), "<out>");
  s = replace_all(std::move(s), TUMBLERIG_SOURCE_DIR, "<src>");
  s = std::regex_replace(s, std::regex(R"(wall [0-9.]+ s)"), "wall <wall> s");
  s = std::regex_replace(s, std::regex(R"(time="[^"]*")"), "time=\"<wall>\"");
  s = std::regex_replace(s, std::regex(R"((^|\n)[0-9]{2}:[0-9]{2}:[0-9]{2}\.[0-9]{3} )"), "$1<time> ");
  return s;
}

// Compares (or, when updating, records) one output file of a run.
void expect_report(const fs::path& got, const std::string& golden_name) {
  ASSERT_TRUE(fs::exists(got)) << got;
  if (updating()) fs::copy_file(got, kGolden / golden_name, fs::copy_options::overwrite_existing);
  const auto want = normalise_report(e2e::read_json(kGolden / golden_name));
  const auto have = normalise_report(e2e::read_json(got));
  if (want != have) {
    // The first differences, as JSON Patch, say where without printing a quarter-megabyte report.
    const auto patch = nlohmann::json::diff(want, have);
    std::string shown;
    for (size_t i = 0; i < patch.size() && i < 12; ++i) shown += patch[i].dump() + "\n";
    ADD_FAILURE() << golden_name << ": " << patch.size() << " difference(s) from the golden report:\n" << shown;
  }
}

// The 9 MB capture is pinned by its SHA-256 and size, not committed: a capture differs from the
// golden one exactly when its digest does (re-record, then compare a capture of the previous commit
// with this one to see where).
std::string digest_of(const fs::path& p) {
  const auto r = e2e::run_shell("sha256sum " + q(p.string()), /*stdout_only=*/true);
  return r.out.substr(0, r.out.find(' ')) + " " + std::to_string(fs::file_size(p)) + "\n";
}

void expect_same_digest(const fs::path& got, const std::string& golden_name) {
  ASSERT_TRUE(fs::exists(got)) << got;
  const std::string have = digest_of(got);
  if (updating()) std::ofstream(kGolden / golden_name, std::ios::binary) << have;
  EXPECT_EQ(slurp(kGolden / golden_name), have) << golden_name << ": the capture differs from the golden one "
                                                << "(SHA-256 and size in bytes)";
}

void expect_text(const std::string& got, const fs::path& out_dir, const std::string& golden_name) {
  const std::string have = normalise_text(got, out_dir);
  if (updating()) std::ofstream(kGolden / golden_name, std::ios::binary) << have;
  const std::string want = normalise_text(slurp(kGolden / golden_name), out_dir);
  EXPECT_EQ(want, have) << golden_name;
}

}  // namespace

TEST(Golden, DefaultScreeningReportCaptureJunitAndVerdictLines) {
  const auto dir = e2e::fresh_dir("golden-default");
  const auto r = tumblerig("run --no-serials " + q(e2e::fixture("recipes/eol_8dut.json")) + " --out " + q(dir.string()) +
                           " --junit " + q((dir / "junit.xml").string()) + " -q");
  EXPECT_EQ(r.code, 0) << r.out;
  expect_report(dir / "report.json", "default_report.json");
  expect_same_digest(dir / "capture.csv", "default_capture.sha256");
  expect_text(slurp(dir / "junit.xml"), dir, "default_junit.xml");
  expect_text(r.out, dir, "default_stdout.txt");
}

// `analyze` of the default screening's own capture: the same analysis and judging as the run.
TEST(Golden, AnalyzeOfTheDefaultCapture) {
  const auto run_dir = e2e::fresh_dir("golden-analyze-run");
  ASSERT_EQ(tumblerig("run --no-serials " + q(e2e::fixture("recipes/eol_8dut.json")) + " --out " + q(run_dir.string()) + " -q").code, 0);
  expect_same_digest(run_dir / "capture.csv", "default_capture.sha256");
  const auto dir = e2e::fresh_dir("golden-analyze");
  const auto r = tumblerig("analyze " + q((run_dir / "capture.csv").string()) + " --recipe " +
                           q(e2e::fixture("recipes/eol_8dut.json")) + " --out " + q(dir.string()) + " --junit " +
                           q((dir / "junit.xml").string()) + " -q");
  EXPECT_EQ(r.code, 0) << r.out;
  expect_report(dir / "report.json", "analyze_report.json");
  expect_text(r.out, dir, "analyze_stdout.txt");
}

namespace {

// A run whose report and verdict lines are compared with golden/<name>_report.json and _stdout.txt.
void expect_golden_run(const std::string& name, const std::string& recipe, const std::string& rig,
                       const std::string& flags, int exit_code) {
  const auto dir = e2e::fresh_dir("golden-" + name);
  const auto r = tumblerig("run --no-serials " + q(recipe) + " --rig " + q(rig) + " " + flags + " --out " + q(dir.string()) + " -q");
  EXPECT_EQ(r.code, exit_code) << r.out;
  expect_report(dir / "report.json", name + "_report.json");
  expect_text(r.out, dir, name + "_stdout.txt");
}

}  // namespace

// The paper's two sensors on the flip-axis rig with --write-offsets: flip motion, offset registers.
TEST(Golden, PaperProcedureOnTheFlipRigWritingOffsets) {
  expect_golden_run("paper_flip", e2e::fixture("recipes/paper_procedure.json"), e2e::fixture("rigs/sim_flip.json"),
                    "--write-offsets", 0);
}

// An absent DUT and missed steps: a device ERROR, a judged DUT and a failed rig check.
TEST(Golden, AbsentDutAndMissedSteps) {
  expect_golden_run("faulty", e2e::fixture("recipes/paper_procedure.json"), (kGolden / "faulty_rig.json").string(), "", 3);
}
