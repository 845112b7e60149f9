// Hostile and broken input through the command line, as an adversarial pass found it (issue 10,
// defects 5–8 and 10–13). Each test reproduces one defect as it was reported and asserts what a
// professional tool does instead: exit 2 with the file, the JSON pointer and what was expected,
// one line per problem, no crash, memory bounded by the recipe and not by the file.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "e2e_support.hpp"
#include "sensors/mpu9250.hpp"
#include "sequencer/capture_reader.hpp"

namespace {

namespace fs = std::filesystem;
using e2e::q;

e2e::CliResult tumblerig(const std::string& args) { return e2e::run_cli(args); }

std::string recipe_path() { return e2e::fixture("recipes/eol_8dut.json"); }

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

// The text of `file` with the first `"key": <number>` replaced by `"key": value` (as written, so
// that 1e400 reaches the parser as the user typed it).
fs::path with_number(const fs::path& dir, const std::string& file, const std::string& key, const std::string& value) {
  std::string text = slurp(file);
  const std::regex re("\"" + key + "\"\\s*:\\s*[-0-9.eE+]+");
  EXPECT_TRUE(std::regex_search(text, re)) << key << " not in " << file;
  text = std::regex_replace(text, re, "\"" + key + "\": " + value, std::regex_constants::format_first_only);
  const fs::path out = dir / (key + ".json");
  std::ofstream(out) << text;
  return out;
}

// A simulated rig config whose table has `table` (JSON text as written).
fs::path rig_with_table(const fs::path& dir, const std::string& name, const std::string& table) {
  const fs::path out = dir / name;
  std::ofstream(out) << "{\"kind\": \"sim\", \"table\": " << table << "}\n";
  return out;
}

int lines_of(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// One recorded capture of the 8-DUT recipe, shared by the analyze tests (a run takes seconds).
const fs::path& recorded_capture() {
  static const fs::path capture = [] {
    const auto dir = e2e::fresh_dir("hostile-capture");
    const auto r = tumblerig("run --no-serials " + q(recipe_path()) + " -q --out " + q((dir / "run").string()));
    EXPECT_EQ(r.code, 0) << r.out;
    return dir / "run" / "capture.csv";
  }();
  return capture;
}

}  // namespace

// Defect 5: a number that overflows a double aborted validate, run and probe (SIGABRT, 134) and
// made jog exit 3; analyze exited 2 without naming the file or the pointer.
TEST(HostileInput, OverflowingNumberIsExitTwoWithFileAndPointer) {
  const auto dir = e2e::fresh_dir("hostile-overflow");
  const auto recipe = with_number(dir, recipe_path(), "gravity_mps2", "1e400");
  for (const std::string& cmd : {"validate " + q(recipe.string()), "run --no-serials " + q(recipe.string()) + " --out " + q((dir / "out").string()),
                                 "probe --recipe " + q(recipe.string())}) {
    const auto r = tumblerig(cmd);
    EXPECT_EQ(r.code, 2) << cmd << ": " << r.out;
    EXPECT_NE(r.out.find(recipe.string() + ": /gravity_mps2: a number out of a double's range"), std::string::npos)
        << cmd << ": " << r.out;
  }
  const auto a = tumblerig("analyze --recipe " + q(recipe.string()) + " " + q(recorded_capture().string()) + " --out " +
                           q((dir / "out-analyze").string()));
  EXPECT_EQ(a.code, 2) << a.out;
  EXPECT_NE(a.out.find(recipe.string() + ": /gravity_mps2: a number out of a double's range"), std::string::npos) << a.out;

  const auto rig = rig_with_table(dir, "rig.json", "{\"max_speed_deg_s\": -1e999}");
  for (const std::string& cmd : {"validate " + q(recipe_path()) + " --rig", std::string("jog --deg 10 --rig")}) {
    const auto r = tumblerig(cmd + " " + q(rig.string()));
    EXPECT_EQ(r.code, 2) << cmd << ": " << r.out;
    EXPECT_NE(r.out.find(rig.string() + ": /table/max_speed_deg_s: a number out of a double's range"), std::string::npos)
        << cmd << ": " << r.out;
  }
}

// Defect 6: a rig config nested 200 000 levels deep crashed with SIGSEGV (a recursive copy);
// ASan saw a stack overflow at 100 000.
TEST(HostileInput, DeepNestingIsRefusedWhileParsing) {
  const auto dir = e2e::fresh_dir("hostile-deep");
  const int depth = 200000;
  {
    std::ofstream f(dir / "deep.json");
    f << "{\"kind\": \"sim\", \"devices\": " << std::string(depth, '[') << std::string(depth, ']') << "}";
  }
  const auto r = tumblerig("validate " + q(recipe_path()) + " --rig " + q((dir / "deep.json").string()));
  EXPECT_EQ(r.code, 2) << r.out.substr(0, 2000);
  EXPECT_NE(r.out.find("deep.json: /devices/0/0/0"), std::string::npos) << r.out.substr(0, 2000);
  EXPECT_NE(r.out.find("nested more than 64 levels deep"), std::string::npos) << r.out.substr(0, 2000);
  EXPECT_LT(r.out.size(), 2000u) << "one short message, not the document";
  // The same for a recipe, and an array at the top.
  {
    std::ofstream f(dir / "deep_recipe.json");
    f << std::string(depth, '[') << std::string(depth, ']');
  }
  const auto v = tumblerig("validate " + q((dir / "deep_recipe.json").string()));
  EXPECT_EQ(v.code, 2) << v.out.substr(0, 2000);
  EXPECT_NE(v.out.find("nested more than 64 levels deep"), std::string::npos) << v.out.substr(0, 2000);
}

// Defect 7: rate_hz 1e-300 was accepted; UBSan then saw a signed overflow in Mpu9250::plan.
TEST(HostileInput, TinyRateIsOutOfRange) {
  const auto dir = e2e::fresh_dir("hostile-rate");
  const auto recipe = with_number(dir, recipe_path(), "rate_hz", "1e-300");
  const auto r = tumblerig("validate " + q(recipe.string()));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(recipe.string() + ": /capture/rate_hz: expected a number ≥ 1 and ≤ 1000, found 1e-300"),
            std::string::npos) << r.out;
  // The driver itself no longer overflows on a rate far below its slowest (1 kHz / 256).
  tr::sensors::AccelSettings s;
  s.range_g = 2;
  s.rate_hz = 1e-300;
  EXPECT_EQ(tr::sensors::Mpu9250::plan(s).smplrt_div, 255);
}

