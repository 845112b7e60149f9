#pragma once
// The run's rows into the results store, after report.json (and the per-DUT records) are written:
// the upload reads them back from the run folder (store/upload.hpp), exactly as `db sync` does.
// Whatever happens, the verdicts stand: a store that cannot be reached or written leaves the run
// queued (store.pending), and report.json is replaced once with its "store" block saying which.
#include <memory>
#include <string>

#include "sequencer/sink.hpp"

namespace tr::store {

// `locator`: a SQLite path or a PostgreSQL connection string (store/store.hpp).
std::unique_ptr<sequencer::RecordSink> db_sink(std::string locator, std::string run_dir);

}  // namespace tr::store
