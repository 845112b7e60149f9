// DUT identity and the per-DUT records (issue 11, items 1 and 2) through the command line, as a line
// calls it: serials from --serial, --serials FILE or the terminal prompt, refused ones (exit 2,
// nothing moved), and duts/<serial>.<start>.json against report.json and an independent SHA-256.
#include <gtest/gtest.h>

#include <regex>

#include "e2e_support.hpp"

namespace fs = std::filesystem;
using e2e::q;
using nlohmann::json;

namespace {

const std::string kRecipe = e2e::fixture("recipes/eol_8dut.json");

// The eol recipe with a serial pattern and a part number, written into `dir`.
std::string recipe_with_dut(const fs::path& dir) {
  json j = e2e::read_json(kRecipe);
  j["dut"] = {{"serial_pattern", "SN[0-9]{4}"}, {"part_number", "ACC-9250-A"}};
  const auto p = dir / "eol_sn.json";
  std::ofstream(p) << j.dump(2);
  return p.string();
}

std::string serial_args(int n, const std::string& prefix = "SN000") {
  std::string s;
  for (int i = 1; i <= n; ++i) s += " --serial dut" + std::to_string(i) + "=" + prefix + std::to_string(i);
  return s;
}

// sha256sum of the canonical text as Python writes it: an implementation other than the tool's.
std::string independent_sha256(const std::string& path) {
  const auto r = e2e::run_shell("python3 -c 'import json,sys; sys.stdout.write(json.dumps(json.load(open(sys.argv[1])), "
                                "sort_keys=True, separators=(\",\", \":\"), ensure_ascii=False))' " + q(path) +
                                    " | sha256sum",
                                true);
  return r.out.substr(0, 64);
}

std::vector<fs::path> records_in(const fs::path& run) {
  std::vector<fs::path> v;
  if (fs::exists(run / "duts"))
    for (const auto& e : fs::directory_iterator(run / "duts")) v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}

// Refused before anything moved: exit 2, the message, and no output folder at all.
void expect_refused(const e2e::CliResult& r, const fs::path& out, const std::vector<std::string>& said) {
  EXPECT_EQ(r.code, 2) << r.out;
  for (const auto& s : said) EXPECT_NE(r.out.find(s), std::string::npos) << "missing \"" << s << "\" in:\n" << r.out;
  EXPECT_NE(r.out.find("nothing was moved"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out)) << "the run created " << out;
}

}  // namespace