// Defect 8: home_fast_deg_s 1e-300 passed validate and the run then failed with an int64-overflowed
// time ("step 0: at -9223372036854775808 ns").
TEST(HostileInput, TinyHomingSpeedIsOutOfRange) {
  const auto dir = e2e::fresh_dir("hostile-home");
  const auto rig = rig_with_table(dir, "rig.json", "{\"home_fast_deg_s\": 1e-300}");
  const auto r = tumblerig("validate " + q(recipe_path()) + " --rig " + q(rig.string()));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(rig.string() + ": /table/home_fast_deg_s: expected a number ≥ 0.01 and ≤ 3600, found 1e-300"),
            std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("-9223372036854775808"), std::string::npos) << r.out;
}

// Defect 10: inputs were read whole with no bound: /dev/zero as a recipe grew memory at 200 MB/s,
// and a 1 GB single-line capture needed 4.2 GB in analyze.
TEST(HostileInput, InputsAreBoundedRegularFiles) {
  const auto dir = e2e::fresh_dir("hostile-bounded");
  const auto z = tumblerig("validate /dev/zero");
  EXPECT_EQ(z.code, 2) << z.out;
  EXPECT_NE(z.out.find("/dev/zero: is a character device, expected a regular file"), std::string::npos) << z.out;
  {
    std::ofstream f(dir / "huge.json");
    f << "{" << std::string(17u << 20, ' ') << "}";
  }
  const auto h = tumblerig("validate " + q((dir / "huge.json").string()));
  EXPECT_EQ(h.code, 2) << h.out;
  EXPECT_NE(h.out.find("huge.json: 17.0 MiB, larger than the limit of 16.0 MiB"), std::string::npos) << h.out;

  // A 256 MB capture of one line: refused at the line-length limit, with memory that does not
  // grow with the line (the children's peak RSS covers every analyze this test started).
  {
    std::ofstream f(dir / "one_line.csv", std::ios::binary);
    f << tr::sequencer::kCaptureHeader << '\n';
    const std::string chunk(1 << 20, '7');
    for (int i = 0; i < 256; ++i) f << chunk;
    f << '\n' << "dut0,Z,0,0,0,0,0\n";
  }
  const auto a = tumblerig("analyze --recipe " + q(recipe_path()) + " " + q((dir / "one_line.csv").string()) + " --out " +
                           q((dir / "out").string()));
  EXPECT_EQ(a.code, 2) << a.out.substr(0, 1000);
  EXPECT_NE(a.out.find("one_line.csv:2: longer than 4096 bytes"), std::string::npos) << a.out.substr(0, 1000);
  EXPECT_LT(a.out.size(), 1000u);
  rusage ru{};
  getrusage(RUSAGE_CHILDREN, &ru);
  EXPECT_LT(ru.ru_maxrss, 128 * 1024) << "peak RSS of analyze in KiB, for a 256 MB line";
}

