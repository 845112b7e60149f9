// The per-DUT record sink on its own: what it writes, that it never writes over a record, and that
// a record it cannot write makes the run ERROR with the reason (like report.json).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "sequencer/dut_record.hpp"
#include "sequencer/utc_time.hpp"

namespace fs = std::filesystem;
using namespace tr::sequencer;

namespace {

RunRecord one_dut_record() {
  RunRecord r;
  r.recipe_name = "eol";
  r.station = "st1";
  r.outcome = Outcome::pass;
  r.started = WallTime{} + std::chrono::seconds(1797070500);  // 2026-12-12T10:15:00Z
  r.finished = *r.started + std::chrono::seconds(300);
  r.identity.recipe_sha256 = std::string(64, 'a');
  r.identity.rig_file = "<built-in>";
  DeviceRecord d;
  d.spec = {"dut1", tr::config::ChipModel::lsm9ds1, "i2c-1", 0x6a};
  d.identity = {"SN0001", "A1", 1, 1};
  d.outcome = Outcome::pass;
  d.who_am_i = 0x68;
  r.devices.push_back(d);
  DeviceRecord lab = d;  // no serial: no record
  lab.identity = {"", "A2", 2, 1};
  r.devices.push_back(lab);
  return r;
}

fs::path scratch(const std::string& name) {
  auto d = fs::temp_directory_path() / ("tumblerig-dut-record-" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(DutRecord, NameAndTimesInUtc) {
  const RunRecord r = one_dut_record();
  EXPECT_EQ(dut_record_name(r, r.devices[0]), "SN0001.20261212T101500Z.json");
  const auto j = dut_record_json(r, r.devices[0]);
  EXPECT_EQ(j["started_utc"], "2026-12-12T10:15:00Z");
  EXPECT_EQ(j["finished_utc"], "2026-12-12T10:20:00Z");
  EXPECT_EQ(j["socket"]["label"], "A1");
  EXPECT_EQ(j["chip"]["who_am_i"], "0x68");
  EXPECT_EQ(j["chip"]["factory_trim"], nullptr);
  EXPECT_EQ(j["operator"], nullptr);
}

TEST(DutRecord, WritesSerialisedDutsOnlyAndNeverOverARecord) {
  const auto dir = scratch("write") / "duts";
  RunRecord r = one_dut_record();
  dut_record_sink(dir.string())->run_finished(r);
  EXPECT_EQ(r.dut_records, (std::vector<std::string>{"duts/SN0001.20261212T101500Z.json"}));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  EXPECT_EQ(r.outcome, Outcome::pass);
  // The same serial and start again: the first record stays, the run says it lost the second.
  RunRecord again = one_dut_record();
  again.station = "st2";
  EXPECT_THROW(dut_record_sink(dir.string())->run_finished(again), std::runtime_error);
  EXPECT_EQ(again.outcome, Outcome::error);
  EXPECT_NE(again.error.find("per-DUT record not written"), std::string::npos) << again.error;
  std::ifstream f(dir / "SN0001.20261212T101500Z.json");
  EXPECT_EQ(nlohmann::json::parse(f)["station"], "st1");
}

TEST(DutRecord, UnwritableFolderMakesTheRunErrorAndKeepsAnAbort) {
  const auto base = scratch("unwritable");
  std::ofstream(base / "file") << "x";
  RunRecord r = one_dut_record();
  EXPECT_THROW(dut_record_sink((base / "file" / "duts").string())->run_finished(r), std::runtime_error);
  EXPECT_EQ(r.outcome, Outcome::error);
  EXPECT_TRUE(r.dut_records.empty());
  RunRecord aborted = one_dut_record();
  aborted.outcome = Outcome::aborted;
  EXPECT_THROW(dut_record_sink((base / "file" / "duts").string())->run_finished(aborted), std::runtime_error);
  EXPECT_EQ(aborted.outcome, Outcome::aborted);
}