TEST(DutIdentity, SerialOptionsGiveOneRecordPerDutMatchingTheReport) {
  const auto dir = e2e::fresh_dir("dut-serial");
  const std::string recipe = recipe_with_dut(dir);
  const auto out = dir / "run";
  const auto r = e2e::run_cli("run -q " + q(recipe) + " --out " + q(out.string()) + " --db " + q(out.string() + ".db") + serial_args(8) +
                              " --operator anna --lot L-42 </dev/null");
  ASSERT_EQ(r.code, 0) << r.out;
  const json report = e2e::read_json(out / "report.json");
  EXPECT_EQ(report["operator"], "anna");
  EXPECT_EQ(report["lot"], "L-42");
  EXPECT_EQ(report["part_number"], "ACC-9250-A");
  const std::string recipe_sha = independent_sha256(recipe);
  ASSERT_EQ(recipe_sha.size(), 64u);
  EXPECT_EQ(report["inputs"]["recipe_sha256"], recipe_sha);
  EXPECT_EQ(report["inputs"]["rig_config_sha256"], nullptr);  // the built-in rig has no file

  const auto files = records_in(out);
  ASSERT_EQ(files.size(), 8u);
  const std::string start = report["started_utc"];
  const std::string stamp = std::regex_replace(start, std::regex("[-:]"), "");  // 2026-12-12T10:15:00Z → 20261212T101500Z
  ASSERT_TRUE(std::regex_match(stamp, std::regex("[0-9]{8}T[0-9]{6}Z"))) << start;
  for (int i = 0; i < 8; ++i) {
    const std::string serial = "SN000" + std::to_string(i + 1);
    const fs::path f = out / "duts" / (serial + "." + stamp + ".json");
    ASSERT_TRUE(fs::exists(f)) << f;
    const json rec = e2e::read_json(f);
    const json& dev = report["devices"][i];
    EXPECT_EQ(rec["serial"], serial);
    EXPECT_EQ(dev["serial"], serial);
    EXPECT_EQ(rec["socket"], (json{{"label", "dut" + std::to_string(i + 1)}, {"number", i + 1}}));
    EXPECT_EQ(rec["part_number"], "ACC-9250-A");
    EXPECT_EQ(rec["station"], "sim-station");
    EXPECT_EQ(rec["operator"], "anna");
    EXPECT_EQ(rec["lot"], "L-42");
    EXPECT_EQ(rec["attempt"], 1);
    EXPECT_EQ(rec["started_utc"], start);
    EXPECT_EQ(rec["finished_utc"], report["finished_utc"]);
    EXPECT_EQ(rec["outcome"], dev["outcome"]);
    EXPECT_EQ(rec["outcome"], "PASS");
    EXPECT_EQ(rec["marginal"], dev["marginal"]);
    EXPECT_EQ(rec["checks"], dev["checks"]);
    EXPECT_GT(rec["checks"].size(), 20u);
    EXPECT_EQ(rec["calibration"], dev["calibration"]);
    EXPECT_EQ(rec["recipe"]["sha256"], recipe_sha);
    EXPECT_EQ(rec["rig_config"], (json{{"file", "<built-in>"}, {"sha256", nullptr}}));
    EXPECT_EQ(rec["tool"], report["tool"]);
    // The chip as the drivers read it: MPU-9250 0x71 with its factory trim, LSM9DS1 0x68 without.
    const bool mpu = dev["model"] == "mpu9250";
    EXPECT_EQ(rec["chip"]["who_am_i"], mpu ? "0x71" : "0x68");
    EXPECT_EQ(rec["chip"]["factory_trim"].is_array(), mpu);
    if (mpu) {
      EXPECT_EQ(rec["chip"]["factory_trim"], dev["self_test"]["factory_trim"]);
    }
  }
  EXPECT_EQ(report["dut_records"].size(), 8u);
}

TEST(DutIdentity, SerialsFileWithTheRigsSocketsAndItsHash) {
  const auto dir = e2e::fresh_dir("dut-serials-file");
  // Sockets numbered against the recipe's order, so the mapping by bus+address shows.
  json rig = {{"kind", "sim"}, {"station", "line1-st3"}, {"sockets", json::array()}};
  const json recipe = e2e::read_json(kRecipe);
  for (size_t i = 0; i < recipe["devices"].size(); ++i)
    rig["sockets"].push_back({{"bus", recipe["devices"][i]["bus"]},
                              {"address", recipe["devices"][i]["address"]},
                              {"label", "S" + std::to_string(8 - i)},
                              {"number", 8 - static_cast<int>(i)}});
  const auto rig_path = dir / "rig.json";
  std::ofstream(rig_path) << rig.dump(4);
  std::ofstream(dir / "serials.csv") << "socket,serial\r\nS1,P-801\r\nS2, P-802 \n\nS3,P-803\nS4,P-804\nS5,P-805\n"
                                        "S6,P-806\nS7,P-807\nS8,P-808\n";
  const auto out = dir / "run";
  const auto r = e2e::run_cli("run -q " + q(kRecipe) + " --rig " + q(rig_path.string()) + " --serials " +
                              q((dir / "serials.csv").string()) + " --out " + q(out.string()) + " --db " + q(out.string() + ".db") + " </dev/null");
  ASSERT_EQ(r.code, 0) << r.out;
  const json report = e2e::read_json(out / "report.json");
  EXPECT_EQ(report["inputs"]["rig_config_sha256"], independent_sha256(rig_path.string()));
  ASSERT_EQ(records_in(out).size(), 8u);
  for (const auto& f : records_in(out)) {
    const json rec = e2e::read_json(f);
    const int n = rec["socket"]["number"];
    EXPECT_EQ(rec["socket"]["label"], "S" + std::to_string(n));
    EXPECT_EQ(rec["serial"], "P-80" + std::to_string(n));  // S2's " P-802 " trimmed
    EXPECT_EQ(rec["device"]["id"], "dut" + std::to_string(9 - n));
    EXPECT_EQ(rec["station"], "line1-st3");
    EXPECT_EQ(rec["rig_config"]["sha256"], report["inputs"]["rig_config_sha256"]);
  }
}