// Defect 11: a capture cut mid-row failed as a whole (exit 2); the whole DUTs must still be judged.
TEST(HostileInput, CutCaptureJudgesTheWholeDuts) {
  const auto dir = e2e::fresh_dir("hostile-cut");
  std::string text = slurp(recorded_capture());
  // Cut in the middle of the last row: only the last DUT's last stop is short.
  text.resize(text.size() - 20);
  std::ofstream(dir / "cut.csv", std::ios::binary) << text;
  const auto a = tumblerig("analyze --recipe " + q(recipe_path()) + " " + q((dir / "cut.csv").string()) + " --out " +
                           q((dir / "out").string()));
  EXPECT_EQ(a.code, 3) << a.out;  // a DUT ERROR, not invalid input
  EXPECT_NE(a.out.find("the last row is cut"), std::string::npos) << a.out;
  const auto report = e2e::read_json(dir / "out" / "report.json");
  int pass = 0, error = 0;
  for (const auto& d : report["devices"]) {
    pass += d["outcome"] == "PASS";
    error += d["outcome"] == "ERROR";
  }
  EXPECT_EQ(pass, 7) << report.dump(1).substr(0, 3000);
  EXPECT_EQ(error, 1);
  EXPECT_NE(report["devices"][7]["error"].get<std::string>().find("499 samples in the capture, the recipe asks for 500"),
            std::string::npos)
      << report["devices"][7]["error"];
}

// Defect 12: rows for a device not in the recipe were dropped without a word.
TEST(HostileInput, UnknownDevicesAreAnErrorThatNamesThem) {
  const auto dir = e2e::fresh_dir("hostile-unknown");
  std::string text = slurp(recorded_capture());
  text += "dut99,Z,0,0.000000,0.1,0.2,9.8\ndut99,Z,0,0.010000,0.1,0.2,9.8\nghost,Y,0,0,0,0,9.8\n";
  std::ofstream(dir / "extra.csv", std::ios::binary) << text;
  const auto a = tumblerig("analyze --recipe " + q(recipe_path()) + " " + q((dir / "extra.csv").string()) + " --out " +
                           q((dir / "out").string()));
  EXPECT_EQ(a.code, 2) << a.out;
  EXPECT_NE(a.out.find("3 row(s) for device(s) not in the recipe: \"dut99\" (2 rows), \"ghost\" (1 rows)"),
            std::string::npos) << a.out;
  EXPECT_FALSE(fs::exists(dir / "out" / "report.json"));
}

// Defect 13: a directory was "not valid JSON" or an "empty file"; a CR-only CSV echoed the whole
// 9.6 MB file into one error line; the step-rate limit was printed as "≤ 0 deg/s".
TEST(HostileInput, MessagesAreOneShortLineThatSaysWhatIsWrong) {
  const auto dir = e2e::fresh_dir("hostile-messages");
  const auto d = tumblerig("validate " + q(dir.string()));
  EXPECT_EQ(d.code, 2);
  EXPECT_NE(d.out.find(dir.string() + ": is a directory, expected a regular file"), std::string::npos) << d.out;
  const auto a = tumblerig("analyze --recipe " + q(recipe_path()) + " " + q(dir.string()) + " --out " + q((dir / "o1").string()));
  EXPECT_EQ(a.code, 2);
  EXPECT_NE(a.out.find(dir.string() + ": is a directory, expected a regular file"), std::string::npos) << a.out;

  std::string text = slurp(recorded_capture());
  for (auto& c : text)
    if (c == '\n') c = '\r';
  ASSERT_GT(text.size(), 5u << 20);
  std::ofstream(dir / "cr.csv", std::ios::binary) << text;
  const auto cr = tumblerig("analyze --recipe " + q(recipe_path()) + " " + q((dir / "cr.csv").string()) + " --out " +
                            q((dir / "o2").string()));
  EXPECT_EQ(cr.code, 2);
  EXPECT_EQ(lines_of(cr.out), 1) << cr.out.substr(0, 1000);
  EXPECT_LT(cr.out.size(), 400u) << cr.out.substr(0, 1000);
  EXPECT_NE(cr.out.find("CR-only line ends?"), std::string::npos) << cr.out;

  // A fine microstep and gear: the top speed is a small number, and it is printed as one.
  const auto fine = rig_with_table(dir, "fine.json", "{\"microsteps\": 256, \"gear_ratio\": 1000, \"full_steps_per_rev\": 10000}");
  const auto s = tumblerig("validate " + q(recipe_path()) + " --rig " + q(fine.string()));
  EXPECT_EQ(s.code, 2) << s.out;
  EXPECT_EQ(s.out.find("≤ 0 deg/s"), std::string::npos) << s.out;
  EXPECT_TRUE(std::regex_search(s.out, std::regex("i\\.e\\. ≤ 0\\.0[0-9]{2,4} deg/s\\)"))) << s.out;
}
