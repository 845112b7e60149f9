// The command line as a production line and CI use it: exit codes, output files, messages.
#include <gtest/gtest.h>

#include <vector>

#include <array>
#include <regex>
#include <cstdio>
#include <csignal>
#include <sys/wait.h>
#include <unistd.h>

#include "e2e_support.hpp"

namespace {

using Result = e2e::CliResult;
Result tumblerig(const std::string& args) { return e2e::run_cli(args); }
using e2e::q;

}  // namespace

TEST(Cli, ValidateAcceptsTheFixtures) {
  const auto r = tumblerig("validate " + q(e2e::fixture("recipes/paper_procedure.json")) + " --rig " +
                           q(e2e::fixture("rigs/paper_sim.json")));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("valid"), std::string::npos);
}

TEST(Cli, InvalidRecipeExitsTwoNamingFilePointerAndExpectationAndMovesNothing) {
  auto dir = e2e::fresh_dir("cli-invalid");
  {
    auto j = e2e::read_json(e2e::fixture("recipes/paper_procedure.json"));
    j["capture"]["sampels"] = 500;
    j["capture"]["rate_hz"] = "fast";
    std::ofstream(dir / "bad.json") << j.dump(2);
  }
  const auto v = tumblerig("validate " + q((dir / "bad.json").string()));
  EXPECT_EQ(v.code, 2) << v.out;
  EXPECT_NE(v.out.find("bad.json: /capture/sampels: unknown key"), std::string::npos) << v.out;
  EXPECT_NE(v.out.find("did you mean \"samples\""), std::string::npos) << v.out;
  EXPECT_NE(v.out.find("/capture/rate_hz"), std::string::npos) << v.out;
  const auto r = tumblerig("run --no-serials " + q((dir / "bad.json").string()) + " --out " + q((dir / "out").string()));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("nothing was moved"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "report.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "capture.csv"));
}

TEST(Cli, NineParameterCalibrationIsInvalidInputWithTheReason) {
  auto dir = e2e::fresh_dir("cli-nine");
  {
    auto j = e2e::read_json(e2e::fixture("recipes/paper_procedure.json"));
    j["calibration"] = {{"model", "bias+scale+cross+yz"}};
    std::ofstream(dir / "nine.json") << j.dump(2);
  }
  const auto v = tumblerig("validate " + q((dir / "nine.json").string()));
  EXPECT_EQ(v.code, 2) << v.out;
  EXPECT_NE(v.out.find("nine.json: /calibration/model: \"bias+scale+cross+yz\" (9 parameters) cannot be determined"),
            std::string::npos) << v.out;
  EXPECT_NE(v.out.find("f_y·f_z = 0 at every stop"), std::string::npos) << v.out;
}

TEST(Cli, MissingRecipeFileIsInvalidInput) {
  const auto r = tumblerig("validate /nonexistent/recipe.json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("/nonexistent/recipe.json"), std::string::npos) << r.out;
}

TEST(Cli, RigLackingARecipeDeviceIsInvalidInput) {
  auto dir = e2e::fresh_dir("cli-rig");
  auto j = e2e::read_json(e2e::fixture("rigs/paper_sim.json"));
  j["devices"].erase(1);
  std::ofstream(dir / "rig.json") << j.dump(2);
  const auto r = tumblerig("run --no-serials " + q(e2e::fixture("recipes/paper_procedure.json")) + " --rig " +
                           q((dir / "rig.json").string()) + " --out " + q((dir / "out").string()));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("0x6a"), std::string::npos) << r.out;
}

TEST(Cli, DefaultScreeningRunAndAnalyzeAgree) {
  auto dir = e2e::fresh_dir("cli-run");
  const auto r = tumblerig("run -q --no-serials " + q(e2e::fixture("recipes/eol_8dut.json")) + " --out " + q((dir / "run").string()) +
                           " --junit " + q((dir / "junit.xml").string()));
  ASSERT_EQ(r.code, 0) << r.out;
  {
    std::ifstream jx(dir / "junit.xml");
    const std::string x{std::istreambuf_iterator<char>(jx), {}};
    // 8 DUTs × 24 checks: 4 paper, 3 self-test, 11 parameter (with cross_axis_xy|xz), 6 defect
    EXPECT_NE(x.find("tests=\"192\" failures=\"0\" errors=\"0\""), std::string::npos) << x.substr(0, 300);
  }
  int pass_lines = 0;
  for (size_t p = r.out.find("  PASS  "); p != std::string::npos; p = r.out.find("  PASS  ", p + 1)) ++pass_lines;  // verdict lines, not the outcome line
  EXPECT_EQ(pass_lines, 8) << r.out;
  EXPECT_NE(r.out.find("outcome PASS"), std::string::npos);
  const auto run = e2e::read_json(dir / "run" / "report.json");
  EXPECT_GT(run["timing"]["rig_s"].get<double>(), 240.0);

  const auto a = tumblerig("analyze " + q((dir / "run" / "capture.csv").string()) + " --recipe " +
                           q(e2e::fixture("recipes/eol_8dut.json")) + " --out " + q((dir / "analysis").string()));
  ASSERT_EQ(a.code, 0) << a.out;
  const auto ana = e2e::read_json(dir / "analysis" / "report.json");
  ASSERT_EQ(ana["devices"].size(), 8u);
  for (size_t i = 0; i < 8; ++i) {
    const auto& x = run["devices"][i];
    const auto& y = ana["devices"][i];
    EXPECT_EQ(x["id"], y["id"]);
    EXPECT_EQ(x["outcome"], y["outcome"]);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(x["offsets_mps2"][k].get<double>(), y["offsets_mps2"][k].get<double>(), 1e-5);
    for (int s = 0; s < 2; ++s)
      EXPECT_NEAR(x["segments"][s]["g_norm"]["std"].get<double>(), y["segments"][s]["g_norm"]["std"].get<double>(), 1e-5);
    EXPECT_NEAR(x["odr_hz"].get<double>(), y["odr_hz"].get<double>(), 0.5);
  }
}

TEST(Cli, WriteOffsetsProgramsTheMpu9250AndVerifies) {
  auto dir = e2e::fresh_dir("cli-offsets");
  const auto r = tumblerig("run -q --no-serials " + q(e2e::fixture("recipes/paper_procedure.json")) + " --rig " +
                           q(e2e::fixture("rigs/paper_sim.json")) + " --write-offsets --out " + q(dir.string()));
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = e2e::read_json(dir / "report.json");
  const auto& mpu = j["devices"][0]["offset_registers"];
  EXPECT_TRUE(mpu["written"].get<bool>());
  EXPECT_TRUE(mpu["verify"]["passed"].get<bool>());
  EXPECT_LT(mpu["verify"]["residual_mps2"].get<double>(), 0.03);
  EXPECT_FALSE(j["devices"][1]["offset_registers"]["written"].get<bool>());
}

TEST(CliBringUp, ProbeFindsBothChipsWithSelfTest) {
  const auto r = tumblerig("probe --rig " + q(e2e::fixture("rigs/paper_sim.json")));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("i2c-1  0x68  found     WHO_AM_I 0x71  mpu9250  self-test PASS"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("i2c-1  0x6a  found     WHO_AM_I 0x68  lsm9ds1  self-test PASS"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2 of 2 addresses answered"), std::string::npos);
}

TEST(CliBringUp, ProbeReportsAMissingChipAsARigError) {
  auto dir = e2e::fresh_dir("cli-probe");
  auto j = e2e::read_json(e2e::fixture("rigs/paper_sim.json"));
  j["devices"][1]["absent"] = true;
  std::ofstream(dir / "rig.json") << j.dump(2);
  const auto r = tumblerig("probe --rig " + q((dir / "rig.json").string()));
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("i2c-1  0x6a  not found"), std::string::npos) << r.out;
}

TEST(CliBringUp, HomeAndJogMoveTheSimulatedAxes) {
  const auto h = tumblerig("home --rig " + q(e2e::fixture("rigs/sim_flip.json")));
  EXPECT_EQ(h.code, 0) << h.out;
  EXPECT_NE(h.out.find("table homed: at 0.0000 deg"), std::string::npos) << h.out;
  EXPECT_NE(h.out.find("flip homed: at 0.0000 deg"), std::string::npos) << h.out;
  const auto j = tumblerig("jog --rig " + q(e2e::fixture("rigs/sim_flip.json")) + " --axis table --deg 45");
  EXPECT_EQ(j.code, 0) << j.out;
  EXPECT_NE(j.out.find("table: 0.0000 -> 45.0000 deg (400 steps"), std::string::npos) << j.out;
  const auto bad = tumblerig("jog --rig " + q(e2e::fixture("rigs/paper_sim.json")) + " --axis flip --deg 10");
  EXPECT_EQ(bad.code, 2) << bad.out;
  const auto far = tumblerig("jog --rig " + q(e2e::fixture("rigs/sim_flip.json")) + " --axis flip --deg 500");
  EXPECT_EQ(far.code, 2) << far.out;
  EXPECT_NE(far.out.find("nothing was moved"), std::string::npos) << far.out;
  const auto nan = tumblerig("jog --rig " + q(e2e::fixture("rigs/sim_flip.json")) + " --axis table --deg nan");
  EXPECT_EQ(nan.code, 2) << nan.out;
}

TEST(CliBringUp, LinuxStationWithoutHardwareIsARigErrorNotACrash) {
  const auto r = tumblerig("probe --rig " + q(e2e::fixture("rigs/station_rpi.json")));
  if (std::filesystem::exists("/dev/i2c-1")) GTEST_SKIP() << "this machine has a real /dev/i2c-1";
  EXPECT_EQ(r.code, 3) << r.out;
  // Either the bus is missing (the usual build) or this build has no Linux backends at all.
  EXPECT_TRUE(r.out.find("/dev/i2c-1") != std::string::npos || r.out.find("without libgpiod") != std::string::npos)
      << r.out;
}

TEST(Cli, SigintToARunningProcessExits130WithMotorOffAndWholeStopsOnly) {
  auto dir = e2e::fresh_dir("cli-sigint");
  // A long recipe (20000 samples per stop) so the run is still going when the signal comes.
  auto j = e2e::read_json(e2e::fixture("recipes/paper_procedure.json"));
  j["capture"]["samples"] = 20000;
  std::ofstream(dir / "long.json") << j.dump(2);
  const std::string out = (dir / "out").string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string launcher = TUMBLERIG_LAUNCHER;  // qemu-user in a cross-test: it passes SIGINT on
    const std::string recipe = (dir / "long.json").string(), rig = e2e::fixture("rigs/paper_sim.json");
    std::vector<const char*> argv;
    if (!launcher.empty()) argv.push_back(launcher.c_str());
    for (const char* a : {TUMBLERIG_BINARY, "run", "--no-serials", "-q", recipe.c_str(), "--rig", rig.c_str(), "--out", out.c_str()})
      argv.push_back(a);
    argv.push_back(nullptr);
    execv(argv[0], const_cast<char* const*>(argv.data()));
    _exit(127);
  }
  // Wait until at least one stop is in the capture, then interrupt.
  const auto capture = dir / "out" / "capture.csv";
  for (int i = 0; i < 6000 && e2e::count_lines(capture) < 2; ++i) usleep(10'000);
  ASSERT_GE(e2e::count_lines(capture), 2u) << "the run never wrote a stop";
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const auto rep = e2e::read_json(dir / "out" / "report.json");
  EXPECT_EQ(rep["outcome"], "ABORTED");
  // Whole stops only: header + k stops x 2 DUTs x 20000 samples.
  const size_t rows = e2e::count_lines(capture) - 1;
  EXPECT_GT(rows, 0u);
  EXPECT_EQ(rows % 40000u, 0u) << rows;
  EXPECT_LT(rows, 48u * 40000u);
  size_t stops_in_report = 0;
  for (const auto& seg : rep["devices"][0]["segments"]) stops_in_report += seg["stops"].size();
  EXPECT_EQ(stops_in_report, rows / 40000u);
}

TEST(Cli, AnalyzeJudgesWholeDutsAndMarksIncompleteOnesAsErrors) {
  auto dir = e2e::fresh_dir("cli-truncated");
  const auto recipe = e2e::fixture("recipes/paper_procedure.json");
  const auto r = tumblerig("run -q --no-serials " + q(recipe) + " --rig " + q(e2e::fixture("rigs/paper_sim.json")) + " --out " +
                           q((dir / "run").string()));
  ASSERT_EQ(r.code, 0) << r.out;
  // The LSM9DS1's last stop loses its final row (as if the file were cut there); the MPU-9250's
  // rows are all kept.
  {
    std::ifstream in(dir / "run" / "capture.csv");
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    size_t last_lsm = 0;
    for (size_t i = 0; i < lines.size(); ++i)
      if (lines[i].rfind("lsm,", 0) == 0) last_lsm = i;
    std::ofstream out(dir / "cut.csv");
    for (size_t i = 0; i < lines.size(); ++i)
      if (i != last_lsm) out << lines[i] << '\n';
  }
  const auto a = tumblerig("analyze " + q((dir / "cut.csv").string()) + " --recipe " + q(recipe) + " --out " +
                           q((dir / "an").string()));
  EXPECT_EQ(a.code, 3) << a.out;
  const auto j = e2e::read_json(dir / "an" / "report.json");
  EXPECT_EQ(j["outcome"], "ERROR");
  EXPECT_EQ(j["devices"][0]["outcome"], "PASS");
  EXPECT_EQ(j["devices"][1]["outcome"], "ERROR");
  EXPECT_EQ(j["devices"][1]["error"], "device \"lsm\": segment Y stop 24: 499 samples in the capture, the recipe asks for 500");
}

TEST(Cli, AReportPathThatIsAFolderIsInvalidInputAndNothingMoves) {
  auto dir = e2e::fresh_dir("cli-unwritable");
  std::filesystem::create_directories(dir / "report.json");  // a folder where the file should go
  const auto r = tumblerig("run -q --no-serials " + q(e2e::fixture("recipes/paper_procedure.json")) + " --out " + q(dir.string()));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("report.json exists and is not a file"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("nothing was moved"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "capture.csv"));
}

TEST(Cli, AnUnwritableOutputFolderIsInvalidInputAndNothingMoves) {
  const auto r = tumblerig("run -q --no-serials " + q(e2e::fixture("recipes/paper_procedure.json")) + " --out /proc/tumblerig-no");
  EXPECT_EQ(r.code, 2) << r.out;
}

// --version names the CMake project VERSION (read here from CMakeLists.txt, not from the binary's
// own header) and the commit; report.json carries the same pair, so a report traces to its code.
// The commit is what git says of the source tree now (the build just ran), or "unknown" without git.
TEST(Cli, VersionNamesProjectVersionAndCommitAsTheReportDoes) {
  std::string version;
  {
    std::ifstream f(std::string(TUMBLERIG_SOURCE_DIR) + "/CMakeLists.txt");
    const std::string text{std::istreambuf_iterator<char>(f), {}};
    std::smatch m;
    ASSERT_TRUE(std::regex_search(text, m, std::regex(R"(project\(tumblerig VERSION ([0-9.]+))")));
    version = m[1];
  }
  std::string commit = "unknown";
  {
    const std::string cmd = "git -c safe.directory='*' -C " + q(TUMBLERIG_SOURCE_DIR) +
                            " describe --always --dirty --abbrev=12 2>/dev/null";
    if (FILE* p = popen(cmd.c_str(), "r")) {
      std::array<char, 256> buf{};
      std::string out;
      while (fgets(buf.data(), buf.size(), p)) out += buf.data();
      if (pclose(p) == 0 && !out.empty()) commit = out.substr(0, out.find('\n'));
    }
  }
  const auto v = tumblerig("--version");
  EXPECT_EQ(v.code, 0) << v.out;
  EXPECT_EQ(v.out, "tumblerig " + version + " (commit " + commit + ")\n");

  auto dir = e2e::fresh_dir("cli-version");
  const auto r = tumblerig("run -q --no-serials " + q(e2e::fixture("recipes/paper_procedure.json")) + " --out " + q(dir.string()));
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = e2e::read_json(dir / "report.json");
  EXPECT_EQ(j["tool"]["version"], version);
  EXPECT_EQ(j["tool"]["commit"], commit);
}
