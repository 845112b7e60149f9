#include "store/db_sink.hpp"

#include <filesystem>

#include <spdlog/spdlog.h>

#include "sequencer/record_json.hpp"
#include "sequencer/whole_file.hpp"
#include "store/queue.hpp"
#include "store/upload.hpp"

namespace tr::store {

namespace {

namespace fs = std::filesystem;

class DbSink : public sequencer::RecordSink {
 public:
  DbSink(std::string locator, std::string run_dir) : locator_(std::move(locator)), dir_(std::move(run_dir)) {}
  std::string name() const override { return "results store"; }

  void run_finished(sequencer::RunRecord& r) override {
    sequencer::StoreRecord s;
    const fs::path report = fs::path(dir_) / "report.json";
    const bool report_here = !r.written_to.empty() && fs::path(r.written_to) == report;
    if (r.dut_records.empty()) {
      // A lab run (--no-serials) or a run that tested no part: no DUT test to count.
      s.status = "not stored";
      s.error = "no DUT had a serial (a lab run: --no-serials)";
    } else {
      std::string db;
      try {
        db = redacted(parse_locator(locator_));
      } catch (const std::exception&) {
        db = locator_;
      }
      s.db = db;
      try {
        // Queued first: a crash or kill during the upload leaves the run for db sync, never lost.
        mark_pending(dir_, "upload to " + db + " in progress");
        if (!report_here) throw StoreError("report.json is not in the run folder (" + r.written_to + ")");
        auto store = Store::open(locator_);
        s.dut_tests = upload_run(*store, read_run_folder(dir_)).dut_tests;
        clear_pending(dir_);
        s.status = "written";
      } catch (const std::exception& e) {
        s.status = "queued";
        s.error = e.what();
        try {
          mark_pending(dir_, e.what());
        } catch (const std::exception& e2) {
          s.error += std::string("; and the queue marker could not be written: ") + e2.what();
        }
        spdlog::warn("results store: {}; the run is queued in {} (tumblerig db sync uploads it)", e.what(), dir_);
      }
    }
    r.store = s;
    // The verdicts were written before the store was tried; now the report says where its rows went.
    if (report_here)
      sequencer::write_whole_file(report.string(), sequencer::to_json(r).dump(2) + "\n", sequencer::Replace::allowed);
  }

 private:
  std::string locator_, dir_;
};

}  // namespace

std::unique_ptr<sequencer::RecordSink> db_sink(std::string locator, std::string run_dir) {
  return std::make_unique<DbSink>(std::move(locator), std::move(run_dir));
}

}  // namespace tr::store
