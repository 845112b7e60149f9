#pragma once
// capture.csv as a sink: created when the run starts (no capture file, no run), a block of rows
// per DUT and stop as they are captured, written to the OS after every stop. At the end it is
// synced and closed, and the record names what it holds (rows, bytes, hash): it closes before
// report.json is written, so the report describes the capture as it stays on disk.
#include <filesystem>
#include <optional>
#include <string>

#include "sequencer/capture_log.hpp"
#include "sequencer/sink.hpp"

namespace tr::sequencer {

class CaptureCsvSink : public RecordSink {
 public:
  explicit CaptureCsvSink(std::string path) : path_(std::move(path)) {}
  std::string name() const override { return "capture.csv"; }
  void run_started(const RunRecord&) override { writer_.emplace(path_); }
  void stop_samples(const StopSamples& s) override {
    writer_->append(s.device.spec.id, s.segment, s.angle_deg, s.t, s.a_mps2);
  }
  void stop_done() override { writer_->flush(); }
  void run_finished(RunRecord& r) override {
    if (!writer_) return;  // never created: no capture to name
    // Rows that were queued but never written (a write failed) are not in the file: the stats
    // are those of the file before close() and after it alike.
    auto describe = [&] {
      r.capture = writer_->stats();
      r.capture->file = std::filesystem::path(path_).filename().string();
    };
    try {
      writer_->close();
    } catch (...) {
      describe();
      throw;
    }
    describe();
  }

 private:
  std::string path_;
  std::optional<CaptureWriter> writer_;
};

}  // namespace tr::sequencer