TEST(DutIdentity, PatternMismatchRefusedBeforeAnythingMoves) {
  const auto dir = e2e::fresh_dir("dut-pattern");
  const auto out = dir / "run";
  const auto r = e2e::run_cli("run -q " + q(recipe_with_dut(dir)) + " --out " + q(out.string()) + " --db " + q(out.string() + ".db") + serial_args(7) +
                              " --serial dut8=XX12 </dev/null");
  expect_refused(r, out, {"socket dut8", "\"XX12\"", "does not match the recipe's dut.serial_pattern \"SN[0-9]{4}\""});
}

TEST(DutIdentity, DuplicateSerialRefused) {
  const auto dir = e2e::fresh_dir("dut-duplicate");
  const auto out = dir / "run";
  const auto r = e2e::run_cli("run -q " + q(kRecipe) + " --out " + q(out.string()) + " --db " + q(out.string() + ".db") + serial_args(7) +
                              " --serial dut8=SN0003 </dev/null");
  expect_refused(r, out, {"\"SN0003\" is already the serial of socket", "duplicate"});
}

TEST(DutIdentity, MissingSerialWithoutTerminalIsExit2) {
  const auto dir = e2e::fresh_dir("dut-missing");
  const auto out = dir / "run";
  expect_refused(e2e::run_cli("run -q " + q(kRecipe) + " --out " + q(out.string()) + " --db " + q(out.string() + ".db") + serial_args(6) + " </dev/null"),
                 out, {"no serial for socket(s) dut7, dut8", "--no-serials"});
  expect_refused(e2e::run_cli("run -q " + q(kRecipe) + " --out " + q(out.string()) + " --db " + q(out.string() + ".db") + " </dev/null"), out,
                 {"no serial for socket(s) dut1, dut2"});
}

TEST(DutIdentity, BadSourcesRefused) {
  const auto dir = e2e::fresh_dir("dut-bad-sources");
  const auto out = dir / "run";
  const std::string run = "run -q " + q(kRecipe) + " --out " + q(out.string()) + " --db " + q(out.string() + ".db");
  expect_refused(e2e::run_cli(run + serial_args(8) + " --serial A9=SN1 </dev/null"), out,
                 {"no socket \"A9\" in use; the sockets are dut1, dut2"});
  expect_refused(e2e::run_cli(run + serial_args(8) + " --serial dut1=SN9 </dev/null"), out,
                 {"socket dut1 has a serial already"});
  expect_refused(e2e::run_cli(run + " --serial dut1 </dev/null"), out, {"expected SOCKET=SERIAL"});
  expect_refused(e2e::run_cli(run + " --serial dut1=../x </dev/null"), out, {"socket dut1: serial \"../x\" is not a serial"});
  expect_refused(e2e::run_cli(run + serial_args(1) + " --no-serials </dev/null"), out, {"--no-serials with --serial"});
  std::ofstream(dir / "noheader.csv") << "dut1,SN0001\n";
  expect_refused(e2e::run_cli(run + " --serials " + q((dir / "noheader.csv").string()) + " </dev/null"), out,
                 {"noheader.csv:1: expected the header \"socket,serial\""});
  std::ofstream(dir / "three.csv") << "socket,serial\ndut1,SN0001,x\n";
  expect_refused(e2e::run_cli(run + " --serials " + q((dir / "three.csv").string()) + " </dev/null"), out,
                 {"three.csv:2: expected two fields"});
  expect_refused(e2e::run_cli(run + " --serials " + q((dir / "none.csv").string()) + " </dev/null"), out,
                 {"--serials: "});
}

