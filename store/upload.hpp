#pragma once
// The upload of one run into the store, from its JSON documents: report.json (the run, and the
// per-stop |g| of each device) and the per-DUT records duts/*.json it lists (the DUT tests and
// their measurements). One function for the run's DB sink and for `tumblerig db sync`: a queued
// run is uploaded exactly as a live one would have been.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "store/store.hpp"

namespace tr::store {

struct DutDocument {
  std::string file;  // relative to the run folder (duts/<serial>.<start>.json), for messages
  std::string bytes; // the file as written: record_sha256 is of these
};

struct RunDocuments {
  std::string folder;   // the run folder's name (the last part of its path): part of run_key
  nlohmann::json report;
  std::vector<DutDocument> duts;
};

// report.json and every record its dut_records lists; throws StoreError naming what is missing.
RunDocuments read_run_folder(const std::string& dir);

// Rows inserted (0 everywhere on a second upload of the same run).
struct UploadCounts {
  long long runs = 0, dut_tests = 0, measurements = 0, stops = 0;
};

// In ONE transaction: every row or none. Idempotent: INSERT ... ON CONFLICT DO NOTHING on
// runs.run_key and dut_tests' (serial, station, socket_number, started_utc), measurements' and
// stops' unique keys, then the ids looked up. Throws StoreError (nothing written) on any failure.
UploadCounts upload_run(Store& store, const RunDocuments& docs);

// "station/started_utc/folder": the run's identity across uploads (runs.run_key).
std::string run_key(const RunDocuments& docs);

}  // namespace tr::store
