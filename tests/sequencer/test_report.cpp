// The report: outcome rules, exit codes, and never losing a finished run's record.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "sequencer/exit_codes.hpp"
#include "sequencer/report.hpp"
#include "sequencer/run_folder.hpp"

using namespace tr;
using namespace tr::sequencer;

TEST(Report, RunOutcomeAndExitCodes) {
  DeviceRecord p, f, e;
  p.outcome = Outcome::pass;
  f.outcome = Outcome::fail;
  e.outcome = Outcome::error;
  EXPECT_EQ(run_outcome({p, p}), Outcome::pass);
  EXPECT_EQ(run_outcome({p, f}), Outcome::fail);
  EXPECT_EQ(run_outcome({f, e}), Outcome::error);
  EXPECT_EQ(run_outcome({}), Outcome::error);
  EXPECT_EQ(exit_code(Outcome::pass), 0);
  EXPECT_EQ(exit_code(Outcome::fail), 1);
  EXPECT_EQ(exit_code(Outcome::error), 3);
  EXPECT_EQ(exit_code(Outcome::aborted), 130);
}

TEST(Report, AReportThatCannotGoWhereItBelongsGoesToAFreshTempFile) {
  RunRecord r;
  r.outcome = Outcome::pass;
  r.recipe_name = "x";
  const auto where = write_report_or_say_why(r, "/nonexistent-folder/report.json");
  ASSERT_FALSE(where.empty());
  EXPECT_EQ(where.rfind("/tmp/tumblerig-report-", 0), 0u) << where;
  EXPECT_EQ(r.written_to, where);
  EXPECT_EQ(r.outcome, Outcome::error);
  EXPECT_NE(r.error.find("report written to " + where), std::string::npos) << r.error;
  std::ifstream f(where);
  const auto j = nlohmann::json::parse(f);
  EXPECT_EQ(j["outcome"], "ERROR");
  std::filesystem::remove(where);
  // An abort stays an abort.
  RunRecord a;
  a.outcome = Outcome::aborted;
  const auto w2 = write_report_or_say_why(a, "/nonexistent-folder/report.json");
  EXPECT_EQ(a.outcome, Outcome::aborted);
  std::filesystem::remove(w2);
}

TEST(Report, PrepareOutputDirFindsOutputsInTheWay) {
  const auto d = std::filesystem::temp_directory_path() / ("tumblerig-outdir-" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  EXPECT_EQ(prepare_output_dir(d.string(), kRunOutputs, false), "");
  std::filesystem::create_directories(d / "capture.csv");
  EXPECT_NE(prepare_output_dir(d.string(), kRunOutputs, false).find("capture.csv exists and is not a file"),
            std::string::npos);
  EXPECT_NE(prepare_output_dir("/nonexistent-folder", kRunOutputs, false).find("cannot write into the output folder"),
            std::string::npos);
  std::filesystem::remove_all(d);
}
