#include "store/queue.hpp"

#include <algorithm>
#include <ctime>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "sequencer/whole_file.hpp"

namespace tr::store {

namespace fs = std::filesystem;

void mark_pending(const std::string& run_dir, const std::string& why) {
  char stamp[32];
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", &tm);
  const nlohmann::json j = {{"queued_utc", stamp}, {"why", why}};
  sequencer::write_whole_file((fs::path(run_dir) / kPendingFile).string(), j.dump(2) + "\n",
                              sequencer::Replace::allowed);
}

void clear_pending(const std::string& run_dir) { fs::remove(fs::path(run_dir) / kPendingFile); }

std::vector<std::string> pending_runs(const std::vector<std::string>& roots) {
  std::vector<std::string> out;
  for (const auto& root : roots) {
    std::error_code ec;
    if (!fs::is_directory(root, ec)) continue;
    if (fs::exists(fs::path(root) / kPendingFile)) out.push_back(root);
    for (fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec), end;
         !ec && it != end; it.increment(ec))
      if (it->is_regular_file(ec) && it->path().filename() == kPendingFile)
        out.push_back(it->path().parent_path().string());
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

SyncResult sync_pending(Store& store, const std::vector<std::string>& roots) {
  SyncResult res;
  for (const auto& dir : pending_runs(roots)) {
    try {
      const UploadCounts n = upload_run(store, read_run_folder(dir));
      clear_pending(dir);
      ++res.uploaded;
      res.inserted.runs += n.runs;
      res.inserted.dut_tests += n.dut_tests;
      res.inserted.measurements += n.measurements;
      res.inserted.stops += n.stops;
    } catch (const std::exception& e) {
      ++res.failed;
      res.errors.push_back(dir + ": " + e.what());
    }
  }
  return res;
}

}  // namespace tr::store
