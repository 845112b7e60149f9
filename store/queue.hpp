#pragma once
// The station's queue of runs whose rows are not in the store yet: a run folder holding
// store.pending (written before every upload, removed when it committed, so a crash mid-upload
// leaves the run queued too). `tumblerig db sync` uploads every queued folder under the folders it
// is given (default ./runs, where `tumblerig run` puts its folders) and clears their markers.
#include <string>
#include <vector>

#include "store/upload.hpp"

namespace tr::store {

inline constexpr const char* kPendingFile = "store.pending";

// Marks `run_dir` queued, saying why (replaces an earlier marker).
void mark_pending(const std::string& run_dir, const std::string& why);
void clear_pending(const std::string& run_dir);

// Every queued run folder under `roots` (recursively; a root that does not exist has none), sorted.
std::vector<std::string> pending_runs(const std::vector<std::string>& roots);

struct SyncResult {
  int uploaded = 0, failed = 0;
  UploadCounts inserted;
  std::vector<std::string> errors;  // one line per run that stays queued
};

// Uploads every queued run under `roots` into `store` (each in its own transaction) and clears
// the marker of each one that committed.
SyncResult sync_pending(Store& store, const std::vector<std::string>& roots);

}  // namespace tr::store
