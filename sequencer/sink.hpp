#pragma once
// Outputs are sinks that receive the run record (OpenHTF's output callbacks): report.json, the
// streamed capture.csv, JUnit XML; a per-DUT record, a database or an HTML report is one more sink.
// A sink sees the run start, every stop's samples as they are captured, and the finished record.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "config/recipe.hpp"
#include "hal/clock.hpp"
#include "sequencer/record.hpp"

namespace tr::sequencer {

// The samples of one DUT at one stop, as captured.
struct StopSamples {
  const DeviceRecord& device;
  config::SweepAxis segment;
  double angle_deg;
  const std::vector<hal::Nanos>& t;
  const std::vector<Eigen::Vector3d>& a_mps2;
};

class RecordSink {
 public:
  virtual ~RecordSink() = default;
  virtual std::string name() const = 0;  // in messages: "JUnit XML: cannot write …"
  // Before anything moves. Throwing ends the run as an ERROR (the other sinks still get the record).
  virtual void run_started(const RunRecord&) {}
  virtual void stop_samples(const StopSamples&) {}
  // After every stop's samples: a fault or an abort after this loses nothing of the stop.
  virtual void stop_done() {}
  // The finished record. A sink may annotate it (where it went, why not) before the next sink
  // sees it; throwing adds to r.output_errors.
  virtual void run_finished(RunRecord& r) = 0;
};

// A sink that writes the finished record to one file (report.json, JUnit XML, an HTML report).
class FileSink : public RecordSink {
 public:
  using Write = std::function<void(RunRecord&, const std::string& path)>;
  FileSink(std::string name, std::string path, Write write)
      : name_(std::move(name)), path_(std::move(path)), write_(std::move(write)) {}
  std::string name() const override { return name_; }
  void run_finished(RunRecord& r) override { write_(r, path_); }

 private:
  std::string name_, path_;
  Write write_;
};

// The sinks of one run, in order: capture.csv (closed and described in the record), report.json (so
// later sinks see where it went), then the rest.
class Sinks {
 public:
  void add(RecordSink& s) { sinks_.push_back(&s); }
  void own(std::unique_ptr<RecordSink> s);

  void run_started(const RunRecord& r);  // throws what a sink threw
  void stop_samples(const StopSamples& s);
  void stop_done();
  // Every sink gets the record; failures are logged and listed in r.output_errors.
  void run_finished(RunRecord& r);

 private:
  std::vector<std::unique_ptr<RecordSink>> owned_;
  std::vector<RecordSink*> sinks_;
};

}  // namespace tr::sequencer
