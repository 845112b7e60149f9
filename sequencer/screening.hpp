#pragma once
// The screening run, in phases: prepare the DUTs, home, sweep (for each segment and stop: move,
// settle, capture every DUT in lockstep), analyse (eqs. 1-3), judge, post-steps (offset
// registers), conclude. The record goes to report.json, capture.csv (streamed per stop) and any
// further sinks. A fault or an abort still delivers the record and everything captured so far.
#include <atomic>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "config/recipe.hpp"
#include "sequencer/lockstep_capture.hpp"
#include "sequencer/progress.hpp"
#include "sequencer/record.hpp"
#include "sequencer/sink.hpp"
#include "sequencer/station.hpp"

namespace tr::sequencer {

struct RunOptions {
  // Must exist: report.json and capture.csv are written here, and must not be there yet (the CLI
  // refuses such a folder or moves them aside first, sequencer/run_folder.hpp) ...
  std::string out_dir;
  // ... unless the caller reuses one scratch folder for many runs (benchmarks, populations): then
  // an earlier run's report.json and capture.csv are removed before this run creates its own.
  bool replace_outputs = false;
  std::vector<RecordSink*> sinks;  // further outputs (JUnit XML, ...), after report.json and capture.csv
  std::optional<CaptureMode> capture_mode;  // overrides the recipe's capture.mode
  const std::atomic<bool>* abort = nullptr;  // set by SIGINT/SIGTERM: the run ends ABORTED
  bool progress = true;  // the terminal's progress line (sequencer/progress.hpp)
  ProgressHook progress_hook;  // the same progress to a caller (the operator panel), even without it
  // The paper's conclusion: write the measured offsets into MPU-9250 offset registers and verify.
  bool write_offset_registers = false;
  // Who screens which lot with which inputs (issue 11), copied into the record.
  RunIdentity identity;
  // Per recipe device id: its socket and serial. A device not listed sits in a socket named after
  // its id, numbered by its place in the station, without a serial.
  std::map<std::string, DutIdentity> duts;
  // Called after every finished stop with the number of stops done (tests, line-software hooks).
  std::function<void(int stops_done)> on_stop;
};

RunRecord run_screening(const config::Recipe& recipe, Station& station, const RunOptions& opt);

}  // namespace tr::sequencer