TEST(DutIdentity, NoSerialsIsALabRunWithoutRecords) {
  const auto dir = e2e::fresh_dir("dut-none");
  const auto out = dir / "run";
  const auto r = e2e::run_cli("run -q --no-serials " + q(kRecipe) + " --out " + q(out.string()) + " --db " + q(out.string() + ".db") + " </dev/null");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_FALSE(fs::exists(out / "duts"));
  const json report = e2e::read_json(out / "report.json");
  EXPECT_FALSE(report.contains("dut_records"));
  EXPECT_EQ(report["devices"][2]["serial"], nullptr);
  EXPECT_EQ(report["devices"][2]["socket"], (json{{"label", "dut3"}, {"number", 3}}));
  EXPECT_EQ(report["operator"], nullptr);
}

// The operator's terminal, through a pseudo-terminal (util-linux script): a scanner types each
// serial and Enter; a misread one is said and asked again, the rest follow socket after socket.
TEST(DutIdentity, PromptOnATerminal) {
  if (e2e::run_shell("command -v script").code != 0) GTEST_SKIP() << "util-linux script not installed";
  const auto dir = e2e::fresh_dir("dut-prompt");
  const std::string recipe = recipe_with_dut(dir);
  const auto out = dir / "run";
  std::string input = "XX12\\n";  // refused by the pattern, then scanned again
  for (int i = 1; i <= 8; ++i) input += "SN010" + std::to_string(i) + "\\n";
  const std::string launcher = TUMBLERIG_LAUNCHER;
  const std::string cmd = (launcher.empty() ? "" : launcher + " ") + TUMBLERIG_BINARY + " run -q " + q(recipe) +
                          " --out " + q(out.string()) + " --db " + q(out.string() + ".db");
  const auto r = e2e::run_shell("printf '" + input + "' | script -qec \"" + cmd + "\" /dev/null");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("serial for socket dut1 (dut1): "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("socket dut1: serial \"XX12\" does not match"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("serial for socket dut8 (dut8): "), std::string::npos) << r.out;
  const auto files = records_in(out);
  ASSERT_EQ(files.size(), 8u);
  for (int i = 0; i < 8; ++i) {
    const json rec = e2e::read_json(files[i]);
    EXPECT_EQ(rec["serial"], "SN010" + std::to_string(i + 1));
    EXPECT_EQ(rec["socket"]["label"], "dut" + std::to_string(i + 1));
  }
}

// At the prompt, input that ends (the operator's Ctrl-D) before every socket has a serial: exit 2.
TEST(DutIdentity, PromptInputEndsIsExit2) {
  if (e2e::run_shell("command -v script").code != 0) GTEST_SKIP() << "util-linux script not installed";
  const auto dir = e2e::fresh_dir("dut-prompt-eof");
  const auto out = dir / "run";
  const std::string launcher = TUMBLERIG_LAUNCHER;
  const std::string cmd = (launcher.empty() ? "" : launcher + " ") + TUMBLERIG_BINARY + " run -q " + q(kRecipe) +
                          " --out " + q(out.string()) + " --db " + q(out.string() + ".db");
  const auto r = e2e::run_shell("printf 'SN1\\nSN2\\n' | script -qec \"" + cmd + "\" /dev/null");
  expect_refused(r, out, {"no serial for socket dut3: input ended at the prompt"});
}

// Each --serial takes one SOCKET=SN: the recipe path after the options is still the recipe.
TEST(DutIdentity, SerialOptionsBeforeTheRecipe) {
  const auto dir = e2e::fresh_dir("dut-serial-first");
  const auto out = dir / "run";
  const auto r = e2e::run_cli("run -q" + serial_args(8) + " " + q(kRecipe) + " --out " + q(out.string()) + " --db " + q(out.string() + ".db") + " </dev/null");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(records_in(out).size(), 8u);
}
