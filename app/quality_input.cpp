#include "app/quality_input.hpp"

#include <filesystem>

#include <spdlog/spdlog.h>

#include "sequencer/exit_codes.hpp"

namespace tr::app {

std::unique_ptr<store::Store> open_store_to_read(const std::string& locator, int& exit_code) {
  try {
    const store::Locator loc = store::parse_locator(locator);
    if (loc.backend == store::Backend::sqlite && !std::filesystem::is_regular_file(loc.text)) {
      spdlog::error("no results store at {} (a SQLite file; --db takes its path or a postgresql:// URI)", loc.text);
      exit_code = sequencer::kExitInvalidInput;
      return nullptr;
    }
    return store::Store::open(locator);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    exit_code = sequencer::kExitError;
    return nullptr;
  }
}

bool quality_filters(const Options& o, quality::Filters& f) {
  try {
    f.since = o.since.empty() ? "" : quality::normalize_since(o.since);
  } catch (const std::invalid_argument& e) {
    spdlog::error("{}", e.what());
    return false;
  }
  f.station = o.station;
  f.model = o.model;
  f.lot = o.lot;
  return true;
}

}  // namespace tr::app
