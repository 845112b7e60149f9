#pragma once
// One record per DUT per test (issue 11; OpenHTF's test record, TestStand's UUT_RESULT): beside
// the run's report.json, duts/<serial>.<start>.json holds what a line keeps about one part — who,
// where and when, its verdict and every check with limits and u, its calibration, the chip's
// identity, and the hashes of the exact recipe and rig config that judged it
// (config/schemas/dut_record.schema.json). A DUT without a serial (--no-serials) gets none.
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "sequencer/record.hpp"
#include "sequencer/sink.hpp"

namespace tr::sequencer {

// The record of device `d` of run `r` (r.started must be set).
nlohmann::json dut_record_json(const RunRecord& r, const DeviceRecord& d);

// "<serial>.<start>.json", start as file_stamp_utc (20261212T101500Z).
std::string dut_record_name(const RunRecord& r, const DeviceRecord& d);

// Writes every serialised DUT's record into `dir` (created when needed) as whole files, never over
// an existing one (whole_file.hpp), and lists them in r.dut_records. A record that cannot be
// written makes the run ERROR (its result is not where the line looks for it), like report.json.
std::unique_ptr<RecordSink> dut_record_sink(const std::string& dir);

}  // namespace tr::sequencer
